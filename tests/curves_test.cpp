// The curve stage: shapes drawn with OpenCV come back as few pieces close to the drawing, corners
// stay corners, straight lines stay single segments, and the pieces meet smoothly elsewhere.
#include "helpers.h"
#include "image_helpers.h"
#include "otvec/curves.h"
#include "otvec/export.h"
#include "otvec/polylines.h"
#include "otvec/vectorize.h"

#include <gtest/gtest.h>
#include <opencv2/imgproc.hpp>

#include <cmath>

namespace otvec {
namespace {

constexpr double kPi = 3.14159265358979323846;
// A piece's samples lie within the tolerance RMS and each within 1.25 times it (0.5 px on images).
constexpr double kPeak = 1.25 * 0.5;

VectorizeResult run_on(const cv::Mat& gray) {
  VectorizeOptions o;
  o.curves = true;
  return vectorize_pixels(test::pixel_view(gray), o, "test");
}

size_t pieces(const Reconstruction& r) {
  size_t n = 0;
  for (const CurvePath& c : r.curves) n += c.pieces.size();
  return n;
}

// Points along every path, 0.02 px apart at most.
std::vector<Vec2> dense(const Reconstruction& r) {
  std::vector<Vec2> out;
  for (const CurvePath& c : r.curves)
    for (const Vec2& p : flatten_curve(c, 0.005)) out.push_back(p);
  return out;
}

// The tangent leaving a piece's start and arriving at its end (straight pieces: the chord).
Vec2 unit(double x, double y) {
  const double n = std::hypot(x, y);
  return {x / n, y / n};
}

TEST(Curves, CircleIsFewPiecesOnTheCircle) {
  cv::Mat img(300, 300, CV_8U, cv::Scalar(255));
  const double cx = 150.5, cy = 150.5, radius = 100;
  cv::circle(img, cv::Point(150, 150) * 16, static_cast<int>(radius * 16), cv::Scalar(0), 3, cv::LINE_AA, 4);
  const VectorizeResult v = run_on(img);
  const Reconstruction& r = v.reconstruction.result;
  ASSERT_EQ(r.curves.size(), 1u);
  EXPECT_TRUE(r.curves[0].closed);
  EXPECT_LE(pieces(r), 8u);  // a circle is four cubics to 0.03% of its radius
  size_t polygon = r.vertices.size();
  EXPECT_LT(pieces(r), polygon);
  // Within 0.3 px RMS (the contracted ink itself wanders by about 0.3 px), and everywhere within
  // the fit's own bound: 1.25 times the 0.5 px tolerance.
  double worst = 0, sq = 0;
  const std::vector<Vec2> pts = dense(r);
  for (const Vec2& p : pts) {
    const double e = std::abs(std::hypot(p.x - cx, p.y - cy) - radius);
    worst = std::max(worst, e);
    sq += e * e;
  }
  EXPECT_LT(std::sqrt(sq / pts.size()), 0.3) << "pieces " << pieces(r) << ", polygon vertices " << polygon;
  EXPECT_LT(worst, kPeak);
}

TEST(Curves, SpiralIsFewPiecesOnTheSpiral) {
  cv::Mat img(400, 400, CV_8U, cv::Scalar(255));
  // r = 15 + 9 theta over three turns, drawn as a fine polyline (1/16 px coordinates).
  std::vector<cv::Point> pts;
  auto at = [](double t) { return std::pair{200.5 + (15 + 9 * t) * std::cos(t), 200.5 + (15 + 9 * t) * std::sin(t)}; };
  for (double t = 0; t <= 6 * kPi; t += 0.01) {
    auto [x, y] = at(t);
    pts.emplace_back(static_cast<int>(std::lround((x - 0.5) * 16)), static_cast<int>(std::lround((y - 0.5) * 16)));
  }
  cv::polylines(img, pts, false, cv::Scalar(0), 3, cv::LINE_AA, 4);
  const VectorizeResult v = run_on(img);
  const Reconstruction& r = v.reconstruction.result;
  ASSERT_GE(r.curves.size(), 1u);
  EXPECT_LE(pieces(r), 24u);  // three turns
  EXPECT_LT(pieces(r), r.vertices.size() / 2);
  // The distance from each point of the curves to the spiral (its nearest sample), away from the
  // two ends, where the stroke's round caps end it.
  std::vector<std::pair<double, double>> spiral;
  for (double t = 0; t <= 6 * kPi; t += 0.0005) spiral.push_back(at(t));
  double worst = 0, sq = 0, worst_t = 0;
  size_t counted = 0;
  for (const Vec2& p : dense(r)) {
    double best = 1e9;
    size_t k = 0;
    for (size_t i = 0; i < spiral.size(); ++i) {
      const double d = std::hypot(p.x - spiral[i].first, p.y - spiral[i].second);
      if (d < best) best = d, k = i;
    }
    if (k < 200 || k + 200 >= spiral.size()) continue;
    if (best > worst) worst_t = static_cast<double>(k) * 0.0005;
    worst = std::max(worst, best);
    sq += best * best;
    ++counted;
  }
  ASSERT_GT(counted, 1000u);
  EXPECT_LT(std::sqrt(sq / counted), 0.3) << "pieces " << pieces(r);
  EXPECT_LT(worst, kPeak) << "at theta " << worst_t;
}

TEST(Curves, SquareKeepsItsFourCorners) {
  cv::Mat img(200, 200, CV_8U, cv::Scalar(255));
  cv::rectangle(img, cv::Point(40, 40), cv::Point(160, 160), cv::Scalar(0), 3);
  const Reconstruction& r = run_on(img).reconstruction.result;
  ASSERT_EQ(r.curves.size(), 1u);
  const CurvePath& c = r.curves[0];
  EXPECT_TRUE(c.closed);
  ASSERT_EQ(c.pieces.size(), 4u);
  for (const CurvePiece& p : c.pieces) {
    EXPECT_TRUE(p.straight);
    EXPECT_TRUE(p.corner);
    EXPECT_NEAR(std::min(std::abs(p.end.x - 41), std::abs(p.end.x - 159.5)), 0, 1.5);
  }
}

TEST(Curves, StraightLineStaysOneSegment) {
  cv::Mat img(200, 300, CV_8U, cv::Scalar(255));
  cv::line(img, cv::Point(20, 30), cv::Point(280, 170), cv::Scalar(0), 3, cv::LINE_AA);
  const Reconstruction& r = run_on(img).reconstruction.result;
  ASSERT_EQ(r.curves.size(), 1u);
  ASSERT_EQ(r.curves[0].pieces.size(), 1u);
  EXPECT_TRUE(r.curves[0].pieces[0].straight);
}

// At every node inside a path that is not a corner, the two pieces leave in the same direction.
void expect_smooth_joins(const Reconstruction& r) {
  size_t joins = 0;
  for (const CurvePath& c : r.curves) {
    const size_t n = c.pieces.size();
    for (size_t i = 0; i + (c.closed ? 0 : 1) < n; ++i) {
      const CurvePiece& a = c.pieces[i];
      const CurvePiece& b = c.pieces[(i + 1) % n];
      if (a.corner) continue;
      const Vec2 from = i > 0 ? c.pieces[i - 1].end : c.start;
      const Vec2 in = a.straight ? unit(a.end.x - from.x, a.end.y - from.y) : unit(a.end.x - a.c2.x, a.end.y - a.c2.y);
      const Vec2 out = b.straight ? unit(b.end.x - a.end.x, b.end.y - a.end.y) : unit(b.c1.x - a.end.x, b.c1.y - a.end.y);
      const double angle = std::acos(std::clamp(in.x * out.x + in.y * out.y, -1.0, 1.0)) * 180 / kPi;
      EXPECT_LT(angle, 2.0) << "join " << i << " of a path of " << n;
      ++joins;
    }
  }
  EXPECT_GT(joins, 0u);
}

TEST(Curves, PiecesMeetSmoothlyWhereThereIsNoCorner) {
  cv::Mat img(400, 400, CV_8U, cv::Scalar(255));
  cv::ellipse(img, cv::Point(200, 200), cv::Size(150, 60), 20, 0, 360, cv::Scalar(0), 3, cv::LINE_AA);
  std::vector<cv::Point> wave;
  for (int x = 20; x < 380; ++x) wave.emplace_back(x, static_cast<int>(350 + 25 * std::sin(x / 30.0)));
  cv::polylines(img, wave, false, cv::Scalar(0), 3, cv::LINE_AA);
  expect_smooth_joins(run_on(img).reconstruction.result);
}

TEST(Curves, FitPolylineDirectly) {
  // A hand-made polyline: an L with a rounded stretch; the ends stay where they were.
  Reconstruction r;
  for (int i = 0; i <= 20; ++i) r.vertices.push_back({10.0 * i, 0});
  for (int i = 1; i <= 8; ++i) r.vertices.push_back({200 + 30 * std::sin(i * kPi / 16), 30 - 30 * std::cos(i * kPi / 16)});
  r.vertices.push_back({230, 130});
  for (size_t i = 0; i + 1 < r.vertices.size(); ++i) r.edges.push_back({static_cast<int>(i), static_cast<int>(i + 1), 1, 0, 0, 0, 2});
  fit_curves(r, CurveOptions{});
  ASSERT_EQ(r.curves.size(), 1u);
  const CurvePath& c = r.curves[0];
  EXPECT_DOUBLE_EQ(c.start.x, 0);
  EXPECT_DOUBLE_EQ(c.pieces.back().end.y, 130);
  EXPECT_LE(c.pieces.size(), 5u);
  // The long straight run stays on its line.
  EXPECT_NEAR(c.pieces.front().c1.y, 0, 1e-9);
  EXPECT_NEAR(c.pieces.front().c2.y, 0, 0.5);
  EXPECT_DOUBLE_EQ(c.width, 2);
  expect_smooth_joins(r);
  // Without ink the polyline is fitted: every vertex lies within the tolerance of the curves.
  const std::vector<Vec2> pts = flatten_curve(c, 0.001);
  for (const Vec2& v : r.vertices) {
    double best = 1e9;
    for (size_t i = 1; i < pts.size(); ++i) {
      const Vec2 a = pts[i - 1], b = pts[i];
      const double dx = b.x - a.x, dy = b.y - a.y, len2 = dx * dx + dy * dy;
      const double t = len2 > 0 ? std::clamp(((v.x - a.x) * dx + (v.y - a.y) * dy) / len2, 0.0, 1.0) : 0;
      best = std::min(best, std::hypot(v.x - a.x - t * dx, v.y - a.y - t * dy));
    }
    EXPECT_LT(best, CurveOptions{}.tolerance) << v.x << "," << v.y;
  }
}

// Ink of another stroke within reach (a second ridge 7 px beside a 12 px wide stroke, or specks)
// does not pull the curve off its own stroke's ink.
TEST(Curves, InkOfAStrokeBesideDoesNotPullTheCurve) {
  // Half a circle of radius 100 as a polyline, its ink on the circle and, over 40 degrees, a
  // second ridge 7 px outside it.
  Reconstruction r;
  for (int i = 0; i <= 18; ++i) r.vertices.push_back({100 * std::cos(i * kPi / 18), 100 * std::sin(i * kPi / 18)});
  for (int i = 0; i < 18; ++i) r.edges.push_back({i, i + 1, 50, 0, 0, 0, 12});
  std::vector<WeightedPoint> ink;
  for (double t = 0; t <= kPi; t += 0.005) ink.push_back({100 * std::cos(t), 100 * std::sin(t), 1});
  for (double t = kPi / 3; t <= kPi / 3 + 2 * kPi / 9; t += 0.005) ink.push_back({107 * std::cos(t), 107 * std::sin(t), 1});
  fit_curves(r, CurveOptions{}, ink);
  ASSERT_EQ(r.curves.size(), 1u);
  double worst = 0;
  for (const Vec2& p : flatten_curve(r.curves[0], 0.01)) worst = std::max(worst, std::abs(std::hypot(p.x, p.y) - 100));
  EXPECT_LT(worst, kPeak);  // (averaged with the second ridge: 3.9 px)
}

// The clean-up leaves no two edges crossing; the curves keep it so (checked with CGAL's exact
// intersections on the curves' chords), on noisy drawings of crossing strokes and loops.
TEST(Curves, CurvesDoNotCross) {
  size_t paths = 0;
  for (int seed = 1; seed <= 12; ++seed) {
    cv::Mat img(240, 240, CV_8U, cv::Scalar(235));
    cv::RNG rng(seed);
    for (int i = 0; i < 8; ++i)
      cv::line(img, {rng.uniform(10, 230), rng.uniform(10, 230)}, {rng.uniform(10, 230), rng.uniform(10, 230)},
               cv::Scalar(20), rng.uniform(2, 5), cv::LINE_AA);
    cv::circle(img, {120, 120}, rng.uniform(20, 80), cv::Scalar(30), 3, cv::LINE_AA);
    cv::Mat noise(img.size(), CV_8S);
    cv::randn(noise, 0, 40);
    cv::add(img, noise, img, cv::noArray(), CV_8U);
    const Reconstruction& r = run_on(img).reconstruction.result;
    Reconstruction chords;
    for (const CurvePath& c : r.curves) {
      const std::vector<Vec2> p = flatten_curve(c, 0.1);
      for (size_t i = 1; i < p.size(); ++i) {
        chords.vertices.push_back(p[i - 1]);
        chords.vertices.push_back(p[i]);
        const int n = static_cast<int>(chords.vertices.size());
        chords.edges.push_back({n - 2, n - 1, 1, 0, 0, 0, 1});
      }
    }
    paths += r.curves.size();
    EXPECT_FALSE(test::has_crossing_edges(chords)) << "seed " << seed;
  }
  EXPECT_GT(paths, 20u);
}

TEST(Curves, ExportersDrawTheCurvesWhereAsked) {
  cv::Mat img(300, 300, CV_8U, cv::Scalar(255));
  cv::circle(img, cv::Point(150, 150), 90, cv::Scalar(0), 3, cv::LINE_AA);
  const VectorizeResult v = run_on(img);
  const ExportInput in{v.reconstruction.result, v.input, "circle"};
  ExportOptions auto_curves;
  const std::string svg = result_bytes(Format::Svg, in, auto_curves);
  EXPECT_NE(svg.find(" C"), std::string::npos);
  const std::string txt = result_bytes(Format::Txt, in, auto_curves);
  EXPECT_EQ(std::count(txt.begin(), txt.end(), '\n'), static_cast<long>(v.reconstruction.result.edges.size()));
  ExportOptions on = auto_curves;
  on.curves = CurveUse::On;
  const std::string flat = result_bytes(Format::Txt, in, on);
  EXPECT_GT(std::count(flat.begin(), flat.end(), '\n'), static_cast<long>(v.reconstruction.result.edges.size()));
  on.dxf_splines = true;
  const std::string dxf = result_bytes(Format::Dxf, in, on);
  EXPECT_NE(dxf.find("SPLINE"), std::string::npos);
  ExportOptions off = auto_curves;
  off.curves = CurveUse::Off;
  EXPECT_EQ(result_bytes(Format::Svg, in, off).find(" C"), std::string::npos);
  EXPECT_NE(result_bytes(Format::Json, in, off).find("\"curves\""), std::string::npos);  // the data says what was fitted
}

// A stroke whose ink wavers by 1 px either side of its course every 60 px, its polyline 13
// vertices on that course (an arc): the polyline is 0.76 px RMS from the ink, over the 0.5 px
// tolerance, and the curve is not held closer than that, so it does not follow the waves one by
// one: at most two pieces (it took 6 with the tolerance alone), and no farther from the ink on
// average than the polyline.
TEST(Curves, AWaveringStrokeIsNoMorePiecesThanItsPolyline) {
  const double radius = 300, span = 1.2;  // radians
  const int edges = 12;
  Reconstruction r;
  for (int i = 0; i <= edges; ++i) r.vertices.push_back({radius * std::sin(span * (i - edges / 2) / edges), radius * std::cos(span * (i - edges / 2) / edges)});
  for (int i = 0; i < edges; ++i) r.edges.push_back({i, i + 1, 50, 0, 0, 0, 3});
  std::vector<WeightedPoint> ink;
  for (double t = -span / 2; t <= span / 2; t += 0.0005) {
    const double rr = radius + 1.0 * std::sin(2 * kPi * radius * t / 60);
    ink.push_back({rr * std::sin(t), rr * std::cos(t), 1});
  }
  auto rms_from = [&](const std::vector<Vec2>& line) {
    double sq = 0;
    for (const WeightedPoint& q : ink) {
      double best = 1e18;
      for (size_t i = 1; i < line.size(); ++i) {
        const double ux = line[i].x - line[i - 1].x, uy = line[i].y - line[i - 1].y;
        const double t = std::clamp(((q.x - line[i - 1].x) * ux + (q.y - line[i - 1].y) * uy) / (ux * ux + uy * uy), 0.0, 1.0);
        best = std::min(best, std::hypot(q.x - line[i - 1].x - t * ux, q.y - line[i - 1].y - t * uy));
      }
      sq += best * best;
    }
    return std::sqrt(sq / static_cast<double>(ink.size()));
  };
  const double polyline = rms_from(r.vertices);
  EXPECT_GT(polyline, 0.5);
  fit_curves(r, CurveOptions{}, ink);
  ASSERT_EQ(r.curves.size(), 1u);
  EXPECT_LE(r.curves[0].pieces.size(), 2u);
  EXPECT_LE(rms_from(flatten_curve(r.curves[0], 0.01)), polyline);
}

} // namespace
} // namespace otvec
