#pragma once
// The clean-up's graph: a reconstruction's vertices and edges with their incidences and a grid
// of edges, the operations every pass uses (walks, splits, joins, removals, each checked with
// exact predicates so that the output stays an embedding), and the scales the passes share.
// Each pass is a member function defined in its own file (src/tidy/*.cpp); tidy.cpp runs them.
#include "geometry/point_grid.h"
#include "otvec/tidy.h"

#include <CGAL/Exact_predicates_inexact_constructions_kernel.h>
#include <CGAL/intersections.h>

#include <algorithm>
#include <cmath>
#include <functional>
#include <limits>
#include <queue>
#include <span>
#include <unordered_map>
#include <vector>

namespace otvec::tidy_detail {

using Kernel = CGAL::Exact_predicates_inexact_constructions_kernel;
using KPoint = Kernel::Point_2;
using KSegment = Kernel::Segment_2;

constexpr double kAhead = 0.866;    // cos 30 degrees
constexpr double kFaint = 0.5;     // a branch with under this share of its stroke's ink per length is faint
constexpr double kFaintReach = 3;   // faint branches up to this many stroke widths long are spurs
constexpr double kLightChain = 10;  // a line's darkness is read over this many of its widths from its end
constexpr double kCornerSine = 0.25;  // two end directions meeting at a smaller angle (15 degrees) make no corner
constexpr double kCrossReach = 4;  // two vertices this many stroke widths apart along the edges are on one path
constexpr double kForkCos = 0.5;    // two arms' courses within 60 degrees of each other make an acute fork
constexpr double kSparse = 0.2;     // ink covering under this share of a chain's stroke (length x width): specks

// Do two segments that share an end point meet along a stretch, not only at a point?
inline bool overlap(const KSegment& s, const KSegment& t) {
  const auto hit = CGAL::intersection(s, t);
  return hit && boost::get<KSegment>(&*hit);
}

inline double dist(Vec2 a, Vec2 b) { return std::hypot(a.x - b.x, a.y - b.y); }

// The point of segment (a, b) nearest to p, and its parameter in [0, 1].
inline std::pair<Vec2, double> closest_on_segment(Vec2 a, Vec2 b, Vec2 p) {
  const double ux = b.x - a.x, uy = b.y - a.y, len2 = ux * ux + uy * uy;
  const double t = len2 > 0 ? std::clamp(((p.x - a.x) * ux + (p.y - a.y) * uy) / len2, 0.0, 1.0) : 0;
  return {{a.x + t * ux, a.y + t * uy}, t};
}

// The distance from p to segment (a, b).
inline double dist_to_segment(Vec2 a, Vec2 b, Vec2 p) { return dist(p, closest_on_segment(a, b, p).first); }

// Where the lines p + s u and q + t v meet: s and t. False when they are nearly parallel (the
// cross product of u and v under min_cross in size).
inline bool lines_meet(Vec2 p, Vec2 u, Vec2 q, Vec2 v, double min_cross, double& s, double& t) {
  const double cross = u.x * v.y - u.y * v.x;
  if (std::abs(cross) < min_cross) return false;
  const double dx = q.x - p.x, dy = q.y - p.y;
  s = (dx * v.y - dy * v.x) / cross;
  t = (dx * u.y - dy * u.x) / cross;
  return true;
}

using PointGrid = otvec::detail::PointGrid;

class Graph {
public:
  Graph(Reconstruction& r, const TidyOptions& o, const std::function<bool(double, double)>& on_ink,
        const std::function<double(double, double)>& darkness)
      : r_(r), o_(o), on_ink_(on_ink), darkness_(darkness), inc_(r.vertices.size()), light_end_(r.vertices.size(), 0) {
    for (size_t e = 0; e < r.edges.size(); ++e) {
      inc_[r.edges[e].a].push_back(static_cast<int>(e));
      inc_[r.edges[e].b].push_back(static_cast<int>(e));
      max_width_ = std::max(max_width_, width(static_cast<int>(e)));
    }
    double x0 = std::numeric_limits<double>::infinity(), y0 = x0;
    for (const Vec2& v : r.vertices) x0 = std::min(x0, v.x), y0 = std::min(y0, v.y);
    x0_ = std::isfinite(x0) ? x0 : 0;
    y0_ = std::isfinite(y0) ? y0 : 0;
    // Cells four stroke widths wide; where the edges have no width (a point set's), as long as
    // an edge is on average (cells of 1e-9 would hold an edge in billions of them).
    double length = 0;
    for (const ResultEdge& e : r.edges) length += std::hypot(r.vertices[e.b].x - r.vertices[e.a].x, r.vertices[e.b].y - r.vertices[e.a].y);
    const double mean_length = r.edges.empty() ? 0 : length / static_cast<double>(r.edges.size());
    cell_ = std::max(max_width_ > 0 ? 4 * max_width_ : mean_length, 1e-9);
    for (size_t e = 0; e < r.edges.size(); ++e) register_edge(static_cast<int>(e));
  }

