// The transport-simplification engine on inputs whose answer is known (thesis chapter 3).
#include "helpers.h"
#include "otvec/errors.h"
#include "otvec/reconstruct.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <random>
#include <utility>

using namespace otvec;
using namespace otvec::test;

namespace {

ReconstructOptions target(size_t n, uint64_t seed = 1) {
  ReconstructOptions o;
  o.target_vertices = n;
  o.seed = seed;
  return o;
}

double distance(Vec2 a, Vec2 b) { return std::hypot(a.x - b.x, a.y - b.y); }

// Two runs made the same reconstruction: the same vertices, bit for bit, edge count and cost.
void expect_same_result(const Reconstruction& a, const Reconstruction& b) {
  ASSERT_EQ(a.vertices.size(), b.vertices.size());
  for (size_t i = 0; i < a.vertices.size(); ++i) {
    EXPECT_EQ(a.vertices[i].x, b.vertices[i].x);
    EXPECT_EQ(a.vertices[i].y, b.vertices[i].y);
  }
  EXPECT_EQ(a.edges.size(), b.edges.size());
  EXPECT_EQ(a.cost, b.cost);
}

// Runs with a switch that should not change the result on, then off: the two runs, after
// checking that they made the same reconstruction with the same number of collapses.
std::pair<ReconstructResult, ReconstructResult> on_and_off(const std::vector<WeightedPoint>& points, ReconstructOptions o,
                                                           bool ReconstructOptions::*flag) {
  o.*flag = true;
  ReconstructResult on = reconstruct(points, o);
  o.*flag = false;
  ReconstructResult off = reconstruct(points, o);
  expect_same_result(on.result, off.result);
  EXPECT_EQ(on.stats.collapses, off.stats.collapses);
  return {std::move(on), std::move(off)};
}

// Distance from each expected corner to the nearest vertex of the result.
double worst_corner_error(const Reconstruction& r, const std::vector<Vec2>& corners) {
  double worst = 0;
  for (Vec2 c : corners) {
    double best = 1e300;
    for (Vec2 v : r.vertices) best = std::min(best, distance(c, v));
    worst = std::max(worst, best);
  }
  return worst;
}

// Are the result's edges exactly the polygon's sides (each corner matched to one vertex)?
void expect_polygon(const Reconstruction& r, const std::vector<Vec2>& corners, double tol) {
  ASSERT_EQ(r.vertices.size(), corners.size());
  ASSERT_EQ(r.edges.size(), corners.size());
  std::vector<int> match(corners.size(), -1);
  for (size_t i = 0; i < corners.size(); ++i) {
    for (size_t v = 0; v < r.vertices.size(); ++v)
      if (distance(corners[i], r.vertices[v]) < tol) match[i] = static_cast<int>(v);
    ASSERT_GE(match[i], 0) << "corner " << i << " not found";
  }
  for (size_t i = 0; i < corners.size(); ++i) {
    const int a = match[i], b = match[(i + 1) % corners.size()];
    const bool found = std::any_of(r.edges.begin(), r.edges.end(), [&](const ResultEdge& e) {
      return (e.a == a && e.b == b) || (e.a == b && e.b == a);
    });
    EXPECT_TRUE(found) << "side " << i << " missing";
  }
  EXPECT_TRUE(r.isolated.empty());
}

} // namespace

// Noise-free square, triangle and star reduce to exactly their sides, corners in place.
TEST(Reconstruct, RecoversNoiseFreePolygons) {
  const std::vector<std::vector<Vec2>> shapes = {
      {{0, 0}, {10, 0}, {10, 10}, {0, 10}},
      {{0, 0}, {12, 1}, {5, 9}},
      star_corners(5, 10, 4, {0, 0}),
  };
  for (size_t k = 0; k < shapes.size(); ++k) {
    const auto& corners = shapes[k];
    const auto points = sample_polyline(corners, true, 100 * static_cast<int>(corners.size()));
    ReconstructOptions o = target(corners.size());
    o.validate = true;
    const ReconstructResult res = reconstruct(points, o);
    SCOPED_TRACE("shape " + std::to_string(k));
    const double side = distance(corners[0], corners[1]);
    expect_polygon(res.result, corners, 0.02 * side);
    EXPECT_NEAR(result_mass(res.result), static_cast<double>(points.size()), 1e-9 * points.size());
  }
}

