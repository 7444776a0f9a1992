// Outlines of filled areas (see outlines.h).
#include "otvec/outlines.h"

#include "curves/curve_crossings.h"
#include "outline/boundary_loops.h"
#include "geometry/point_grid.h"
#include "otvec/polylines.h"

#include <algorithm>
#include <cmath>
#include <limits>

namespace otvec {
namespace {

// Loops of at most this many points are kept as they are (a speck's few sides).
constexpr size_t kFewPoints = 8;
// Curves that cross are looked for on chords this close to them, this many rounds at most.
constexpr double kCrossingChord = 0.1;
constexpr int kCrossingRounds = 4;
// Loops of fewer points are simplified on one thread.
constexpr size_t kThreadedPoints = 5000;

// The index of the loop point nearest to p.
size_t nearest_index(const detail::PointGrid& grid, const std::vector<WeightedPoint>& pts, Vec2 p) {
  size_t best = 0;
  double best_d = std::numeric_limits<double>::infinity();
  for (double r = grid.cell;; r *= 2) {
    grid.around({p.x - r, p.y - r}, {p.x + r, p.y + r}, [&](int i) {
      const double d = std::hypot(pts[i].x - p.x, pts[i].y - p.y);
      if (d < best_d || (d == best_d && static_cast<size_t>(i) < best)) best_d = d, best = static_cast<size_t>(i);
    });
    // Found within the searched square's inner disc, or the square covers the whole grid.
    if (best_d <= r || r > grid.cell * (grid.nx + grid.ny)) return best;
  }
}

std::vector<Vec2> simplify_loop(const std::vector<Vec2>& loop, const ReconstructOptions& engine) {
  if (loop.size() <= kFewPoints) return loop;
  std::vector<WeightedPoint> pts;
  pts.reserve(loop.size());
  for (const Vec2& p : loop) pts.push_back({p.x, p.y, 1.0, 0.0});
  ReconstructOptions eo = engine;
  if (loop.size() < kThreadedPoints) eo.threads = 1;  // (the same result, without starting threads)
  eo.levels.clear();
  eo.keep_triangulation = false;
  eo.progress = nullptr;
  const Reconstruction r = reconstruct(pts, eo).result;
  // The vertices in the loop's order: each at the loop point nearest to it.
  double spacing = 0;
  for (size_t i = 0; i < loop.size(); ++i) spacing += std::hypot(loop[i].x - loop[(i + 1) % loop.size()].x, loop[i].y - loop[(i + 1) % loop.size()].y);
  const detail::PointGrid grid(pts, std::max(4 * spacing / loop.size(), 1e-9));
  std::vector<char> used(r.vertices.size(), 0);
  for (const ResultEdge& e : r.edges) used[e.a] = used[e.b] = 1;
  for (size_t v = 0; v < r.vertices.size() && v < r.vertex_mass.size(); ++v) used[v] |= r.vertex_mass[v] > 0;
  std::vector<std::pair<size_t, size_t>> order;  // (loop index, vertex)
  for (size_t v = 0; v < r.vertices.size(); ++v)
    if (used[v]) order.push_back({nearest_index(grid, pts, r.vertices[v]), v});
  std::sort(order.begin(), order.end());
  std::vector<Vec2> ring;
  for (const auto& [i, v] : order) ring.push_back(r.vertices[v]);
  // Without area (a sliver the engine made one segment), or turned the other way round: as given.
  const double a = detail::loop_area(ring), a0 = detail::loop_area(loop);
  if (ring.size() < 3 || !(a * a0 > 0)) return loop;
  return ring;
}

} // namespace

std::vector<std::vector<Vec2>> simplify_outlines(const std::vector<std::vector<Vec2>>& loops, const ReconstructOptions& engine) {
  std::vector<std::vector<Vec2>> out;
  out.reserve(loops.size());
  for (const auto& loop : loops) out.push_back(simplify_loop(loop, engine));
  return out;
}

Reconstruction outline_cycles(const std::vector<std::vector<Vec2>>& outlines) {
  Reconstruction r;
  for (const auto& ring : outlines) {
    if (ring.size() < 3) continue;
    const int first = static_cast<int>(r.vertices.size()), n = static_cast<int>(ring.size());
    for (int i = 0; i < n; ++i) {
      r.vertices.push_back(ring[i]);
      r.vertex_mass.push_back(1);
      ResultEdge e;
      e.a = first + i;
      e.b = first + (i + 1) % n;
      e.mass = std::hypot(ring[(i + 1) % n].x - ring[i].x, ring[(i + 1) % n].y - ring[i].y);
      r.edges.push_back(e);
    }
  }
  return r;
}

std::vector<CurvePath> fit_outline_curves(const std::vector<std::vector<Vec2>>& outlines, const CurveOptions& options,
                                          const std::vector<std::vector<Vec2>>& ink) {
  // Each outline fitted to its own loop's samples.
  std::vector<CurvePath> out, polygons;
  for (size_t i = 0; i < outlines.size(); ++i) {
    const std::vector<Vec2>& ring = outlines[i];
    if (ring.size() < 3) continue;
    Reconstruction r = outline_cycles({ring});
    std::vector<WeightedPoint> pts;
    if (i < ink.size())
      for (const Vec2& p : ink[i]) pts.push_back({p.x, p.y, 1.0, 0.0});
    polygons.push_back(polyline_path(r, chain_polylines(r).front()));
    fit_curves(r, options, pts);
    out.push_back(r.curves.empty() ? polygons.back() : r.curves.front());
  }
  // A loop of a few sides that a curve crosses (a pinhole the width of the tolerance from the
  // edge) is left out of the curves; other outlines whose curves cross go back to their polygons
  // (which do not).
  std::vector<char> crossing = detail::crossing_paths(out, kCrossingChord);
  std::vector<CurvePath> kept, kept_polygons;
  for (size_t k = 0; k < out.size(); ++k)
    if (!crossing[k] || polygons[k].pieces.size() > kFewPoints) kept.push_back(std::move(out[k])), kept_polygons.push_back(std::move(polygons[k]));
  for (int round = 0; round < kCrossingRounds; ++round) {
    // (Nothing left out: the first round's crossings are those just found.)
    if (round > 0 || kept.size() != out.size()) crossing = detail::crossing_paths(kept, kCrossingChord);
    bool any = false;
    for (size_t k = 0; k < kept.size(); ++k)
      if (crossing[k]) kept[k] = kept_polygons[k], any = true;
    if (!any) break;
  }
  return kept;
}

} // namespace otvec