  size_t snap_ends();
  size_t light_ends() const { return static_cast<size_t>(std::count(light_end_.begin(), light_end_.end(), 1)); }
  size_t bridge_ends();
  size_t join_crossings();
  bool another_end_near(int v, double reach) const;
  size_t undouble();
  size_t drop_strays();
  size_t merge_junctions();
  int merged_degree(int e) const;
  size_t close_forks();
  size_t drop_loops();
  size_t prune_spurs();
  size_t drop_specks();
  size_t straighten(double deviation);
  size_t unfold();
  size_t follow_curves(std::span<const WeightedPoint> ink, const PointGrid& grid);
  size_t round_bends(std::span<const WeightedPoint> ink, const PointGrid& grid, size_t& settled);
  void compact();

private:
  ResultEdge& edge(int e) { return r_.edges[e]; }
  const ResultEdge& edge(int e) const { return r_.edges[e]; }
  bool alive(int e) const { return r_.edges[e].a >= 0; }
  Vec2 pos(int v) const { return r_.vertices[v]; }
  int degree(int v) const { return static_cast<int>(inc_[v].size()); }
  int other(int e, int v) const { return r_.edges[e].a == v ? r_.edges[e].b : r_.edges[e].a; }
  double width(int e) const { return std::max(r_.edges[e].width, o_.min_width); }
  // The connected groups of live edges: each group's vertices and its edges (each once).
  struct Group {
    std::vector<int> verts, edges;
  };
  std::vector<Group> groups() const {
    std::vector<Group> out;
    std::vector<char> seen(r_.vertices.size(), 0);
    std::vector<int> stack;
    for (size_t s = 0; s < r_.vertices.size(); ++s) {
      if (seen[s] || inc_[s].empty()) continue;
      Group g;
      stack.assign(1, static_cast<int>(s));
      seen[s] = 1;
      while (!stack.empty()) {
        const int v = stack.back();
        stack.pop_back();
        g.verts.push_back(v);
        for (int e : inc_[v]) {
          if (edge(e).a == v) g.edges.push_back(e);  // each edge once, from its first vertex
          const int u = other(e, v);
          if (!seen[u]) { seen[u] = 1; stack.push_back(u); }
        }
      }
      out.push_back(std::move(g));
    }
    return out;
  }
  bool inked(int e) const { return r_.edges[e].mass > 0; }  // not a link added across a gap
  // The widest edge at either end of e (e included): the stroke's width there.
  double widest_at(int e) const {
    double w = 0;
    for (int v : {r_.edges[e].a, r_.edges[e].b})
      for (int f : inc_[v]) w = std::max(w, width(f));
    return w;
  }
  double length(int e) const { return dist(pos(r_.edges[e].a), pos(r_.edges[e].b)); }
  void detach(int e, int v) { inc_[v].erase(std::find(inc_[v].begin(), inc_[v].end(), e)); }

