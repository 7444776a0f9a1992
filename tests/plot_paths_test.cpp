// The drawn paths: every edge once, joins through junctions, width classes, pen order against
// brute force and against a plain nearest-neighbour + 2-opt.
#include "export/pen_order.h"
#include "otvec/curves.h"
#include "otvec/plot_paths.h"
#include "otvec/polylines.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <map>
#include <numeric>
#include <random>

namespace otvec {
namespace {

ResultEdge edge(int a, int b, double width = 0) {
  ResultEdge e;
  e.a = a;
  e.b = b;
  e.mass = 1;
  e.width = width;
  return e;
}

double dist(Vec2 a, Vec2 b) { return std::hypot(a.x - b.x, a.y - b.y); }

// How many times each edge of r is drawn by the paths (matched by its ends' positions).
std::vector<int> times_drawn(const Reconstruction& r, const PlotPaths& p) {
  std::map<std::pair<double, double>, int> vertex;
  for (size_t v = 0; v < r.vertices.size(); ++v) vertex[{r.vertices[v].x, r.vertices[v].y}] = static_cast<int>(v);
  std::map<std::pair<int, int>, int> index;
  for (size_t e = 0; e < r.edges.size(); ++e) index[std::minmax(r.edges[e].a, r.edges[e].b)] = static_cast<int>(e);
  std::vector<int> drawn(r.edges.size(), 0);
  for (const CurvePath& c : p.paths) {
    Vec2 at = c.start;
    for (const CurvePiece& q : c.pieces) {
      const auto e = index.find(std::minmax(vertex.at({at.x, at.y}), vertex.at({q.end.x, q.end.y})));
      if (e != index.end()) ++drawn[e->second];
      else ADD_FAILURE() << "a piece that is no edge";
      at = q.end;
    }
    if (c.closed) {
      EXPECT_EQ(dist(at, c.start), 0);
    }
  }
  return drawn;
}

// A rows x cols lattice, spacing 10, slightly jittered, edges along rows and columns.
Reconstruction lattice(int rows, int cols, std::mt19937& rng) {
  std::uniform_real_distribution<double> j(-1, 1);
  Reconstruction r;
  for (int y = 0; y < rows; ++y)
    for (int x = 0; x < cols; ++x) r.vertices.push_back({10.0 * x + j(rng), 10.0 * y + j(rng)});
  r.vertex_mass.assign(r.vertices.size(), 1);
  for (int y = 0; y < rows; ++y)
    for (int x = 0; x < cols; ++x) {
      if (x + 1 < cols) r.edges.push_back(edge(y * cols + x, y * cols + x + 1, 2));
      if (y + 1 < rows) r.edges.push_back(edge(y * cols + x, (y + 1) * cols + x, 2));
    }
  return r;
}

TEST(PlotPaths, LatticeLinesBecomeOneStrokeEach) {
  std::mt19937 rng(3);
  const Reconstruction r = lattice(6, 5, rng);
  PlotOptions o;
  const PlotPaths p = plot_paths(r, o);
  // The 4 inner rows and 3 inner columns each one path, straight through the junctions; the
  // border (its corners are no junctions) one closed ring.
  ASSERT_EQ(p.paths.size(), 4u + 3u + 1u);
  for (int d : times_drawn(r, p)) EXPECT_EQ(d, 1);
  std::map<size_t, int> by_pieces;
  for (const CurvePath& c : p.paths) by_pieces[c.pieces.size()] += c.closed ? 100 : 1;
  EXPECT_EQ(by_pieces[4], 4);    // rows: 4 pieces
  EXPECT_EQ(by_pieces[5], 3);    // columns: 5 pieces
  EXPECT_EQ(by_pieces[18], 100); // the ring, closed
  o.join = false;
  const PlotPaths apart = plot_paths(r, o);
  EXPECT_EQ(apart.paths.size(), chain_polylines(r).size());
  for (int d : times_drawn(r, apart)) EXPECT_EQ(d, 1);
}

TEST(PlotPaths, EveryEdgeOnceInAnyGraph) {
  std::mt19937 rng(7);
  for (int trial = 0; trial < 20; ++trial) {
    std::uniform_real_distribution<double> u(0, 100);
    Reconstruction r;
    const int n = 40;
    for (int i = 0; i < n; ++i) r.vertices.push_back({u(rng), u(rng)});
    r.vertex_mass.assign(n, 1);
    std::uniform_int_distribution<int> pick(0, n - 1);
    std::map<std::pair<int, int>, bool> seen;
    for (int k = 0; k < 70; ++k) {  // degrees 0 to 8: ends, chains, junctions, cycles
      const int a = pick(rng), b = pick(rng);
      if (a == b || seen[std::minmax(a, b)]) continue;
      seen[std::minmax(a, b)] = true;
      r.edges.push_back(edge(a, b, 1 + trial % 3));
    }
    for (bool join : {false, true})
      for (bool order : {false, true}) {
        PlotOptions o;
        o.join = join;
        o.order = order;
        const PlotPaths p = plot_paths(r, o);
        for (int d : times_drawn(r, p)) EXPECT_EQ(d, 1) << trial;
        EXPECT_DOUBLE_EQ(p.travel, pen_travel(p.paths));
        EXPECT_EQ(p.width_class.size(), p.paths.size());
      }
  }
}

TEST(PlotPaths, WidthsGatherIntoClasses) {
  std::mt19937 rng(11);
  auto segments = [&](const std::vector<double>& widths) {
    Reconstruction r;
    for (size_t i = 0; i < widths.size(); ++i) {
      r.vertices.push_back({0, 10.0 * i});
      r.vertices.push_back({50, 10.0 * i});
      r.edges.push_back(edge(static_cast<int>(2 * i), static_cast<int>(2 * i + 1), widths[i]));
    }
    r.vertex_mass.assign(r.vertices.size(), 1);
    return r;
  };
  std::normal_distribution<double> noise(0, 0.05);
  std::vector<double> alike, two;
  for (int i = 0; i < 60; ++i) alike.push_back(2 * (1 + noise(rng)));
  for (int i = 0; i < 60; ++i) two.push_back((i % 2 ? 2 : 5) * (1 + noise(rng)));
  PlotOptions o;
  const PlotPaths a = plot_paths(segments(alike), o);
  ASSERT_EQ(a.class_widths.size(), 1u);
  EXPECT_NEAR(a.class_widths[0], 2, 0.1);
  const PlotPaths b = plot_paths(segments(two), o);
  ASSERT_EQ(b.class_widths.size(), 2u);
  EXPECT_NEAR(b.class_widths[0], 2, 0.1);
  EXPECT_NEAR(b.class_widths[1], 5, 0.2);
  for (size_t i = 0; i < b.paths.size(); ++i) {
    EXPECT_EQ(b.paths[i].width, b.class_widths[b.width_class[i]]);
    if (i > 0) {
      EXPECT_LE(b.width_class[i - 1], b.width_class[i]);  // a class at a time
    }
  }
  for (double w : b.class_widths) EXPECT_EQ(w, std::round(w * 1000) / 1000);
  o.width_classes = 0;
  EXPECT_GT(plot_paths(segments(two), o).class_widths.size(), 50u);
  o.auto_width = false;
  o.stroke_width = 1.5;
  const PlotPaths fixed = plot_paths(segments(two), o);
  ASSERT_EQ(fixed.class_widths.size(), 1u);
  EXPECT_EQ(fixed.class_widths[0], 1.5);
}

TEST(PlotPaths, ReversedCurvesAreTheSameCurve) {
  CurvePath c;
  c.start = {0, 0};
  CurvePiece a;
  a.c1 = {1, 3};
  a.c2 = {4, 3};
  a.end = {5, 0};
  a.corner = true;
  CurvePiece b;
  b.straight = true;
  b.c1 = b.c2 = b.end = {9, 1};
  c.pieces = {a, b};
  const CurvePath r = reversed(c);
  EXPECT_EQ(r.start.x, 9);
  ASSERT_EQ(r.pieces.size(), 2u);
  EXPECT_TRUE(r.pieces[0].corner);  // the corner at (5, 0) goes with the piece that now ends there
  const std::vector<Vec2> f = flatten_curve(c, 0.01), g = flatten_curve(r, 0.01);
  ASSERT_EQ(f.size(), g.size());
  for (size_t i = 0; i < f.size(); ++i) EXPECT_LT(dist(f[i], g[f.size() - 1 - i]), 1e-9);
  const CurvePath back = reversed(r);
  for (size_t i = 0; i < c.pieces.size(); ++i) EXPECT_LT(dist(back.pieces[i].c1, c.pieces[i].c1), 1e-12);
}

// Travel of an order (open: no return to the start).
double travel(const std::vector<Vec2>& s, const std::vector<Vec2>& e, const std::vector<int>& order, const std::vector<char>& rev) {
  double t = 0;
  for (size_t i = 1; i < order.size(); ++i) {
    const Vec2 from = rev[order[i - 1]] ? s[order[i - 1]] : e[order[i - 1]];
    const Vec2 to = rev[order[i]] ? e[order[i]] : s[order[i]];
    t += dist(from, to);
  }
  return t;
}

void random_segments(std::mt19937& rng, int n, std::vector<Vec2>& s, std::vector<Vec2>& e) {
  std::uniform_real_distribution<double> u(0, 100), d(-8, 8);
  s.clear(), e.clear();
  for (int i = 0; i < n; ++i) {
    s.push_back({u(rng), u(rng)});
    e.push_back({s.back().x + d(rng), s.back().y + d(rng)});
  }
}

TEST(PenOrder, NearTheOptimumOnSmallSets) {
  std::mt19937 rng(5);
  double worst = 1;
  for (int trial = 0; trial < 25; ++trial) {
    std::vector<Vec2> s, e;
    random_segments(rng, 6, s, e);
    const detail::PenOrder po = detail::pen_order(s, e);
    const double ours = travel(s, e, po.order, po.reversed);
    std::vector<int> order(6);
    std::iota(order.begin(), order.end(), 0);
    double best = 1e300;
    do {
      for (int mask = 0; mask < 64; ++mask) {
        std::vector<char> rev(6);
        for (int i = 0; i < 6; ++i) rev[i] = (mask >> i) & 1;
        best = std::min(best, travel(s, e, order, rev));
      }
    } while (std::next_permutation(order.begin(), order.end()));
    EXPECT_GE(ours, best - 1e-9);
    worst = std::max(worst, ours / best);
  }
  EXPECT_LT(worst, 1.2);
}

// The plain method the order is held to: nearest neighbour from the same end, then 2-opt over
// every pair until none improves.
double reference_travel(const std::vector<Vec2>& s, const std::vector<Vec2>& e) {
  const int n = static_cast<int>(s.size());
  std::vector<int> order;
  std::vector<char> rev(n, 0), done(n, 0);
  int first = 0, first_end = 0;
  for (int i = 0; i < n; ++i) {
    if (s[i].x + s[i].y < (first_end ? e[first] : s[first]).x + (first_end ? e[first] : s[first]).y) first = i, first_end = 0;
    if (e[i].x + e[i].y < (first_end ? e[first] : s[first]).x + (first_end ? e[first] : s[first]).y) first = i, first_end = 1;
  }
  order.push_back(first);
  rev[first] = static_cast<char>(first_end);
  done[first] = 1;
  while (static_cast<int>(order.size()) < n) {
    const Vec2 at = rev[order.back()] ? s[order.back()] : e[order.back()];
    int best = -1, best_rev = 0;
    double bd = 1e300;
    for (int i = 0; i < n; ++i) {
      if (done[i]) continue;
      if (dist(at, s[i]) < bd) bd = dist(at, s[i]), best = i, best_rev = 0;
      if (dist(at, e[i]) < bd) bd = dist(at, e[i]), best = i, best_rev = 1;
    }
    order.push_back(best);
    rev[best] = static_cast<char>(best_rev);
    done[best] = 1;
  }
  for (bool improved = true; improved;) {
    improved = false;
    const double now = travel(s, e, order, rev);
    for (int l = 0; l < n && !improved; ++l)
      for (int r = l; r < n && !improved; ++r) {
        std::vector<int> o2 = order;
        std::vector<char> v2 = rev;
        std::reverse(o2.begin() + l, o2.begin() + r + 1);
        for (int i = l; i <= r; ++i) v2[o2[i]] ^= 1;
        if (travel(s, e, o2, v2) < now - 1e-9) order = o2, rev = v2, improved = true;
      }
  }
  return travel(s, e, order, rev);
}

TEST(PenOrder, AsShortAsNearestNeighbourWithFullTwoOpt) {
  std::mt19937 rng(9);
  for (int n : {40, 120}) {
    std::vector<Vec2> s, e;
    random_segments(rng, n, s, e);
    const detail::PenOrder po = detail::pen_order(s, e);
    std::vector<int> sorted = po.order;
    std::sort(sorted.begin(), sorted.end());
    for (int i = 0; i < n; ++i) ASSERT_EQ(sorted[i], i);  // each item once
    const double ours = travel(s, e, po.order, po.reversed), ref = reference_travel(s, e);
    EXPECT_LE(ours, 1.2 * ref) << n << " items: " << ours << " against " << ref;
  }
}

} // namespace
} // namespace otvec