// An open L keeps both of its free endpoints.
TEST(Reconstruct, KeepsTheEndpointsOfAnOpenCurve) {
  const std::vector<Vec2> l = {{0, 10}, {0, 0}, {15, 0}};
  const auto points = sample_polyline(l, false, 250);
  const ReconstructResult res = reconstruct(points, target(3));
  EXPECT_LT(worst_corner_error(res.result, l), 0.3);
  EXPECT_EQ(res.result.edges.size(), 2u);
  const auto d = degrees(res.result);
  EXPECT_EQ(std::count(d.begin(), d.end(), 1), 2);
}

// Two crossing noisy segments meet at one vertex of degree 4 near their intersection.
TEST(Reconstruct, CrossingSegmentsMakeAJunction) {
  auto points = sample_polyline({{-10, -10}, {10, 10}}, false, 400);
  auto other = sample_polyline({{-10, 10}, {10, -10}}, false, 400);
  points.insert(points.end(), other.begin(), other.end());
  add_noise(points, 0.1, 3);
  const ReconstructResult res = reconstruct(points, target(5));
  const auto d = degrees(res.result);
  int hub = -1;
  for (size_t v = 0; v < d.size(); ++v)
    if (d[v] == 4) hub = static_cast<int>(v);
  ASSERT_GE(hub, 0);
  EXPECT_LT(distance(res.result.vertices[hub], {0, 0}), 0.5);
  EXPECT_EQ(res.result.edges.size(), 4u);
}

// Dense clusters with nothing between them come out as isolated vertices with their mass.
TEST(Reconstruct, SeparateClustersAreIsolatedVertices) {
  std::vector<WeightedPoint> points;
  const Vec2 centres[3] = {{0, 0}, {50, 0}, {20, 40}};
  for (int c = 0; c < 3; ++c) {
    std::vector<WeightedPoint> blob(60, WeightedPoint{centres[c].x, centres[c].y, 1});
    add_noise(blob, 0.3, 10 + c);
    points.insert(points.end(), blob.begin(), blob.end());
  }
  const ReconstructResult res = reconstruct(points, target(3));
  EXPECT_TRUE(res.result.edges.empty());
  ASSERT_EQ(res.result.isolated.size(), 3u);
  for (const IsolatedVertex& v : res.result.isolated) EXPECT_NEAR(v.mass, 60, 1e-9);
  for (Vec2 c : centres) {
    double best = 1e300;
    for (const IsolatedVertex& v : res.result.isolated) best = std::min(best, distance(c, v.position));
    EXPECT_LT(best, 0.3);
  }
}

// Every output is an embedding, the triangulation stays valid, mass is conserved: on noisy
// shapes with outliers, for several seeds, with both queues.
TEST(Reconstruct, OutputIsAnEmbeddingOnNoisyInputs) {
  int runs = 0;
  for (uint64_t seed = 1; seed <= 4; ++seed) {
    auto points = sample_polyline(star_corners(5, 10, 4, {0, 0}), true, 500);
    add_noise(points, 0.3, seed);
    add_outliers(points, 60, -12, -12, 12, 12, seed + 100);
    for (size_t sample : {size_t(0), size_t(10)}) {
      ReconstructOptions o = target(10 + seed * 5, seed);
      o.sample_size = sample;
      o.validate = true;
      const ReconstructResult res = reconstruct(points, o);
      EXPECT_FALSE(has_crossing_edges(res.result)) << "seed " << seed;
      EXPECT_NEAR(result_mass(res.result), static_cast<double>(points.size()), 1e-9 * points.size());
      EXPECT_EQ(res.result.vertices.size(), o.target_vertices);
      EXPECT_TRUE(std::isfinite(res.result.cost));
      ++runs;
    }
  }
  EXPECT_EQ(runs, 8);
}

