#include "helpers.h"

#include <CGAL/Exact_predicates_exact_constructions_kernel.h>
#include <CGAL/intersections.h>

#include <cmath>
#include <random>

namespace otvec::test {

std::vector<WeightedPoint> sample_polyline(const std::vector<Vec2>& corners, bool closed, int n) {
  const size_t ns = closed ? corners.size() : corners.size() - 1;
  std::vector<double> len(ns);
  double total = 0;
  for (size_t i = 0; i < ns; ++i) {
    const Vec2 a = corners[i], b = corners[(i + 1) % corners.size()];
    len[i] = std::hypot(b.x - a.x, b.y - a.y);
    total += len[i];
  }
  std::vector<WeightedPoint> out;
  out.reserve(n);
  for (int k = 0; k < n; ++k) {
    double s = (closed ? (k + 0.5) / n : static_cast<double>(k) / (n - 1)) * total;
    size_t i = 0;
    while (i + 1 < ns && s > len[i]) { s -= len[i]; ++i; }
    const Vec2 a = corners[i], b = corners[(i + 1) % corners.size()];
    const double u = std::min(1.0, s / len[i]);
    out.push_back({a.x + u * (b.x - a.x), a.y + u * (b.y - a.y), 1.0});
  }
  return out;
}

void add_noise(std::vector<WeightedPoint>& points, double sigma, uint64_t seed) {
  std::mt19937_64 rng(seed);
  std::normal_distribution<double> g(0, sigma);
  for (WeightedPoint& p : points) { p.x += g(rng); p.y += g(rng); }
}

void add_outliers(std::vector<WeightedPoint>& points, int n, double x0, double y0, double x1, double y1,
                  uint64_t seed) {
  std::mt19937_64 rng(seed);
  std::uniform_real_distribution<double> ux(x0, x1), uy(y0, y1);
  for (int i = 0; i < n; ++i) points.push_back({ux(rng), uy(rng), 1.0});
}

std::vector<Vec2> star_corners(int tips, double r, double r_in, Vec2 c) {
  std::vector<Vec2> out;
  for (int i = 0; i < 2 * tips; ++i) {
    const double a = M_PI / 2 + i * M_PI / tips;
    const double rr = i % 2 == 0 ? r : r_in;
    out.push_back({c.x + rr * std::cos(a), c.y + rr * std::sin(a)});
  }
  return out;
}

bool has_crossing_edges(const Reconstruction& r) {
  using K = CGAL::Exact_predicates_exact_constructions_kernel;
  std::vector<K::Segment_2> segs;
  for (const ResultEdge& e : r.edges) {
    const Vec2 a = r.vertices[e.a], b = r.vertices[e.b];
    segs.push_back({K::Point_2(a.x, a.y), K::Point_2(b.x, b.y)});
  }
  for (size_t i = 0; i < segs.size(); ++i) {
    for (size_t j = i + 1; j < segs.size(); ++j) {
      const auto x = CGAL::intersection(segs[i], segs[j]);
      if (!x) continue;
      const K::Point_2* p = boost::get<K::Point_2>(&*x);
      if (!p) return true;  // overlapping segments
      const bool shared = (*p == segs[i].source() || *p == segs[i].target()) &&
                          (*p == segs[j].source() || *p == segs[j].target());
      if (!shared) return true;
    }
  }
  return false;
}

double result_mass(const Reconstruction& r) {
  double m = 0;
  for (const ResultEdge& e : r.edges) m += e.mass;
  for (const ResultEdge& e : r.filtered_edges) m += e.mass;
  for (double v : r.vertex_mass) m += v;
  return m;
}

std::vector<int> degrees(const Reconstruction& r) {
  std::vector<int> d(r.vertices.size(), 0);
  for (const ResultEdge& e : r.edges) { d[e.a]++; d[e.b]++; }
  return d;
}

} // namespace otvec::test
