// `otvec compare`'s measures: rendered-ink fidelity, SVG node and path counts, and the transport
// cost of a drawing computed without the engine's triangulation.
#include "helpers.h"
#include "image_helpers.h"
#include "otvec/drawing_cost.h"
#include "otvec/errors.h"
#include "otvec/export.h"
#include "otvec/ink_compare.h"
#include "otvec/raster.h"
#include "otvec/reconstruct.h"
#include "otvec/svg_read.h"

#include <gtest/gtest.h>
#include <opencv2/imgproc.hpp>

#include <cmath>
#include <fstream>

using namespace otvec;
using namespace otvec::test;

namespace {

const std::vector<std::vector<cv::Point>> kLines = {
    {{20, 20}, {180, 30}, {150, 120}},
    {{40, 130}, {100, 60}},
};

// The image's ink: the lines drawn 3 px wide, black on white.
cv::Mat line_image() {
  cv::Mat img(160, 220, CV_8UC1, cv::Scalar(255));
  cv::polylines(img, kLines, false, cv::Scalar(0), 3, cv::LINE_8);
  return img;
}

InkMask mask_of(const cv::Mat& img) {
  InkMask m{img.cols, img.rows, std::vector<uint8_t>(static_cast<size_t>(img.cols) * img.rows)};
  for (int y = 0; y < img.rows; ++y)
    for (int x = 0; x < img.cols; ++x) m.ink[static_cast<size_t>(y) * img.cols + x] = img.at<uint8_t>(y, x) < 128;
  return m;
}

// The same lines as SVG strokes (pixel centres at +0.5), shifted by dx.
std::string write_lines_svg(const TempDir& dir, const std::string& name, double dx, double width = 3) {
  const std::string path = dir.path(name);
  std::ofstream out(path);
  out << "<svg xmlns=\"http://www.w3.org/2000/svg\" width=\"220\" height=\"160\" viewBox=\"0 0 220 160\">\n"
      << "<g fill=\"none\" stroke=\"black\" stroke-width=\"" << width << "\" stroke-linecap=\"round\" stroke-linejoin=\"round\">\n";
  for (const auto& line : kLines) {
    out << "<polyline points=\"";
    for (const auto& p : line) out << p.x + 0.5 + dx << "," << p.y + 0.5 << " ";
    out << "\"/>\n";
  }
  out << "</g></svg>\n";
  return path;
}

std::string write_text(const TempDir& dir, const std::string& name, const std::string& text) {
  const std::string path = dir.path(name);
  std::ofstream(path) << text;
  return path;
}

TEST(CompareInk, ExactTraceScoresOne) {
  TempDir dir;
  const InkMask image = mask_of(line_image());
  const InkMask drawn = render_svg_ink(write_lines_svg(dir, "exact.svg", 0), image.width, image.height);
  const InkScores s = compare_ink(image, drawn, 2);
  // Renderers differ in the pixels of a stroke's edge (anti-aliasing, then a threshold), never more.
  EXPECT_EQ(s.f, 1.0);
  EXPECT_LT(s.chamfer, 0.3);
  EXPECT_GT(s.iou, 0.5);
  EXPECT_LE(s.hausdorff, 2.0);
}

TEST(CompareInk, EmptySvgHasNoRecall) {
  TempDir dir;
  const InkMask image = mask_of(line_image());
  const std::string empty = write_text(dir, "empty.svg", "<svg xmlns=\"http://www.w3.org/2000/svg\" width=\"220\" height=\"160\"/>");
  const InkScores s = compare_ink(image, render_svg_ink(empty, image.width, image.height), 2);
  EXPECT_EQ(s.result_pixels, 0u);
  EXPECT_EQ(s.recall, 0.0);
  EXPECT_EQ(s.f, 0.0);
  EXPECT_TRUE(std::isinf(s.chamfer));
}

TEST(CompareInk, FartherShiftScoresWorse) {
  TempDir dir;
  const InkMask image = mask_of(line_image());
  const InkScores near = compare_ink(image, render_svg_ink(write_lines_svg(dir, "s1.svg", 1), 220, 160), 2);
  const InkScores far = compare_ink(image, render_svg_ink(write_lines_svg(dir, "s5.svg", 5), 220, 160), 2);
  EXPECT_GT(near.f, 0.95);
  EXPECT_LT(far.f, near.f - 0.3);
  EXPECT_GT(far.chamfer, near.chamfer + 1);
  EXPECT_GT(far.hausdorff, near.hausdorff);
}

TEST(CompareInk, RenderFitsTheDocumentToTheImage) {
  // A document in points with a viewBox twice the image: drawn at half scale, as a browser would.
  TempDir dir;
  const std::string svg = write_text(dir, "pt.svg",
      "<svg xmlns=\"http://www.w3.org/2000/svg\" width=\"300pt\" height=\"200pt\" viewBox=\"0 0 200 100\">"
      "<rect x=\"20\" y=\"20\" width=\"40\" height=\"20\" fill=\"black\"/></svg>");
  // The 200 x 100 viewBox fits a 100 x 50 image at scale 0.5: the rect covers x 10-30, y 10-20.
  const InkMask m = render_svg_ink(svg, 100, 50);
  EXPECT_EQ(m.count(), 20u * 10u);
  EXPECT_EQ(m.ink[15 * 100 + 20], 1);
  EXPECT_EQ(m.ink[5 * 100 + 20], 0);
  const SvgDrawing d = read_svg_drawing(svg, 100, 50);
  ASSERT_EQ(d.polylines.size(), 1u);
  EXPECT_NEAR(d.polylines[0].points[0].x, 10, 1e-9);
  EXPECT_NEAR(d.polylines[0].points[2].y, 20, 1e-9);
}

TEST(CompareSvg, CountsPathsAndNodes) {
  TempDir dir;
  const std::string svg = write_text(dir, "shapes.svg",
      "<svg xmlns=\"http://www.w3.org/2000/svg\" width=\"100\" height=\"100\">"
      "<defs><path d=\"M0 0 L5 5\"/></defs>"
      "<line x1=\"0\" y1=\"0\" x2=\"10\" y2=\"0\" stroke=\"black\"/>"
      "<polyline points=\"0,10 10,10 10,20 20,20\" fill=\"none\" stroke=\"black\"/>"
      "<path d=\"M0 30 L10 30 C20 30 20 40 30 40 Q40 40 40 50 Z\" fill=\"none\" stroke=\"black\"/>"
      "<g transform=\"translate(50,50) scale(2)\"><path d=\"m0 0 10 0 0 10z\" fill=\"none\" stroke=\"black\"/>"
      "<circle cx=\"5\" cy=\"5\" r=\"1\"/></g>"
      "</svg>");
  const SvgDrawing d = read_svg_drawing(svg, 100, 100);
  EXPECT_EQ(d.paths, 5u);                   // line, polyline, two paths, circle; <defs> skipped
  EXPECT_EQ(d.nodes, 2u + 4u + 4u + 3u + 1u);
  EXPECT_EQ(d.controls, 3u);                // C has two, Q one
  ASSERT_EQ(d.polylines.size(), 4u);
  EXPECT_FALSE(d.polylines[1].closed);
  EXPECT_EQ(d.polylines[1].points.size(), 4u);
  EXPECT_TRUE(d.polylines[2].closed);
  EXPECT_NEAR(d.polylines[2].points.back().x, 0, 1e-12);  // closed back to its start
  EXPECT_NEAR(d.polylines[2].points.back().y, 30, 1e-12);
  // The curves are flattened through their end points: (30, 40) and (40, 50) are on the line.
  bool hits_c = false, hits_q = false;
  for (const Vec2& p : d.polylines[2].points) {
    hits_c |= std::abs(p.x - 30) < 1e-9 && std::abs(p.y - 40) < 1e-9;
    hits_q |= std::abs(p.x - 40) < 1e-9 && std::abs(p.y - 50) < 1e-9;
  }
  EXPECT_TRUE(hits_c && hits_q);
  // The transformed relative path: (50,50) (70,50) (70,70), closed.
  const auto& t = d.polylines[3];
  ASSERT_EQ(t.points.size(), 4u);
  EXPECT_NEAR(t.points[1].x, 70, 1e-12);
  EXPECT_NEAR(t.points[1].y, 50, 1e-12);
  EXPECT_NEAR(t.points[2].y, 70, 1e-12);
  ASSERT_EQ(d.dots.size(), 1u);
  EXPECT_NEAR(d.dots[0].x, 60, 1e-12);
}

TEST(CompareSvg, ArcsAndCompactNumbers) {
  TempDir dir;
  // A half circle of radius 10 from (0, 0) to (20, 0), with flags and numbers written tightly.
  const std::string svg = write_text(dir, "arc.svg",
      "<svg xmlns=\"http://www.w3.org/2000/svg\" width=\"100\" height=\"100\">"
      "<path d=\"M0,0A10,10 0 0120,0M-.5.5l1-1\" fill=\"none\" stroke=\"black\"/></svg>");
  const SvgDrawing d = read_svg_drawing(svg, 100, 100);
  EXPECT_EQ(d.nodes, 4u);
  ASSERT_EQ(d.polylines.size(), 2u);
  for (const Vec2& p : d.polylines[0].points) EXPECT_NEAR(std::hypot(p.x - 10, p.y), 10, 1e-9);
  EXPECT_NEAR(d.polylines[0].points.back().x, 20, 1e-12);
  EXPECT_NEAR(d.polylines[1].points[0].x, -0.5, 1e-12);
  EXPECT_NEAR(d.polylines[1].points[1].y, -0.5, 1e-12);
}

TEST(CompareSvg, NotSvgIsAnError) {
  TempDir dir;
  const std::string bad = write_text(dir, "bad.svg", "this is not xml <<");
  EXPECT_THROW(read_svg_drawing(bad, 10, 10), InvalidInput);
  EXPECT_THROW(render_svg_ink(bad, 10, 10), InvalidInput);
  EXPECT_THROW(read_svg_drawing(dir.path("missing.svg"), 10, 10), IoError);
}

// The engine's result exported to SVG and read back as plain polylines.
DrawingCost cost_of_exported(const TempDir& dir, const std::vector<WeightedPoint>& pts, const ReconstructResult& res,
                             double w, double h) {
  PointSet input;
  input.points = pts;
  input.width = w;
  input.height = h;
  ExportOptions xo;
  xo.draw_isolated = true;
  write_result(dir.path("r.svg"), Format::Svg, ExportInput{res.result, input, "test"}, xo);
  const SvgDrawing d = read_svg_drawing(dir.path("r.svg"), w, h);
  std::vector<std::vector<Vec2>> lines;
  for (const auto& l : d.polylines) lines.push_back(l.points);
  return drawing_transport_cost(pts, lines, d.dots);
}

TEST(DrawingCost, AgreesWithTheEngineOnANoisyPolygon) {
  // A noisy square reduced to its four corners: recomputed from the drawn lines alone, the
  // normal cost agrees with the engine's and the total is never above it. (The engine's plan
  // sends the points around each corner to a ghost edge and so to the corner vertex; the missing
  // mass at one end of an edge shifts every tangential bin of it. The plan found from the lines
  // balances the ends, so its tangential part is lower.)
  TempDir dir;
  auto pts = sample_polyline({{20, 20}, {180, 20}, {180, 180}, {20, 180}}, true, 2000);
  add_noise(pts, 1.0, 7);
  ReconstructOptions o;
  o.target_vertices = 4;
  const ReconstructResult res = reconstruct(pts, o);
  ASSERT_EQ(res.result.edges.size(), 4u);
  const DrawingCost c = cost_of_exported(dir, pts, res, 200, 200);
  // (Within 15%: how many points near each corner the engine's plan gives the corner vertex
  // varies with the collapse order; the normal parts measured were 4-12% apart.)
  EXPECT_NEAR(c.normal_cost, res.result.normal_cost, 0.15 * res.result.normal_cost);
  EXPECT_LE(c.cost, 1.02 * res.result.cost);
  EXPECT_GE(c.cost, 0.6 * res.result.cost);
  EXPECT_EQ(c.segments, 4u);
  // Noise-free points on the square: the engine finds the square and both plans are the same.
  {
    const auto exact_pts = sample_polyline({{20, 20}, {180, 20}, {180, 180}, {20, 180}}, true, 2000);
    const ReconstructResult exact_res = reconstruct(exact_pts, o);
    const DrawingCost same = cost_of_exported(dir, exact_pts, exact_res, 200, 200);
    EXPECT_NEAR(same.cost, exact_res.result.cost, 0.01 * exact_res.result.cost);
  }
  // Noise-free points on the segments themselves: both plans are the exact one.
  const auto clean = sample_polyline({{20, 20}, {180, 20}, {180, 180}, {20, 180}}, true, 400);
  const std::vector<std::vector<Vec2>> square{{{20, 20}, {180, 20}, {180, 180}, {20, 180}, {20, 20}}};
  const DrawingCost exact = drawing_transport_cost(clean, square, {});
  // 100 equal points a side, evenly spaced at 1.6: each pays its bin's l^2/12 with l = 1.6.
  EXPECT_NEAR(exact.cost, std::sqrt(400 * 1.6 * 1.6 / 12), 0.05 * std::sqrt(400 * 1.6 * 1.6 / 12));
}

TEST(DrawingCost, NeverAboveTheEnginesPlanOnADrawing) {
  // On a drawing the engine's plan is bound to its triangulation (points near a line's ends go
  // to ghost edges); the plan found from the lines alone may only be cheaper, and not by much.
  TempDir dir;
  cv::Mat img(200, 260, CV_8UC1, cv::Scalar(255));
  cv::polylines(img, std::vector<std::vector<cv::Point>>{{{20, 20}, {230, 40}, {200, 180}, {30, 170}}}, true, cv::Scalar(0), 5);
  cv::line(img, {20, 20}, {200, 180}, cv::Scalar(0), 5);
  const std::string path = write_image(dir, "d.png", img);
  RasterOptions ro;
  ro.threshold_kind = ThresholdKind::Otsu;
  ro.stroke_widths = ro.contract = true;
  const PointSet pts = read_image_points(path, ro).points;
  ReconstructOptions o;
  o.tolerance = 1;
  o.tangential_tolerance = 3;
  const ReconstructResult res = reconstruct(pts.points, o);
  const DrawingCost c = cost_of_exported(dir, pts.points, res, 260, 200);
  EXPECT_LE(c.cost, 1.02 * res.result.cost);
  EXPECT_GE(c.cost, 0.6 * res.result.cost);
}

TEST(DrawingCost, NothingToGoToIsInfinite) {
  const std::vector<WeightedPoint> pts{{1, 1, 1, 0}};
  EXPECT_TRUE(std::isinf(drawing_transport_cost(pts, {}, {}).cost));
  // One dot: the vertex cost.
  EXPECT_NEAR(drawing_transport_cost(pts, {}, {{4, 5}}).cost, 5, 1e-12);
}

} // namespace