// The same seed gives the same result; another seed may not.
TEST(Reconstruct, SameSeedSameResult) {
  auto points = sample_polyline(star_corners(6, 10, 5, {0, 0}), true, 800);
  add_noise(points, 0.2, 5);
  const ReconstructResult a = reconstruct(points, target(12, 42)), b = reconstruct(points, target(12, 42));
  expect_same_result(a.result, b.result);
  // Also with a tolerance on a larger input, to the bit and in the same order (edges, and the
  // triangulation's ghost edges), however the triangulations happen to lie in memory.
  auto more = sample_polyline(star_corners(6, 10, 5, {0, 0}), true, 6000);
  add_noise(more, 0.2, 13);
  ReconstructOptions o;
  o.tolerance = 0.25;
  o.keep_triangulation = true;
  std::vector<Reconstruction> runs;
  for (int k = 0; k < 3; ++k) runs.push_back(reconstruct(more, o).result);
  for (int k = 1; k < 3; ++k) {
    EXPECT_EQ(runs[0].cost, runs[k].cost);
    ASSERT_EQ(runs[0].edges.size(), runs[k].edges.size());
    for (size_t i = 0; i < runs[0].edges.size(); ++i) {
      EXPECT_EQ(runs[0].edges[i].a, runs[k].edges[i].a);
      EXPECT_EQ(runs[0].edges[i].b, runs[k].edges[i].b);
    }
    ASSERT_EQ(runs[0].ghost_edges.size(), runs[k].ghost_edges.size());
    size_t same = 0;
    for (size_t i = 0; i < runs[0].ghost_edges.size(); ++i)
      same += runs[0].ghost_edges[i].a.x == runs[k].ghost_edges[i].a.x && runs[0].ghost_edges[i].b.y == runs[k].ghost_edges[i].b.y;
    EXPECT_EQ(same, runs[0].ghost_edges.size());
  }
}

// Levels of detail: one run, results at each count, coarser ones costlier.
TEST(Reconstruct, LevelsOfDetailFromOneRun) {
  auto points = sample_polyline(star_corners(5, 10, 4, {0, 0}), true, 1000);
  add_noise(points, 0.1, 6);
  ReconstructOptions o = target(10);
  o.levels = {200, 40};
  const ReconstructResult res = reconstruct(points, o);
  ASSERT_EQ(res.levels.size(), 2u);
  EXPECT_EQ(res.levels[0].vertices.size(), 200u);
  EXPECT_EQ(res.levels[1].vertices.size(), 40u);
  EXPECT_EQ(res.result.vertices.size(), 10u);
  EXPECT_LE(res.levels[0].cost, res.levels[1].cost);
  EXPECT_LE(res.levels[1].cost, res.result.cost);
}

// The tolerance stop keeps every simplex within the tolerance and stops by itself.
TEST(Reconstruct, ToleranceBoundsEverySimplex) {
  auto points = sample_polyline({{0, 0}, {30, 0}, {30, 20}, {0, 20}}, true, 2000);
  add_noise(points, 0.05, 7);
  ReconstructOptions o;
  o.tolerance = 0.2;
  const ReconstructResult res = reconstruct(points, o);
  for (const ResultEdge& e : res.result.edges) EXPECT_LE(std::sqrt(e.normal / e.mass), 0.2 + 1e-9);
  EXPECT_GE(res.result.vertices.size(), 4u);
  EXPECT_LE(res.result.vertices.size(), 40u);
  EXPECT_GT(res.stats.tolerance_rejections, 0u);
}

// Relevance filtering drops the weak edges of outliers but keeps the shape.
TEST(Reconstruct, RelevanceFiltersOutlierEdges) {
  auto points = sample_polyline({{0, 0}, {20, 0}, {20, 20}, {0, 20}}, true, 800);
  add_outliers(points, 150, -5, -5, 25, 25, 8);
  ReconstructOptions o = target(30);
  o.relevance = 0;
  const ReconstructResult all = reconstruct(points, o);
  o.relevance = 50;
  const ReconstructResult some = reconstruct(points, o);
  EXPECT_LT(some.result.edges.size(), all.result.edges.size());
  EXPECT_EQ(some.result.edges.size() + some.result.filtered_edges.size(), all.result.edges.size());
  double kept = 0;
  for (const ResultEdge& e : some.result.edges) kept += e.mass;
  EXPECT_GT(kept, 0.7 * 800);
}

