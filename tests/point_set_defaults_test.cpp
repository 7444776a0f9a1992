// A point set's default tolerance comes from the data: its spacing, or the scatter of a noisy
// line sampled densely; outliers are left as isolated vertices.
#include "otvec/point_set.h"
#include "otvec/vectorize.h"

#include <gtest/gtest.h>

#include <cmath>
#include <random>

namespace otvec {
namespace {

constexpr double kPi = 3.14159265358979323846;

// n points uniformly at random along a flower r = 300 + 80 cos(5t) about (500, 500), each moved
// by Gaussian noise of `sigma`, the coordinates then scaled by `scale`.
PointSet flower(size_t n, double sigma, double scale, unsigned seed) {
  std::mt19937_64 rng(seed);
  std::uniform_real_distribution<double> u(0, 2 * kPi);
  std::normal_distribution<double> g(0, sigma > 0 ? sigma : 1);
  PointSet s;
  for (size_t i = 0; i < n; ++i) {
    const double t = u(rng), r = 300 + 80 * std::cos(5 * t);
    const double dx = sigma > 0 ? g(rng) : 0, dy = sigma > 0 ? g(rng) : 0;
    s.points.push_back({scale * (500 + r * std::cos(t) + dx), scale * (500 + r * std::sin(t) + dy), 1});
  }
  return s;
}

// Distance from p to the flower (the nearest of 20,000 samples of it), in unscaled units.
double off_flower(Vec2 p, double scale) {
  double best = 1e300;
  for (int i = 0; i < 20000; ++i) {
    const double t = 2 * kPi * i / 20000, r = 300 + 80 * std::cos(5 * t);
    best = std::min(best, std::hypot(p.x / scale - 500 - r * std::cos(t), p.y / scale - 500 - r * std::sin(t)));
  }
  return best;
}

size_t kept_vertices(const Reconstruction& r) {
  std::vector<char> used(r.vertices.size(), 0);
  for (const ResultEdge& e : r.edges) used[static_cast<size_t>(e.a)] = used[static_cast<size_t>(e.b)] = 1;
  return static_cast<size_t>(std::count(used.begin(), used.end(), 1));
}

TEST(PointSetDefaults, CleanSamplesComeBackAsTheirCurveAtAnyScale) {
  // 5,000 points along about 2,600 units of curve; the same set ten times larger.
  const VectorizeResult a = vectorize_points(flower(5000, 0, 1, 3), {}, "flower");
  const VectorizeResult b = vectorize_points(flower(5000, 0, 10, 3), {}, "flower x10");
  const Reconstruction& r = a.reconstruction.result;
  EXPECT_GT(r.edges.size(), 100u);
  // No more edges than vertices on it (a loop, not a band), every vertex on the curve.
  EXPECT_LE(r.edges.size(), kept_vertices(r) + 2);
  for (const ResultEdge& e : r.edges) EXPECT_LT(off_flower(r.vertices[static_cast<size_t>(e.a)], 1), 1.0);
  // The tolerance follows the spacing: the larger set gives the same drawing.
  EXPECT_NEAR(static_cast<double>(b.reconstruction.result.edges.size()), static_cast<double>(r.edges.size()),
              0.05 * static_cast<double>(r.edges.size()));
}

TEST(PointSetDefaults, ADenseNoisyLineIsALineNotABandOfTriangles) {
  // 200,000 points with noise of 0.5 units across the curve.
  const VectorizeResult v = vectorize_points(flower(200000, 0.5, 1, 5), {}, "noisy flower");
  const Reconstruction& r = v.reconstruction.result;
  ASSERT_GT(r.edges.size(), 30u);
  EXPECT_LE(static_cast<double>(r.edges.size()), 1.1 * static_cast<double>(kept_vertices(r)));
  // Every vertex within 8 sigmas of the curve (the tolerance is 6).
  for (const ResultEdge& e : r.edges) EXPECT_LT(off_flower(r.vertices[static_cast<size_t>(e.a)], 1), 4.0);
}

TEST(PointSetDefaults, OutliersAreLeftOutOfTheLines) {
  // 4,000 points on the curve and 1,000 uniform in its box.
  PointSet s = flower(4000, 0, 1, 7);
  std::mt19937_64 rng(11);
  std::uniform_real_distribution<double> u(120, 880);
  for (int i = 0; i < 1000; ++i) s.points.push_back({u(rng), u(rng), 1});
  const VectorizeResult v = vectorize_points(s, {}, "flower with outliers");
  const Reconstruction& r = v.reconstruction.result;
  ASSERT_GT(r.edges.size(), 100u);
  // Nearly every edge lies on the curve; the outliers end as isolated vertices.
  size_t off = 0;
  for (const ResultEdge& e : r.edges)
    off += off_flower(r.vertices[static_cast<size_t>(e.a)], 1) > 2 || off_flower(r.vertices[static_cast<size_t>(e.b)], 1) > 2;
  EXPECT_LT(off, r.edges.size() / 50);
  EXPECT_GT(r.isolated.size(), 500u);
}

} // namespace
} // namespace otvec
