#pragma once
// What the clean-up's tests share: results built by hand, and checks of their vertices.
#include "helpers.h"
#include "otvec/tidy.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <functional>

namespace otvec::test {

// A result built by hand: edges with mass proportional to length (ink density `density`).
struct Builder {
  Reconstruction r;
  int vertex(double x, double y) {
    r.vertices.push_back({x, y});
    r.vertex_mass.push_back(0);
    return static_cast<int>(r.vertices.size()) - 1;
  }
  void edge(int a, int b, double width, double density = 1) {
    ResultEdge e;
    e.a = a;
    e.b = b;
    e.width = width;
    e.mass = density * std::hypot(r.vertices[a].x - r.vertices[b].x, r.vertices[a].y - r.vertices[b].y);
    e.normal = 0.01 * e.mass;
    e.tangential = 0.01 * e.mass;
    r.edges.push_back(e);
  }
  // A chain of edges through the points, in order; its vertices.
  std::vector<int> path(std::initializer_list<Vec2> points, double width, double density = 1) {
    std::vector<int> v;
    for (const Vec2& p : points) {
      v.push_back(vertex(p.x, p.y));
      if (v.size() > 1) edge(v[v.size() - 2], v.back(), width, density);
    }
    return v;
  }
};

// Isolated vertices are vertices with mass: result_mass counts them.
inline double mass_of(const Reconstruction& r) { return result_mass(r); }

// The vertices of degree d, by position.
inline std::vector<Vec2> with_degree(const Reconstruction& r, int d) {
  std::vector<Vec2> out;
  const auto deg = degrees(r);
  for (size_t v = 0; v < deg.size(); ++v)
    if (deg[v] == d) out.push_back(r.vertices[v]);
  return out;
}

// Exactly one vertex of degree d, within tol of (x, y).
inline void expect_one_of_degree(const Reconstruction& r, int d, double x, double y, double tol) {
  const auto v = with_degree(r, d);
  ASSERT_EQ(v.size(), 1u);
  EXPECT_NEAR(v[0].x, x, tol);
  EXPECT_NEAR(v[0].y, y, tol);
}

} // namespace otvec::test