// Component relevance: groups of specks far from a long line go, the line stays; the short
// strokes of a small drawing (an icon) stay too, though none of their edges reaches the
// relevance asked (relevance grows with a stroke's length over its width, not with its ink).
TEST(Reconstruct, WeakGroupsGoUnlessTheyHoldTheInk) {
  ReconstructOptions o;
  o.tolerance = 1;
  o.component_relevance = 200;
  auto kept_near = [](const Reconstruction& r, Vec2 a, Vec2 b) {
    double m = 0;
    for (const ResultEdge& e : r.edges) {
      const Vec2 p = r.vertices[e.a], q = r.vertices[e.b];
      const Vec2 mid{(p.x + q.x) / 2, (p.y + q.y) / 2};
      const double ex = b.x - a.x, ey = b.y - a.y, t = std::clamp(((mid.x - a.x) * ex + (mid.y - a.y) * ey) / (ex * ex + ey * ey), 0.0, 1.0);
      if (std::hypot(mid.x - a.x - t * ex, mid.y - a.y - t * ey) < 2) m += e.mass;
    }
    return m;
  };
  // A 200-long line and 30 specks of 4 points each, at least 20 units away from it and from
  // each other (a 10 x 3 grid of pitch 20, each speck moved by up to 4).
  std::vector<WeightedPoint> page = sample_polyline({{0, 0}, {200, 0}}, false, 800);
  add_noise(page, 0.5, 3);
  std::mt19937 rng(5);
  std::uniform_real_distribution<double> jitter(-4, 4);
  for (int k = 0; k < 30; ++k) {
    const double cx = 10 + 20 * (k % 10) + jitter(rng), cy = 24 + 20 * (k / 10) + jitter(rng);
    for (int i = 0; i < 4; ++i) page.push_back({cx + 0.3 * (i % 2), cy + 0.3 * (i / 2), 1, 0});
  }
  const ReconstructResult rp = reconstruct(page, o);
  EXPECT_GT(kept_near(rp.result, {0, 0}, {200, 0}), 0.9 * 800);
  double specks = 0;
  for (const ResultEdge& e : rp.result.edges)
    if (rp.result.vertices[e.a].y > 10) specks += e.mass;
  EXPECT_EQ(specks, 0);
  // Four short strokes, 8 long and about 2 wide, far apart.
  const std::vector<std::pair<Vec2, Vec2>> strokes = {{{0, 0}, {8, 0}}, {{30, 0}, {36, 6}}, {{0, 30}, {0, 38}}, {{30, 30}, {37, 34}}};
  std::vector<WeightedPoint> icon;
  for (const auto& [a, b] : strokes) {
    auto s = sample_polyline({a, b}, false, 40);
    add_noise(s, 0.5, 7);
    icon.insert(icon.end(), s.begin(), s.end());
  }
  const ReconstructResult ri = reconstruct(icon, o);
  for (const auto& [a, b] : strokes) EXPECT_GT(kept_near(ri.result, a, b), 0.5 * 40) << a.x << " " << a.y;
  EXPECT_NEAR(result_mass(ri.result), 160, 1e-9 * 160);
}

