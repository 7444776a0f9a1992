// Edges split at the ink where a polygon cuts across a curve (see follow_curves.h).
#include "otvec/follow_curves.h"

#include <algorithm>
#include <cmath>
#include <unordered_map>
#include <vector>

namespace otvec {

namespace {

double cross(Vec2 o, Vec2 a, Vec2 b) { return (a.x - o.x) * (b.y - o.y) - (a.y - o.y) * (b.x - o.x); }

// Does segment (p, q) meet segment (r, s) other than at p, when `shared` says that p is also
// an end of (r, s)? Two segments with a common end meet again only by overlapping.
bool segments_meet(Vec2 p, Vec2 q, Vec2 r, Vec2 s, bool shared) {
  if (shared) {
    const Vec2 y = (r.x == p.x && r.y == p.y) ? s : r;
    return std::abs(cross(p, q, y)) < 1e-12 && (q.x - p.x) * (y.x - p.x) + (q.y - p.y) * (y.y - p.y) > 0;
  }
  const double d1 = cross(r, s, p), d2 = cross(r, s, q), d3 = cross(p, q, r), d4 = cross(p, q, s);
  if ((d1 > 0 && d2 > 0) || (d1 < 0 && d2 < 0) || (d3 > 0 && d4 > 0) || (d3 < 0 && d4 < 0)) return false;
  return true;  // touching or crossing (collinear cases included: conservative)
}

// Points on a uniform grid, for the points beside one edge.
struct PointGrid {
  double cell, x0, y0;
  int nx, ny;
  std::vector<std::vector<int>> cells;
  PointGrid(std::span<const WeightedPoint> pts, double c) : cell(c) {
    double x1 = -1e300, y1 = -1e300;
    x0 = y0 = 1e300;
    for (const WeightedPoint& p : pts) { x0 = std::min(x0, p.x); y0 = std::min(y0, p.y); x1 = std::max(x1, p.x); y1 = std::max(y1, p.y); }
    if (pts.empty()) x0 = y0 = x1 = y1 = 0;
    nx = static_cast<int>((x1 - x0) / cell) + 1;
    ny = static_cast<int>((y1 - y0) / cell) + 1;
    cells.assign(static_cast<size_t>(nx) * ny, {});
    for (size_t i = 0; i < pts.size(); ++i) cells[index(pts[i].x, pts[i].y)].push_back(static_cast<int>(i));
  }
  size_t index(double x, double y) const {
    const int i = std::clamp(static_cast<int>((x - x0) / cell), 0, nx - 1), j = std::clamp(static_cast<int>((y - y0) / cell), 0, ny - 1);
    return static_cast<size_t>(j) * nx + i;
  }
  template <class F> void around(Vec2 lo, Vec2 hi, F&& f) const {
    const int i0 = std::clamp(static_cast<int>((lo.x - x0) / cell), 0, nx - 1), i1 = std::clamp(static_cast<int>((hi.x - x0) / cell), 0, nx - 1);
    const int j0 = std::clamp(static_cast<int>((lo.y - y0) / cell), 0, ny - 1), j1 = std::clamp(static_cast<int>((hi.y - y0) / cell), 0, ny - 1);
    for (int j = j0; j <= j1; ++j)
      for (int i = i0; i <= i1; ++i)
        for (int k : cells[static_cast<size_t>(j) * nx + i]) f(k);
  }
};

} // namespace

size_t follow_curves(Reconstruction& r, std::span<const WeightedPoint> points, const FollowCurvesOptions& o) {
  const size_t nv = r.vertices.size();
  std::vector<std::vector<int>> incident(nv);
  for (size_t e = 0; e < r.edges.size(); ++e) {
    incident[r.edges[e].a].push_back(static_cast<int>(e));
    incident[r.edges[e].b].push_back(static_cast<int>(e));
  }
  // The edges to look at: both edges of every vertex of degree 2 that turns moderately.
  std::vector<char> look(r.edges.size(), 0);
  const double cos_min = std::cos(o.min_turn * M_PI / 180), cos_max = std::cos(o.max_turn * M_PI / 180);
  for (size_t v = 0; v < nv; ++v) {
    if (incident[v].size() != 2) continue;
    const ResultEdge &e = r.edges[incident[v][0]], &f = r.edges[incident[v][1]];
    const Vec2 p = r.vertices[v], a = r.vertices[e.a == static_cast<int>(v) ? e.b : e.a], b = r.vertices[f.a == static_cast<int>(v) ? f.b : f.a];
    const double ux = p.x - a.x, uy = p.y - a.y, wx = b.x - p.x, wy = b.y - p.y;
    const double lu = std::hypot(ux, uy), lw = std::hypot(wx, wy);
    if (lu <= 0 || lw <= 0) continue;
    const double c = (ux * wx + uy * wy) / (lu * lw);  // cosine of the turn
    if (c < cos_min && c > cos_max) look[incident[v][0]] = look[incident[v][1]] = 1;
  }
  if (std::none_of(look.begin(), look.end(), [](char c) { return c; })) return 0;
  const PointGrid grid(points, 4.0);
  size_t split = 0;
  const size_t edges_before = r.edges.size();
  for (size_t ei = 0; ei < edges_before; ++ei) {
    if (!look[ei]) continue;
    const ResultEdge e = r.edges[ei];
    const Vec2 a = r.vertices[e.a], b = r.vertices[e.b];
    const double ex = b.x - a.x, ey = b.y - a.y, len = std::hypot(ex, ey);
    if (len < o.min_length) continue;
    const double tx = ex / len, ty = ey / len, nx = -ty, ny = tx;
    // The ink beside the middle of the edge: along it t in [0.3, 0.7] of its length, across it
    // within half its stroke width and one more unit (at least 1.5).
    const double reach = std::max(1.5, 0.5 * e.width + 1.0);
    const Vec2 mid{0.5 * (a.x + b.x), 0.5 * (a.y + b.y)};
    const double half = 0.2 * len + reach;
    double mass = 0, offset = 0;
    grid.around({mid.x - half, mid.y - half}, {mid.x + half, mid.y + half}, [&](int k) {
      const WeightedPoint& p = points[k];
      const double qx = p.x - a.x, qy = p.y - a.y;
      const double t = (qx * tx + qy * ty) / len, d = qx * nx + qy * ny;
      if (t < 0.3 || t > 0.7 || std::abs(d) > reach) return;
      mass += p.mass;
      offset += p.mass * d;
    });
    if (mass <= 0) continue;
    offset /= mass;
    if (std::abs(offset) < o.min_offset || std::abs(offset) > 0.25 * len) continue;
    const Vec2 m{mid.x + offset * nx, mid.y + offset * ny};
    // No crossing: the two halves against every other edge.
    bool clear = true;
    for (size_t fi = 0; fi < r.edges.size() && clear; ++fi) {
      if (fi == ei) continue;
      const ResultEdge& f = r.edges[fi];
      const Vec2 p = r.vertices[f.a], q = r.vertices[f.b];
      for (int half_i = 0; half_i < 2 && clear; ++half_i) {
        const int end = half_i == 0 ? e.a : e.b;
        const bool shares = f.a == end || f.b == end;
        // Segment (end, m) against (p, q): they may share `end` only.
        if (segments_meet(r.vertices[end], m, p, q, shares)) clear = false;
      }
    }
    if (!clear) continue;
    const int vm = static_cast<int>(r.vertices.size());
    r.vertices.push_back(m);
    r.vertex_mass.push_back(0);
    ResultEdge first = e, second = e;
    for (ResultEdge* h : {&first, &second}) {
      h->mass *= 0.5;
      h->normal *= 0.5;
      h->tangential *= 0.5;
    }
    first.b = vm;
    second.a = vm;
    r.edges[ei] = first;
    r.edges.push_back(second);
    ++split;
  }
  return split;
}

} // namespace otvec