  // Uniform grid of edges by bounding box (a superset: edges stay in cells they have left).
  long long key(int cx, int cy) const { return (static_cast<long long>(cx) << 32) ^ static_cast<unsigned>(cy); }
  int cx(double x) const { return static_cast<int>(std::floor((x - x0_) / cell_)); }
  int cy(double y) const { return static_cast<int>(std::floor((y - y0_) / cell_)); }
  void register_box(int e, Vec2 a, Vec2 b) {
    for (int y = cy(std::min(a.y, b.y)); y <= cy(std::max(a.y, b.y)); ++y)
      for (int x = cx(std::min(a.x, b.x)); x <= cx(std::max(a.x, b.x)); ++x) cells_[key(x, y)].push_back(e);
  }
  void register_edge(int e) { register_box(e, pos(edge(e).a), pos(edge(e).b)); }
  // Moves vertex v to p, its edges registered again where they now lie.
  void move_vertex(int v, Vec2 p) {
    r_.vertices[v] = p;
    for (int e : inc_[v]) register_edge(e);
  }
  // Live edges whose cells meet the box around a and b grown by `margin`, in increasing order.
  std::vector<int> edges_near(Vec2 a, Vec2 b, double margin) const {
    std::vector<int> out;
    for (int y = cy(std::min(a.y, b.y) - margin); y <= cy(std::max(a.y, b.y) + margin); ++y)
      for (int x = cx(std::min(a.x, b.x) - margin); x <= cx(std::max(a.x, b.x) + margin); ++x) {
        const auto it = cells_.find(key(x, y));
        if (it == cells_.end()) continue;
        for (int e : it->second)
          if (alive(e)) out.push_back(e);
      }
    std::sort(out.begin(), out.end());
    out.erase(std::unique(out.begin(), out.end()), out.end());
    return out;
  }

  // Would segment (p, q), drawn between vertices vp and vq, meet a live edge other than those
  // in `ignore` anywhere but at vp or vq?
  bool crosses(Vec2 p, Vec2 q, int vp, int vq, const std::vector<int>& ignore) {
    const KSegment s(KPoint(p.x, p.y), KPoint(q.x, q.y));
    for (int e : edges_near(p, q, 0)) {
      if (std::find(ignore.begin(), ignore.end(), e) != ignore.end()) continue;
      const ResultEdge& g = edge(e);
      const bool shares = g.a == vp || g.b == vp || g.a == vq || g.b == vq;
      const KSegment t(KPoint(pos(g.a).x, pos(g.a).y), KPoint(pos(g.b).x, pos(g.b).y));
      if (!shares) {
        if (CGAL::do_intersect(s, t)) return true;
        continue;
      }
      // Sharing a vertex: they may only touch there (no overlap along a line).
      if (overlap(s, t)) return true;
    }
    return false;
  }

  // The chain from end v through vertices of degree 2: its edges, its inner vertices, the vertex
  // where it stops (degree other than 2, or back at v) and its length; the walk also stops once
  // it is longer than `reach`.
  struct Walk {
    std::vector<int> edges, inner;
    int end = -1, last_edge = -1;
    double length = 0;
  };
  Walk walk_from(int v, double reach = std::numeric_limits<double>::infinity()) const {
    return walk_from_edge(v, inc_[v].empty() ? -1 : inc_[v][0], reach);
  }
  // The same from vertex v (any degree) along its edge `first`.
  Walk walk_from_edge(int v, int first, double reach = std::numeric_limits<double>::infinity()) const {
    Walk w;
    w.end = v;
    while (w.length <= reach) {
      int next = first;
      if (w.last_edge >= 0) {
        next = -1;
        for (int e : inc_[w.end])
          if (e != w.last_edge) { next = e; break; }
      }
      if (next < 0) break;
      w.edges.push_back(next);
      w.length += length(next);
      w.end = other(next, w.end);
      w.last_edge = next;
      if (degree(w.end) != 2 || w.end == v) break;
      w.inner.push_back(w.end);
    }
    return w;
  }

  // Is vertex `to` within path length `reach` of vertex `from` along the edges?
  bool within_reach(int from, int to, double reach) const {
    std::vector<std::pair<int, double>> seen{{from, 0.0}};  // few vertices: a short list
    using Item = std::pair<double, int>;
    std::priority_queue<Item, std::vector<Item>, std::greater<>> queue;
    queue.push({0.0, from});
    auto known = [&](int v) -> double* {
      for (auto& [u, d] : seen)
        if (u == v) return &d;
      return nullptr;
    };
    while (!queue.empty()) {
      const auto [d, v] = queue.top();
      queue.pop();
      if (v == to) return true;
      if (d > *known(v)) continue;
      for (int e : inc_[v]) {
        const int u = other(e, v);
        const double du = d + length(e);
        if (du > reach) continue;
        double* old = known(u);
        if (old && *old <= du) continue;
        if (old) *old = du; else seen.push_back({u, du});
        queue.push({du, u});
      }
    }
    return false;
  }