// keep_component: the caller is asked about each group the component relevance would drop (and
// only those), and the groups it keeps stay, edges and all; the others go as before.
TEST(Reconstruct, KeepComponentIsAskedOnlyAboutWeakGroups) {
  ReconstructOptions o;
  o.tolerance = 1;
  o.component_relevance = 200;
  std::vector<WeightedPoint> page = sample_polyline({{0, 0}, {200, 0}}, false, 800);
  add_noise(page, 0.5, 3);
  // Specks in two rows, at y about 24 and 64, each a pair of 3-point clusters 3 apart.
  for (int k = 0; k < 20; ++k) {
    const double cx = 10 + 20 * (k % 10), cy = 24 + 40 * (k / 10);
    for (int i = 0; i < 6; ++i) page.push_back({cx + 3 * (i / 3) + 0.3 * (i % 3), cy + 0.2 * (i % 2), 1, 0});
  }
  const ReconstructResult dropped = reconstruct(page, o);
  size_t asked = 0;
  bool line_asked = false;
  o.keep_component = [&](const std::vector<std::pair<Vec2, Vec2>>& segments) {
    ++asked;
    for (const auto& [a, b] : segments) line_asked = line_asked || a.y < 10 || b.y < 10;
    return segments.front().first.y < 44;  // the upper row stays
  };
  const ReconstructResult kept = reconstruct(page, o);
  EXPECT_GT(asked, 0u);
  EXPECT_FALSE(line_asked);
  // Edges in the upper row, the lower row and on the line.
  auto rows = [](const Reconstruction& r) {
    std::array<size_t, 3> n{};
    for (const ResultEdge& e : r.edges) {
      const double y = r.vertices[e.a].y;
      ++n[y < 10 ? 2 : y < 44 ? 0 : 1];
    }
    return n;
  };
  const auto before = rows(dropped.result), after = rows(kept.result);
  EXPECT_GT(after[0], before[0]);   // the groups kept
  EXPECT_EQ(after[1], before[1]);   // those refused go as before
  EXPECT_EQ(after[2], before[2]);   // the line, never asked about, as it was
  // The same simplification: keeping only moves edges between the kept and the filtered.
  EXPECT_EQ(kept.result.edges.size() + kept.result.filtered_edges.size(),
            dropped.result.edges.size() + dropped.result.filtered_edges.size());
  EXPECT_NEAR(result_mass(kept.result), result_mass(dropped.result), 1e-9 * result_mass(dropped.result));
}

// Building T0 from a subset keeps every point's mass.
TEST(Reconstruct, InitPointsKeepsAllMass) {
  auto points = sample_polyline(star_corners(5, 10, 4, {0, 0}), true, 3000);
  add_noise(points, 0.1, 9);
  ReconstructOptions o = target(10);
  o.init_points = 500;
  const ReconstructResult res = reconstruct(points, o);
  EXPECT_EQ(res.stats.initial_vertices, 500u);
  EXPECT_NEAR(result_mass(res.result), 3000.0, 1e-9 * 3000);
  EXPECT_EQ(res.result.vertices.size(), 10u);
  EXPECT_LT(worst_corner_error(res.result, star_corners(5, 10, 4, {0, 0})), 1.0);
}

// For a vertex target on an input much larger than it, T0 is a random subset (Sec. 3.6.1) of
// init_per_vertex points per vertex asked for, at least init_min; every point keeps its mass.
TEST(Reconstruct, AutomaticSubsetForLargeInputs) {
  auto points = sample_polyline(star_corners(5, 10, 4, {0, 0}), true, 5000);
  add_noise(points, 0.1, 11);
  ReconstructOptions o = target(10);
  o.init_min = 1000;
  const ReconstructResult res = reconstruct(points, o);
  EXPECT_LT(res.stats.initial_vertices, res.stats.distinct_points);  // a subset
  EXPECT_EQ(res.stats.initial_vertices, 1000u);
  EXPECT_NEAR(result_mass(res.result), 5000.0, 1e-9 * 5000);
  EXPECT_LT(worst_corner_error(res.result, star_corners(5, 10, 4, {0, 0})), 1.0);
  o.levels = {80};  // a finer level asked for: 20 x 80 points
  EXPECT_EQ(reconstruct(points, o).stats.initial_vertices, 1600u);
  o.init_per_vertex = 0;  // off: all points
  const ReconstructResult all = reconstruct(points, o);
  EXPECT_EQ(all.stats.initial_vertices, all.stats.distinct_points);
  // Without a vertex target (a tolerance), all points.
  ReconstructOptions t;
  t.tolerance = 0.3;
  t.init_min = 1000;
  const ReconstructResult tol = reconstruct(points, t);
  EXPECT_EQ(tol.stats.initial_vertices, tol.stats.distinct_points);
}

