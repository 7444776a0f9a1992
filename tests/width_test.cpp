// Ink has width: strokes of any width give one centreline (thesis model vs otvec's).
#include "helpers.h"
#include "image_helpers.h"
#include "otvec/polylines.h"
#include "otvec/raster.h"
#include "otvec/reconstruct.h"

#include <gtest/gtest.h>
#include <opencv2/imgproc.hpp>

#include <cmath>

using namespace otvec;
using namespace otvec::test;

namespace {

// The default pipeline of the command line for images.
Reconstruction vectorize(const std::string& path, bool width_model = true) {
  RasterOptions ro;
  ro.threshold_kind = ThresholdKind::Otsu;
  ro.stroke_widths = width_model;
  ro.contract = width_model;
  const RasterPoints rp = read_image_points(path, ro);
  ReconstructOptions eo;
  eo.tolerance = 1;
  eo.tangential_tolerance = 3;
  return reconstruct(rp.points.points, eo).result;
}

double total_length(const Reconstruction& r) {
  double l = 0;
  for (const ResultEdge& e : r.edges) l += std::hypot(r.vertices[e.a].x - r.vertices[e.b].x, r.vertices[e.a].y - r.vertices[e.b].y);
  return l;
}

} // namespace

// A straight stroke 20 px wide gives one segment along its axis, about 20 px wide.
TEST(Width, WideStrokeIsOneSegment) {
  TempDir dir;
  cv::Mat img(120, 400, CV_8UC1, cv::Scalar(255));
  cv::rectangle(img, {40, 50}, {359, 69}, cv::Scalar(0), cv::FILLED);  // rows 50..69: 20 px
  const Reconstruction r = vectorize(write_image(dir, "band.png", img));
  ASSERT_EQ(r.edges.size(), 1u);
  EXPECT_NEAR(r.edges[0].width, 20, 2);
  for (const Vec2& v : r.vertices) EXPECT_NEAR(v.y, 60, 0.5);
  const std::vector<Polyline> ps = chain_polylines(r);
  ASSERT_EQ(ps.size(), 1u);
  EXPECT_NEAR(polyline_width(r, ps[0]), 20, 2);
  EXPECT_NEAR(total_length(r), 320, 25);  // the axis, less at most the half-width at each end
}

// A 2 px stroke gives one chain, not two parallel ones.
TEST(Width, ThinStrokeIsOneChain) {
  TempDir dir;
  cv::Mat img(120, 400, CV_8UC1, cv::Scalar(255));
  cv::rectangle(img, {40, 50}, {359, 51}, cv::Scalar(0), cv::FILLED);
  const Reconstruction r = vectorize(write_image(dir, "thin.png", img));
  EXPECT_EQ(chain_polylines(r).size(), 1u);
  for (const Vec2& v : r.vertices) EXPECT_NEAR(v.y, 51, 0.5);
  EXPECT_NEAR(total_length(r), 320, 4);
}

// On a 7 px drawn polygon the thesis's model (no width) draws more than the strokes' length
// (bands and doubled lines); otvec's width model stays within 10% of it.
TEST(Width, WidthModelRemovesBands) {
  TempDir dir;
  const std::vector<cv::Point> corners = {{40, 40}, {360, 60}, {330, 260}, {60, 230}};
  const std::string path = write_image(dir, "poly.png", draw_polygon(400, 300, corners, 7));
  double perimeter = 0;
  for (size_t i = 0; i < corners.size(); ++i) {
    const cv::Point a = corners[i], b = corners[(i + 1) % corners.size()];
    perimeter += std::hypot(a.x - b.x, a.y - b.y);
  }
  const Reconstruction with = vectorize(path, true), without = vectorize(path, false);
  EXPECT_NEAR(total_length(with), perimeter, 0.1 * perimeter);
  EXPECT_GT(total_length(without), 1.3 * perimeter);
  EXPECT_FALSE(has_crossing_edges(with));
}

// Exact pixel-centre input (cocircular and collinear everywhere) reaches the requested count.
TEST(Width, PixelCentresReachTheTarget) {
  TempDir dir;
  const std::vector<cv::Point> corners = {{20, 20}, {180, 30}, {150, 170}, {30, 150}};
  RasterOptions ro;
  ro.threshold_kind = ThresholdKind::Otsu;
  const RasterPoints rp = read_image_points(write_image(dir, "grid.png", draw_polygon(200, 200, corners, 5)), ro);
  for (size_t target : {200u, 40u, 4u}) {
    ReconstructOptions eo;
    eo.target_vertices = target;
    const ReconstructResult res = reconstruct(rp.points.points, eo);
    EXPECT_EQ(res.result.vertices.size(), target);
    EXPECT_TRUE(res.result.complete);
  }
}