  // The stroke at v beside its edge `own`: its other edges' largest width and ink per length,
  // into w and density where larger.
  void stroke_beside(int v, int own, double& w, double& density) const {
    for (int f : inc_[v])
      if (f != own && length(f) > 0) {
        w = std::max(w, width(f));
        density = std::max(density, edge(f).mass / length(f));
      }
  }

  // Is the chain `walk`, from an end to a junction, a spur to prune?
  bool is_spur(const Walk& walk, int from = -1) const;

  // A new edge from a to b that carries no ink of its own (a join across a gap or a crossing).
  void add_link(int a, int b, double width) {
    ResultEdge l;
    l.a = a;
    l.b = b;
    l.width = width;
    const int n = static_cast<int>(r_.edges.size());
    r_.edges.push_back(l);
    inc_[a].push_back(n);
    inc_[b].push_back(n);
    register_edge(n);
  }

  // A new vertex at p, with no mass and no edges yet; its index.
  int add_vertex(Vec2 p) {
    r_.vertices.push_back(p);
    r_.vertex_mass.push_back(0);
    inc_.emplace_back();
    light_end_.push_back(0);
    return static_cast<int>(r_.vertices.size()) - 1;
  }

  // Splits edge e at parameter t by vertex v (already at the split point): e keeps (a, v), a new
  // edge takes (v, b), each with its share of the mass and costs.
  void split(int e, double t, int v) {
    ResultEdge second = edge(e);
    ResultEdge& first = edge(e);
    const int b = first.b;
    for (double* f : {&first.mass, &first.normal, &first.tangential}) *f *= t;
    for (double* f : {&second.mass, &second.normal, &second.tangential}) *f *= 1 - t;
    first.b = v;
    second.a = v;
    detach(e, b);
    inc_[v].push_back(e);
    const int n = static_cast<int>(r_.edges.size());
    r_.edges.push_back(second);
    inc_[v].push_back(n);
    inc_[b].push_back(n);
    register_edge(e);  // v may lie off the old segment (a split at the ink): e's new box too
    register_edge(n);
  }

  // Edge x takes y's ink and costs (its width the mass-weighted mean of both).
  static void absorb(ResultEdge& x, const ResultEdge& y) {
    const double m = x.mass + y.mass;
    x.width = m > 0 ? (x.width * x.mass + y.width * y.mass) / m : std::max(x.width, y.width);
    x.mass = m;
    x.normal += y.normal;
    x.tangential += y.tangential;
  }

  // Vertex v of degree 2 goes: its first edge joins its two neighbours with both edges' ink and
  // costs, the second edge goes.
  void remove_degree2(int v) {
    const int e1 = inc_[v][0], e2 = inc_[v][1];
    const int a = other(e1, v), b = other(e2, v);
    ResultEdge& g = edge(e1);
    absorb(g, edge(e2));
    (g.a == v ? g.a : g.b) = b;
    r_.vertex_mass[a] += 0.5 * r_.vertex_mass[v];
    r_.vertex_mass[b] += 0.5 * r_.vertex_mass[v];
    r_.vertex_mass[v] = 0;
    detach(e2, b);
    inc_[b].push_back(e1);
    edge(e2).a = edge(e2).b = -1;
    inc_[v].clear();
    register_edge(e1);
  }

  // Edges of v that share both ends become one, with their ink and costs.
  void fuse_parallel(int v) {
    for (size_t i = 0; i < inc_[v].size(); ++i)
      for (size_t j = i + 1; j < inc_[v].size(); ++j) {
        const int f = inc_[v][i], g = inc_[v][j];
        if (other(f, v) != other(g, v)) continue;
        absorb(edge(f), edge(g));
        edge(g).mass = 0;  // now on f
        kill_edge(g, v);
        --j;
      }
  }

