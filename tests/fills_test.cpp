// Filled areas: a region's boundary comes back as closed outlines (holes by the even-odd rule)
// close to the drawn shape, strokes stay centerlines whatever their width, and a page with both
// has both.
#include "helpers.h"
#include "image_helpers.h"
#include "otvec/export.h"
#include "otvec/outlines.h"
#include "otvec/vectorize.h"
#include "outline/boundary_loops.h"

#include <gtest/gtest.h>
#include <opencv2/imgproc.hpp>

#include <cmath>

namespace otvec {
namespace {

constexpr double kPi = 3.14159265358979323846;

VectorizeResult run_on(const cv::Mat& gray, TraceMode trace = TraceMode::Auto, bool curves = false) {
  VectorizeOptions o;
  o.trace = trace;
  o.curves = curves;
  return vectorize_pixels(test::pixel_view(gray), o, "test");
}

double signed_area(const std::vector<Vec2>& ring) {
  double a = 0;
  for (size_t i = 0; i < ring.size(); ++i) {
    const Vec2 p = ring[i], q = ring[(i + 1) % ring.size()];
    a += p.x * q.y - q.x * p.y;
  }
  return a / 2;
}

// The area the outlines fill by the even-odd rule (they do not cross): the sum of their areas,
// holes turning the other way.
double filled_area(const std::vector<std::vector<Vec2>>& rings) {
  double a = 0;
  for (const auto& r : rings) a += signed_area(r);
  return std::abs(a);
}

// Pixel (x, y) is centred on (x + 0.5, y + 0.5); OpenCV's filled circle of radius r about pixel
// (cx, cy) keeps the pixels whose centres are within about r - 0.5 of its centre's, so its edge
// is about r from there.
double from_circle(Vec2 p, double cx, double cy, double r) { return std::hypot(p.x - cx - 0.5, p.y - cy - 0.5) - r; }

TEST(BoundaryLoops, APixelADiamondARectangleItsCutCornersARingTwoWays) {
  std::vector<uint8_t> one(9, 0);
  one[4] = 1;  // the middle of 3 x 3
  auto loops = detail::boundary_loops(one, 3, 3, 1.0);
  ASSERT_EQ(loops.size(), 1u);
  EXPECT_EQ(loops[0].size(), 4u);
  EXPECT_DOUBLE_EQ(std::abs(signed_area(loops[0])), 0.5);
  // 10 x 6 pixels: their area less four corners of an eighth.
  std::vector<uint8_t> rect(20 * 20, 0);
  for (int y = 5; y < 11; ++y)
    for (int x = 3; x < 13; ++x) rect[y * 20 + x] = 1;
  loops = detail::boundary_loops(rect, 20, 20, 1.0);
  ASSERT_EQ(loops.size(), 1u);
  EXPECT_DOUBLE_EQ(std::abs(signed_area(loops[0])), 59.5);
  // A ring: its outer loop and its hole, turning opposite ways.
  for (int y = 7; y < 9; ++y)
    for (int x = 6; x < 10; ++x) rect[y * 20 + x] = 0;
  loops = detail::boundary_loops(rect, 20, 20, 1.0);
  ASSERT_EQ(loops.size(), 2u);
  EXPECT_LT(signed_area(loops[0]) * signed_area(loops[1]), 0);
  EXPECT_DOUBLE_EQ(std::abs(signed_area(loops[0]) + signed_area(loops[1])), 59.5 - (8 - 0.5));
  // Diagonal neighbours are one region (8-connected), so one loop.
  std::vector<uint8_t> diag(16, 0);
  diag[5] = diag[10] = 1;
  EXPECT_EQ(detail::boundary_loops(diag, 4, 4, 1.0).size(), 1u);
}

TEST(Fills, ASilhouetteComesBackAsItsOutlineWithItsHole) {
  cv::Mat img(300, 300, CV_8U, cv::Scalar(255));
  cv::circle(img, {150, 150}, 80, cv::Scalar(0), cv::FILLED, cv::LINE_8);
  cv::circle(img, {150, 150}, 20, cv::Scalar(255), cv::FILLED, cv::LINE_8);
  const VectorizeResult v = run_on(img);
  const Reconstruction& r = v.reconstruction.result;
  EXPECT_EQ(v.fill_regions, 1u);
  EXPECT_TRUE(r.edges.empty());  // nothing traced as a stroke
  ASSERT_EQ(r.outlines.size(), 2u);
  for (const auto& ring : r.outlines) {
    EXPECT_LE(ring.size(), 80u);  // simplified: not the hundreds of pixel steps
    for (const Vec2& p : ring) {
      const double d = std::min(std::abs(from_circle(p, 150, 150, 80)), std::abs(from_circle(p, 150, 150, 20)));
      EXPECT_LT(d, 0.75) << p.x << ' ' << p.y;
    }
  }
  const double ink = cv::countNonZero(img < 128);
  EXPECT_NEAR(filled_area(r.outlines), ink, 0.01 * ink);
  EXPECT_LT(v.ink_left_out, 0.01);  // the area's ink is drawn
}

TEST(Fills, ALargeAreaIsNeitherHollowNorReadAsLightInk) {
  // Far wider than the page's flattening (30 px) and its polarity filter: a third of the page.
  cv::Mat img(1000, 1200, CV_8U, cv::Scalar(255));
  cv::ellipse(img, {600, 500}, {450, 330}, 20, 0, 360, cv::Scalar(0), cv::FILLED, cv::LINE_8);
  const VectorizeResult v = run_on(img);
  EXPECT_FALSE(v.inverted);
  EXPECT_EQ(v.fill_regions, 1u);
  const Reconstruction& r = v.reconstruction.result;
  ASSERT_EQ(r.outlines.size(), 1u);
  const double ink = cv::countNonZero(img < 128);
  EXPECT_NEAR(filled_area(r.outlines), ink, 0.01 * ink);
}

TEST(Fills, CirclesComeBackAsAFewSmoothPieces) {
  cv::Mat img(300, 300, CV_8U, cv::Scalar(255));
  cv::circle(img, {150, 150}, 80, cv::Scalar(0), cv::FILLED, cv::LINE_8);
  const VectorizeResult v = run_on(img, TraceMode::Auto, true);
  const Reconstruction& r = v.reconstruction.result;
  ASSERT_EQ(r.outline_curves.size(), 1u);
  const CurvePath& c = r.outline_curves[0];
  EXPECT_TRUE(c.closed);
  EXPECT_LE(c.pieces.size(), 8u);
  for (const Vec2& p : flatten_curve(c, 0.02)) EXPECT_LT(std::abs(from_circle(p, 150, 150, 80)), 0.6);
}

TEST(Fills, StrokesOfAnyWidthStayCenterlines) {
  // Thin lines, a marker-wide stroke, two wide strokes meeting at a sharp angle, a dot a little
  // wider than the lines: all strokes.
  cv::Mat img(400, 500, CV_8U, cv::Scalar(255));
  cv::rectangle(img, {20, 20}, {480, 380}, cv::Scalar(0), 3);
  cv::line(img, {60, 60}, {440, 90}, cv::Scalar(0), 14);
  cv::line(img, {80, 340}, {250, 150}, cv::Scalar(0), 12);
  cv::line(img, {80, 340}, {300, 200}, cv::Scalar(0), 12);
  cv::circle(img, {400, 300}, 5, cv::Scalar(0), cv::FILLED);
  const VectorizeResult v = run_on(img);
  EXPECT_EQ(v.fill_regions, 0u);
  EXPECT_TRUE(v.reconstruction.result.outlines.empty());
  EXPECT_FALSE(v.reconstruction.result.edges.empty());
}

TEST(Fills, AMixedPageHasBothAndCenterlineModeNone) {
  cv::Mat img(400, 600, CV_8U, cv::Scalar(255));
  cv::rectangle(img, {20, 20}, {300, 380}, cv::Scalar(0), 3);
  cv::line(img, {40, 200}, {280, 200}, cv::Scalar(0), 3);
  cv::circle(img, {450, 200}, 60, cv::Scalar(0), cv::FILLED, cv::LINE_8);
  const VectorizeResult v = run_on(img);
  const Reconstruction& r = v.reconstruction.result;
  EXPECT_EQ(v.fill_regions, 1u);
  ASSERT_EQ(r.outlines.size(), 1u);
  for (const Vec2& p : r.outlines[0]) EXPECT_LT(std::abs(from_circle(p, 450, 200, 60)), 0.75);
  ASSERT_GE(r.edges.size(), 4u);
  for (const ResultEdge& e : r.edges)
    for (const Vec2& p : {r.vertices[e.a], r.vertices[e.b]}) EXPECT_LT(p.x, 310) << "a stroke in the disc";
  const VectorizeResult c = run_on(img, TraceMode::Centerline);
  EXPECT_EQ(c.fill_regions, 0u);
  EXPECT_TRUE(c.reconstruction.result.outlines.empty());
  // The exporters: the SVG fills the disc by the even-odd rule, the segment text and JSON carry it.
  const ExportInput in{r, v.input, "mixed.png"};
  const std::string svg = result_bytes(Format::Svg, in, {});
  EXPECT_NE(svg.find("id=\"fills\""), std::string::npos);
  EXPECT_NE(svg.find("fill-rule=\"evenodd\""), std::string::npos);
  const std::string txt = result_bytes(Format::Txt, in, {});
  EXPECT_EQ(static_cast<size_t>(std::count(txt.begin(), txt.end(), '\n')), r.edges.size() + r.outlines[0].size());
  EXPECT_NE(result_bytes(Format::Json, in, {}).find("\"evenodd\""), std::string::npos);
}

TEST(Fills, OutlineModeOnSpecksAloneDrawsNothingWithoutError) {
  // Specks of one or two pixels are left out of the outlines: nothing is left, and that is no error.
  cv::Mat img(50, 50, CV_8U, cv::Scalar(255));
  img.at<uint8_t>(10, 10) = 0;
  img.at<uint8_t>(30, 20) = img.at<uint8_t>(30, 21) = 0;
  const VectorizeResult v = run_on(img, TraceMode::Outline);
  EXPECT_TRUE(v.reconstruction.result.outlines.empty());
  EXPECT_TRUE(v.reconstruction.result.edges.empty());
}

TEST(Fills, OutlineModeTracesEveryRegionsBoundary) {
  cv::Mat img(300, 300, CV_8U, cv::Scalar(255));
  cv::rectangle(img, {40, 40}, {260, 260}, cv::Scalar(0), 5);
  cv::line(img, {80, 150}, {220, 150}, cv::Scalar(0), 5);
  const VectorizeResult v = run_on(img, TraceMode::Outline);
  const Reconstruction& r = v.reconstruction.result;
  EXPECT_TRUE(r.edges.empty());
  EXPECT_EQ(v.fill_regions, 2u);
  ASSERT_EQ(r.outlines.size(), 3u);  // the frame's outside and inside, the bar
  // Straight sides: the frame's outer outline is its four corners.
  size_t fewest = 1000;
  for (const auto& ring : r.outlines) fewest = std::min(fewest, ring.size());
  EXPECT_LE(fewest, 8u);
  const double ink = cv::countNonZero(img < 128);
  EXPECT_NEAR(filled_area(r.outlines), ink, 0.02 * ink);
}

} // namespace
} // namespace otvec