// Stopping by tolerance on a large input, T0 is one point per grid cell (4 x tolerance
// automatically): fewer vertices to collapse, every point keeping its mass, the same shape at
// about the same cost.
TEST(Reconstruct, GridCellsMakeT0OnLargeToleranceRuns) {
  const std::vector<Vec2> square = {{0, 0}, {30, 0}, {30, 30}, {0, 30}};
  auto points = sample_polyline(square, true, 6000);
  add_noise(points, 0.03, 17);
  ReconstructOptions o;
  o.tolerance = 0.25;
  o.init_cell_min_points = 1000;
  const ReconstructResult grid = reconstruct(points, o);
  EXPECT_LT(grid.stats.initial_vertices, grid.stats.distinct_points / 10);  // cells of 1 along 120 units
  EXPECT_GT(grid.stats.initial_vertices, 100u);
  EXPECT_NEAR(result_mass(grid.result), 6000.0, 1e-9 * 6000);
  EXPECT_LT(worst_corner_error(grid.result, square), 0.3);
  for (const ResultEdge& e : grid.result.edges) EXPECT_LE(std::sqrt(e.normal / e.mass), 0.25 + 1e-9);
  o.init_cell = -1;  // never: all points
  const ReconstructResult all = reconstruct(points, o);
  EXPECT_EQ(all.stats.initial_vertices, all.stats.distinct_points);
  EXPECT_LT(grid.result.cost, 1.1 * all.result.cost);
  o.init_cell = 0;
  o.init_cell_min_points = 200000;  // the default: this input is small, all points
  EXPECT_EQ(reconstruct(points, o).stats.initial_vertices, all.stats.distinct_points);
  // A cell far smaller than the coordinates allow (cell indices beyond 32 bits) still works.
  std::vector<WeightedPoint> far = {{-1e140, 0, 1, 0}, {1e140, 1, 2, 0}, {0, 1e140, 3, 0}, {5, 5, 4, 0}};
  ReconstructOptions f;
  f.tolerance = 1;
  f.init_cell = 1e-300;
  const ReconstructResult wide = reconstruct(far, f);
  EXPECT_GE(wide.stats.initial_vertices, 2u);
  EXPECT_NEAR(result_mass(wide.result), 10.0, 1e-9);
}

// How many grid cells of side c hold points of `points` (the size of a T0 of one point per cell).
static size_t occupied_cells(const std::vector<WeightedPoint>& points, double c) {
  std::vector<std::pair<long, long>> cells;
  for (const WeightedPoint& p : points) cells.push_back({std::lround(std::floor(p.x / c)), std::lround(std::floor(p.y / c))});
  std::sort(cells.begin(), cells.end());
  return static_cast<size_t>(std::unique(cells.begin(), cells.end()) - cells.begin());
}

// Along a straight run the grid T0 takes one point per cell of twice the side (the collapses
// would remove the other); where the points do not lie along a line through the cell (a blob, a
// corner), one per cell of the side, as before.
TEST(Reconstruct, GridCellsAreTwiceAsWideAlongStraightRuns) {
  ReconstructOptions o;
  o.tolerance = 0.25;
  o.init_cell = 1;
  auto line = sample_polyline({{0.3, 0.2}, {100.3, 37.2}}, false, 6000);
  add_noise(line, 0.02, 5);
  const ReconstructResult straight = reconstruct(line, o);
  const size_t fine = occupied_cells(line, 1);
  EXPECT_LT(straight.stats.initial_vertices, fine * 7 / 10);
  EXPECT_GT(straight.stats.initial_vertices, fine * 4 / 10);  // a cell the line only clips stays fine
  EXPECT_NEAR(result_mass(straight.result), 6000.0, 1e-9 * 6000);
  // Points spread over a square (no line through any cell): every occupied cell of side 1.
  std::vector<WeightedPoint> blob;
  std::mt19937_64 rng(3);
  std::uniform_real_distribution<double> u(0, 12);
  for (int i = 0; i < 3000; ++i) blob.push_back({u(rng), u(rng), 1, 0});
  EXPECT_EQ(reconstruct(blob, o).stats.initial_vertices, occupied_cells(blob, 1));
}