  void kill_edge(int e, int mass_to) {
    r_.vertex_mass[mass_to] += edge(e).mass;
    detach(e, edge(e).a);
    detach(e, edge(e).b);
    edge(e).a = edge(e).b = -1;
  }

  // Calls fn on points of segment (p, q) at most half a unit apart, from p on (and q itself when
  // with_end), until fn returns false; returns whether it went to the end.
  template <class F>
  static bool each_half_unit(Vec2 p, Vec2 q, bool with_end, F&& fn) {
    const int n = std::max(1, static_cast<int>(std::ceil(2 * dist(p, q))));
    for (int k = 0; k < n + (with_end ? 1 : 0); ++k) {
      const double t = static_cast<double>(k) / n;
      if (!fn(p.x + t * (q.x - p.x), p.y + t * (q.y - p.y))) return false;
    }
    return true;
  }

  // The share of a polyline's length (sampled every half unit) that lies on ink.
  double ink_share(const std::vector<Vec2>& points) const {
    size_t on = 0, all = 0;
    for (size_t k = 0; k + 1 < points.size(); ++k) {
      each_half_unit(points[k], points[k + 1], false, [&](double x, double y) {
        on += on_ink_(x, y) ? 1 : 0;
        ++all;
        return true;
      });
    }
    return all ? static_cast<double>(on) / static_cast<double>(all) : 1.0;
  }

  // Does segment (p, q) run over ink all the way (sampled every half unit)? False when where the
  // ink lies is not known.
  bool over_ink(Vec2 p, Vec2 q) const {
    return on_ink_ && each_half_unit(p, q, true, [&](double x, double y) { return on_ink_(x, y); });
  }

  // The darkness of the ink along the middle of edge e (the 80th percentile of its samples
  // every half unit from 20% to 80% of its length): its stroke's core. 0 when not known.
  double core_darkness(int e) const {
    if (!darkness_) return 0;
    const Vec2 a = pos(edge(e).a), b = pos(edge(e).b);
    const Vec2 p{a.x + 0.2 * (b.x - a.x), a.y + 0.2 * (b.y - a.y)}, q{a.x + 0.8 * (b.x - a.x), a.y + 0.8 * (b.y - a.y)};
    std::vector<double> d;
    each_half_unit(p, q, true, [&](double x, double y) {
      d.push_back(darkness_(x, y));
      return true;
    });
    const auto k = d.begin() + static_cast<std::ptrdiff_t>(0.8 * static_cast<double>(d.size() - 1));
    std::nth_element(d.begin(), k, d.end());
    return *k;
  }

  // The darkness of the line that ends at v: its edges' core darkness over its last
  // kLightChain widths, the darkest. 0 when not known.
  double line_darkness(int v) const {
    double d = 0;
    for (int e : walk_from(v, kLightChain * width(inc_[v][0])).edges)
      if (inked(e)) d = std::max(d, core_darkness(e));
    return d;
  }

  // Does the course from p along unit direction dir meet edge e within `reach`? Then `at` is
  // where, t its parameter on e and s its distance from p.
  bool course_meets(Vec2 p, Vec2 dir, int e, double reach, Vec2& at, double& t, double& s) const {
    const Vec2 a = pos(edge(e).a), b = pos(edge(e).b), ab{b.x - a.x, b.y - a.y};
    double sr = 0, tr = 0;
    if (!lines_meet(p, dir, a, ab, 1e-12, sr, tr) || !(sr > 0 && sr <= reach && tr >= 0 && tr <= 1)) return false;
    at = {a.x + tr * ab.x, a.y + tr * ab.y};
    t = tr;
    s = sr;
    return true;
  }

  Reconstruction& r_;
  const TidyOptions& o_;
  const std::function<bool(double, double)>& on_ink_;
  const std::function<double(double, double)>& darkness_;
  std::vector<std::vector<int>> inc_;
  std::vector<char> light_end_;  // ends of light lines that snap_ends() left at the darker stroke they stop at
  std::unordered_map<long long, std::vector<int>> cells_;
  double max_width_ = 0, x0_ = 0, y0_ = 0, cell_ = 1;
};

} // namespace otvec::tidy_detail