// An arc whose end is out of a double's range (a fuzzer's find: its step count was NaN cast to
// int) is refused with a message, not undefined behaviour.
TEST(CompareSvg, ArcsOutOfRangeAreRefused) {
  const std::string svg =
      "<svg xmlns=\"http://www.w3.org/2000/svg\" width=\"64\" height=\"48\">"
      "<path d=\"M 1 1 L 10 9 A 3 4 30 1 0 2e400 55\"/></svg>";
  EXPECT_THROW(otvec::parse_svg_drawing(svg, "arc.svg", 64, 48), otvec::InvalidInput);
  const std::string huge =
      "<svg xmlns=\"http://www.w3.org/2000/svg\" width=\"64\" height=\"48\">"
      "<path d=\"M 1 1 A 1e300 1e300 0 1 0 1e300 5\"/></svg>";
  try {
    for (const auto& l : otvec::parse_svg_drawing(huge, "huge.svg", 64, 48).polylines)
      for (const auto& p : l.points) EXPECT_TRUE(std::isfinite(p.x) && std::isfinite(p.y));
  } catch (const otvec::InvalidInput&) {
  }
}

// A coordinate in a double's range whose square is not (a fuzzer's find: a translate by 5e239
// made the transport cost NaN) is refused like one out of the range; one far off the page but
// not absurdly so is read and has a finite cost.
TEST(CompareSvg, CoordinatesTooFarOffThePageAreRefused) {
  const std::string far =
      "<svg xmlns=\"http://www.w3.org/2000/svg\" viewBox=\"0 0 64 24\">"
      "<g transform=\"translate(1,5e239) scale(2)\"><path d=\"M 1 1 L 10 55e232 55\"/></g></svg>";
  EXPECT_THROW(otvec::parse_svg_drawing(far, "far.svg", 64, 48), otvec::InvalidInput);
  const std::string off =
      "<svg xmlns=\"http://www.w3.org/2000/svg\" width=\"64\" height=\"48\">"
      "<path d=\"M 1 1 L 1e9 5\"/></svg>";
  const otvec::SvgDrawing d = otvec::parse_svg_drawing(off, "off.svg", 64, 48);
  ASSERT_EQ(d.polylines.size(), 1u);
  std::vector<std::vector<otvec::Vec2>> lines{d.polylines[0].points};
  const std::vector<otvec::WeightedPoint> pts{{1.5, 2.5, 1}, {30, 20, 2}, {60, 40, 0.5}};
  EXPECT_TRUE(std::isfinite(otvec::drawing_transport_cost(pts, lines, {}).cost));
}