// Simulations run on several threads, and the result is the same for any thread count, in both
// queues and with a tolerance, a round at a time or by batches of rounds, and with a T0 of grid
// cells (the other points located by blocks on all threads).
TEST(Reconstruct, ThreadCountDoesNotChangeTheResult) {
  auto points = sample_polyline(star_corners(6, 10, 5, {0, 0}), true, 6000);
  add_noise(points, 0.2, 13);
  for (int mode = 0; mode < 4; ++mode) {
    ReconstructOptions o = target(mode == 0 ? 40 : 0, 7);
    if (mode >= 1) o.tolerance = 0.25;
    o.batch_rounds = mode == 2 ? 8 : 1;
    if (mode == 3) o.init_cell = 0.5;
    std::vector<ReconstructResult> runs;
    for (unsigned t : {1u, 2u, 3u}) {
      o.threads = t;
      runs.push_back(reconstruct(points, o));
    }
    for (size_t k = 1; k < runs.size(); ++k) {
      expect_same_result(runs[0].result, runs[k].result);
      EXPECT_EQ(runs[0].stats.simulations, runs[k].stats.simulations);
    }
  }
}

// Multiple-choice rounds by tolerance picked and simulated a batch at a time (the candidates of a
// round whose star changed meanwhile simulated again) keep the triangulation valid and the mass,
// and recover a noise-free polygon: its corners and nothing else.
TEST(Reconstruct, BatchesOfRoundsRecoverANoiseFreePolygon) {
  const std::vector<Vec2> corners = star_corners(6, 10, 5, {0, 0});
  const auto points = sample_polyline(corners, true, 3000);
  for (uint64_t seed : {1, 2, 3}) {
    ReconstructOptions o = target(0, seed);
    o.tolerance = 0.25;
    o.batch_rounds = 8;
    o.validate = seed == 1;
    const ReconstructResult r = reconstruct(points, o);
    SCOPED_TRACE(seed);
    EXPECT_NEAR(result_mass(r.result), 3000, 1e-9 * 3000);
    ASSERT_EQ(r.result.vertices.size(), corners.size());
    for (const Vec2& v : r.result.vertices) {
      double d = 1e300;
      for (const Vec2& c : corners) d = std::min(d, std::hypot(v.x - c.x, v.y - c.y));
      EXPECT_LT(d, 0.05) << v.x << " " << v.y;
    }
    EXPECT_LT(r.result.cost, 1.0);
  }
}

// The chosen collapse is applied from the work area of its simulation: the run is the one that
// simulates it again, on multiple choice (by target and by tolerance, on one thread; by batches
// of rounds, on two) and with the exhaustive queue, and the triangulation stays valid throughout.
TEST(Reconstruct, ApplyingTheSimulatedCollapseKeepsTheResult) {
  auto points = sample_polyline(star_corners(6, 10, 5, {0, 0}), true, 3000);
  add_noise(points, 0.3, 23);
  for (int mode = 0; mode < 4; ++mode) {
    ReconstructOptions o = target(mode == 1 || mode == 3 ? 0 : 30, 9);
    if (mode == 1 || mode == 3) o.tolerance = 0.3;
    if (mode == 2) o.sample_size = 0;
    o.threads = mode == 3 ? 2 : 1;
    o.batch_rounds = mode == 3 ? 8 : 1;
    o.validate = true;
    SCOPED_TRACE(mode);
    const auto [on, off] = on_and_off(points, o, &ReconstructOptions::reuse_simulations);
    EXPECT_EQ(on.stats.simulations, off.stats.simulations) << mode;
    EXPECT_GT(on.stats.collapses, 100u) << mode;
  }
}

// A vertex beyond a ring edge that keeps its points is left out of the update stencil: the run
// is the one that evaluates it again, on multiple choice by target and by tolerance (a round at
// a time, and by batches on two threads), on the exhaustive queue (lazy and eager updates) and
// with relocation after every collapse, with fewer simulations.
TEST(Reconstruct, TrimmedStencilKeepsTheResult) {
  auto points = sample_polyline(star_corners(6, 10, 5, {0, 0}), true, 3000);
  add_noise(points, 0.3, 29);
  for (int mode = 0; mode < 6; ++mode) {
    ReconstructOptions o = target(mode == 1 || mode == 3 || mode == 4 ? 0 : 30, 11);
    if (mode == 1 || mode == 3 || mode == 4) o.tolerance = 0.3;
    if (mode == 2 || mode == 4) o.sample_size = 0;
    o.threads = mode == 3 ? 2 : 1;
    o.batch_rounds = mode == 3 ? 8 : 1;
    o.lazy_updates = mode != 2;
    o.relocate_every_step = mode == 5;
    o.validate = mode < 2;
    SCOPED_TRACE(mode);
    const auto [on, off] = on_and_off(points, o, &ReconstructOptions::trim_stencil);
    EXPECT_EQ(on.stats.relocations, off.stats.relocations);
    EXPECT_GT(on.stats.collapses, 100u);
    EXPECT_LT(on.stats.simulations, off.stats.simulations);
  }
}

// Candidates ruled out by their lower bounds are ones that could not have been chosen: the run
// is the same with the bounds off, with fewer full simulations.
TEST(Reconstruct, PruningByBoundsKeepsTheResult) {
  auto points = sample_polyline(star_corners(6, 10, 5, {0, 0}), true, 5000);
  add_noise(points, 0.3, 17);
  for (size_t sample : {size_t{10}, size_t{0}}) {
    ReconstructOptions o = target(30, 5);
    o.sample_size = sample;
    SCOPED_TRACE(sample);
    const auto [on, off] = on_and_off(points, o, &ReconstructOptions::prune_by_bounds);
    EXPECT_GT(on.stats.pruned, 0u);
    EXPECT_EQ(off.stats.pruned, 0u);
    EXPECT_LT(on.stats.simulations, off.stats.simulations);
  }
}

// Degenerate inputs have a defined outcome.
TEST(Reconstruct, DegenerateInputs) {
  EXPECT_THROW(reconstruct({}, target(3)), InvalidInput);
  EXPECT_THROW(reconstruct({{0, 0, 1}}, ReconstructOptions{}), InvalidInput);
  EXPECT_THROW(reconstruct({{0, NAN, 1}}, target(1)), InvalidInput);
  EXPECT_THROW(reconstruct({{1e300, 0, 1}, {0, 0, 1}}, target(1)), InvalidInput);  // squared distances would overflow
  EXPECT_THROW(reconstruct({{0, 0, 0}}, target(1)), InvalidInput);
  // One point, and many copies of it: one isolated vertex with all the mass.
  for (int n : {1, 50}) {
    std::vector<WeightedPoint> same(n, WeightedPoint{3, 4, 2});
    const ReconstructResult r = reconstruct(same, target(1));
    ASSERT_EQ(r.result.isolated.size(), 1u);
    EXPECT_DOUBLE_EQ(r.result.isolated[0].mass, 2.0 * n);
    EXPECT_EQ(r.result.cost, 0);
  }
  // Fewer points than the target: nothing to collapse.
  const ReconstructResult few = reconstruct({{0, 0, 1}, {1, 0, 1}}, target(10));
  EXPECT_EQ(few.result.vertices.size(), 2u);
  // All points on one line: a segment from end to end, carrying the points (those exactly at
  // its ends may go to its end vertices instead, at the same cost), at the cost of the optimal
  // plan: every point on the segment's uniform measure.
  std::vector<WeightedPoint> line;
  for (int i = 0; i <= 100; ++i) line.push_back({i * 0.1, 0, 1});
  ReconstructOptions o = target(2);
  o.validate = true;
  const ReconstructResult seg = reconstruct(line, o);
  ASSERT_EQ(seg.result.edges.size(), 1u);
  ASSERT_EQ(seg.result.vertices.size(), 2u);
  EXPECT_GE(seg.result.edges[0].mass, 99 - 1e-9);
  EXPECT_NEAR(seg.result.edges[0].mass + seg.result.vertex_mass[0] + seg.result.vertex_mass[1], 101, 1e-9);
  std::vector<Atom1d> atoms;
  for (const WeightedPoint& p : line) atoms.push_back({p.x - 5, 1});
  EXPECT_NEAR(seg.result.cost, std::sqrt(uniform_transport_1d(atoms, 10)), 1e-9);
}
