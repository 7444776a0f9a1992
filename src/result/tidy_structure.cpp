// Structure clean-up of a reconstruction's graph: trim hooks at ends, snap dangling ends onto
// the stroke they stop short of (a lighter line only where it goes on across it), bridge gaps
// between ends, join paths that pass over each other's ink without meeting, merge junctions
// closer than a stroke width, keep one of two doubled chains, prune spurs shorter than a stroke
// width, close acute forks where their arms meet, drop faint rungs between two strokes. Every
// change is checked against the edges around it (exact predicates) so that the output stays an
// embedding.
#include "otvec/tidy.h"

#include <CGAL/Exact_predicates_inexact_constructions_kernel.h>
#include <CGAL/intersections.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <queue>
#include <span>
#include <unordered_map>
#include <vector>

namespace otvec {
namespace {

using Kernel = CGAL::Exact_predicates_inexact_constructions_kernel;
using KPoint = Kernel::Point_2;
using KSegment = Kernel::Segment_2;

constexpr double kAhead = 0.866;    // cos 30 degrees
constexpr double kTouch = 0.4;      // an end this many of its widths from an edge touches its stroke
constexpr double kTouchMax = 3.0;   // ... and at most this many input units (a wide stroke says little)
constexpr double kFaint = 0.5;     // a branch with under this share of its stroke's ink per length is faint
constexpr double kFaintReach = 3;   // faint branches up to this many stroke widths long are spurs
constexpr double kLight = 0.7;      // a line whose ink is under this share of a stroke's darkness is lighter than it
constexpr double kLightChain = 10;  // ... its darkness read over this many of its widths from its end
constexpr double kLightRay = 1.25;  // ... and joins a darker stroke its course meets this many widths ahead
constexpr double kAcross = 1.5;     // two light lines stopping at a stroke this many of its widths apart cross it
constexpr double kLine = 4;         // a light line left ending at a stroke, this many of its widths long, is no speck
constexpr double kCornerSine = 0.25;  // two end directions meeting at a smaller angle (15 degrees) make no corner
constexpr double kCrossReach = 4;  // two vertices this many stroke widths apart along the edges are on one path
constexpr double kForkCos = 0.5;    // two arms' courses within 60 degrees of each other make an acute fork
constexpr double kForkReach = 4;    // ... whose junction moves at most this many stroke widths down its stem
constexpr double kForkNear = 1.5;   // an arm's course runs through its points this many stroke widths along it
constexpr double kForkFar = 5;      // ... and this many
constexpr double kSparse = 0.2;     // ink covering under this share of a chain's stroke (length x width): specks

// Do two segments that share an end point meet along a stretch, not only at a point?
bool overlap(const KSegment& s, const KSegment& t) {
  const auto hit = CGAL::intersection(s, t);
  return hit && boost::get<KSegment>(&*hit);
}

double dist(Vec2 a, Vec2 b) { return std::hypot(a.x - b.x, a.y - b.y); }

// Of two chains between the same junctions, one with less than this share of its length on ink
// goes when the other has at least kInkChainInk of its own.
constexpr double kPageChainInk = 0.5, kInkChainInk = 0.9;

// The point of segment (a, b) nearest to p, and its parameter in [0, 1].
std::pair<Vec2, double> closest_on_segment(Vec2 a, Vec2 b, Vec2 p) {
  const double ux = b.x - a.x, uy = b.y - a.y, len2 = ux * ux + uy * uy;
  const double t = len2 > 0 ? std::clamp(((p.x - a.x) * ux + (p.y - a.y) * uy) / len2, 0.0, 1.0) : 0;
  return {{a.x + t * ux, a.y + t * uy}, t};
}

// The distance from p to segment (a, b).
double dist_to_segment(Vec2 a, Vec2 b, Vec2 p) { return dist(p, closest_on_segment(a, b, p).first); }

// Where the lines p + s u and q + t v meet: s and t. False when they are nearly parallel (the
// cross product of u and v under min_cross in size).
bool lines_meet(Vec2 p, Vec2 u, Vec2 q, Vec2 v, double min_cross, double& s, double& t) {
  const double cross = u.x * v.y - u.y * v.x;
  if (std::abs(cross) < min_cross) return false;
  const double dx = q.x - p.x, dy = q.y - p.y;
  s = (dx * v.y - dy * v.x) / cross;
  t = (dx * u.y - dy * u.x) / cross;
  return true;
}

// Points on a uniform grid, for the points beside one edge: each cell's points in increasing
// order, the cells side by side in one array (a counting sort by cell).
struct PointGrid {
  double cell, x0, y0;
  int nx, ny;
  std::vector<uint32_t> start;  // cell c's points: index_of[start[c], start[c + 1])
  std::vector<int> index_of;
  PointGrid(std::span<const WeightedPoint> pts, double c) : cell(c) {
    double x1 = -1e300, y1 = -1e300;
    x0 = y0 = 1e300;
    for (const WeightedPoint& p : pts) { x0 = std::min(x0, p.x); y0 = std::min(y0, p.y); x1 = std::max(x1, p.x); y1 = std::max(y1, p.y); }
    if (pts.empty()) x0 = y0 = x1 = y1 = 0;
    nx = static_cast<int>((x1 - x0) / cell) + 1;
    ny = static_cast<int>((y1 - y0) / cell) + 1;
    start.assign(static_cast<size_t>(nx) * ny + 1, 0);
    std::vector<uint32_t> at(pts.size());
    for (size_t i = 0; i < pts.size(); ++i) ++start[(at[i] = static_cast<uint32_t>(index(pts[i].x, pts[i].y))) + 1];
    for (size_t k = 1; k < start.size(); ++k) start[k] += start[k - 1];
    index_of.resize(pts.size());
    std::vector<uint32_t> fill(start.begin(), start.end() - 1);
    for (size_t i = 0; i < pts.size(); ++i) index_of[fill[at[i]]++] = static_cast<int>(i);
  }
  size_t index(double x, double y) const {
    const int i = std::clamp(static_cast<int>((x - x0) / cell), 0, nx - 1), j = std::clamp(static_cast<int>((y - y0) / cell), 0, ny - 1);
    return static_cast<size_t>(j) * nx + i;
  }
  template <class F> void around(Vec2 lo, Vec2 hi, F&& f) const {
    const int i0 = std::clamp(static_cast<int>((lo.x - x0) / cell), 0, nx - 1), i1 = std::clamp(static_cast<int>((hi.x - x0) / cell), 0, nx - 1);
    const int j0 = std::clamp(static_cast<int>((lo.y - y0) / cell), 0, ny - 1), j1 = std::clamp(static_cast<int>((hi.y - y0) / cell), 0, ny - 1);
    for (int j = j0; j <= j1; ++j)
      for (int i = i0; i <= i1; ++i) {
        const size_t c = static_cast<size_t>(j) * nx + i;
        for (uint32_t k = start[c]; k < start[c + 1]; ++k) f(index_of[k]);
      }
  }
};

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
    cell_ = std::max(4 * max_width_, 1e-9);
    for (size_t e = 0; e < r.edges.size(); ++e) register_edge(static_cast<int>(e));
  }

  size_t snap_ends();
  size_t light_ends() const { return static_cast<size_t>(std::count(light_end_.begin(), light_end_.end(), 1)); }
  size_t bridge_ends();
  size_t join_crossings();
  size_t trim_hooks();
  bool another_end_near(int v, double reach) const;
  size_t undouble();
  size_t drop_strays();
  size_t merge_junctions();
  int merged_degree(int e) const;
  size_t close_forks();
  size_t drop_loops();
  size_t drop_rungs();
  size_t prune_spurs();
  size_t drop_specks();
  size_t straighten(double deviation, double wiggle, bool links_only = false);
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

  // Is vertex `to` within path length `reach` of vertex `from` along the edges (but `skip`)?
  bool within_reach(int from, int to, double reach, int skip = -1) const {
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
        if (e == skip) continue;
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

size_t Graph::snap_ends() {
  size_t done = 0;
  const size_t nv = r_.vertices.size();
  int found = -1;      // the edge of the last join found (a finite length returned), and the point there
  Vec2 found_at{};
  // Each dangling end's join, found (commit false: its length) or made (commit true).
  auto snap = [&](int v, bool commit) -> double {
    constexpr double kNone = std::numeric_limits<double>::infinity();
    if (degree(v) != 1) return kNone;
    const int ev = inc_[v][0];
    const int u = other(ev, v);
    const Vec2 pv = pos(v), pu = pos(u);
    const double len = dist(pv, pu);
    if (len <= 0) return kNone;
    const Vec2 dir{(pv.x - pu.x) / len, (pv.y - pu.y) / len};
    // Over ink, an end may reach farther (o_.snap_ink) than across paper (o_.snap).
    const double snap_far = on_ink_ ? std::max(o_.snap, o_.snap_ink) : o_.snap;
    const double reach_max = snap_far * std::max(width(ev), max_width_);
    const std::vector<int> own = walk_from(v, 3 * reach_max).edges;
    int best = -1;
    double best_d = std::numeric_limits<double>::infinity(), best_t = 0;
    Vec2 best_p;
    double own_darkness = -1;  // of the end's line, once asked
    for (int e : edges_near(pv, pv, reach_max)) {
      const ResultEdge& g = edge(e);
      if (g.a == v || g.b == v || g.a == u || g.b == u) continue;
      if (std::find(own.begin(), own.end(), e) != own.end()) continue;
      auto [p, t] = closest_on_segment(pos(g.a), pos(g.b), pv);
      double d = dist(p, pv);
      const double w = std::max(width(ev), width(e));
      // A light line meeting a darker stroke at a slant (hatching reaching a pole at 40 degrees):
      // where its course meets the edge, within kLightRay widths, is ahead of it.
      Vec2 at;
      double at_t = 0, s = 0;
      if ((p.x - pv.x) * dir.x + (p.y - pv.y) * dir.y < kAhead * d && darkness_ &&
          course_meets(pv, dir, e, kLightRay * w, at, at_t, s)) {
        if (own_darkness < 0) own_darkness = line_darkness(v);
        if (own_darkness > 0 && own_darkness < kLight * core_darkness(e)) p = at, t = at_t, d = s;
      }
      if (d > snap_far * w || d >= best_d) continue;
      // Ahead of the end, within 30 degrees of the stroke's direction, or touching the edge's
      // stroke anyway (within two fifths of the end's width of it, at most kTouchMax, not behind it).
      const double ahead = (p.x - pv.x) * dir.x + (p.y - pv.y) * dir.y;
      if (ahead < kAhead * d && (d > std::min(kTouch * width(ev), kTouchMax) || ahead < 0)) continue;
      if (d > o_.snap * w && (d > o_.snap_ink_max || !over_ink(pv, p))) continue;
      best = e, best_d = d, best_t = t, best_p = p;
    }
    if (best < 0) return kNone;
    found = best;
    found_at = best_p;
    if (commit && light_end_[v]) {
      // A light line stopping at a darker stroke: its end goes on over the ink to the stroke's edge.
      const double ahead = (best_p.x - pv.x) * dir.x + (best_p.y - pv.y) * dir.y - 0.5 * width(best);
      const Vec2 q{pv.x + ahead * dir.x, pv.y + ahead * dir.y};
      if (ahead > 0 && over_ink(pv, q) && !crosses(pu, q, u, v, {ev})) {
        move_vertex(v, q);
      }
      return kNone;
    }
    // A spur (a speck pulled onto the stroke, pruned later) does not reach across paper.
    if (o_.spur > 0 && !over_ink(pv, best_p) && is_spur(walk_from(v))) return kNone;
    const ResultEdge g = edge(best);
    // Near an end of the edge: join that vertex instead of splitting the edge.
    const double to_a = dist(best_p, pos(g.a)), to_b = dist(best_p, pos(g.b));
    const double near = 0.5 * std::max(width(ev), width(best));
    int w = -1;
    if (std::min(to_a, to_b) <= near) {
      w = to_a <= to_b ? g.a : g.b;
      bool adjacent = false;
      for (int f : inc_[w]) adjacent |= other(f, w) == v || other(f, w) == u;
      if (adjacent || crosses(pv, pos(w), v, w, {ev})) return kNone;
      if (!commit) return best_d;
    } else {
      if (crosses(pv, best_p, v, -1, {ev, best})) return kNone;
      if (!commit) return best_d;
      w = add_vertex(best_p);
      split(best, best_t, w);
    }
    // The end goes on to the stroke by a connecting edge, which carries no ink of its own; the
    // end's own edge keeps its place.
    add_link(v, w, edge(ev).width);
    ++done;
    return best_d;
  };
  // Shortest joins first: a far join made first must not block a nearer one by crossing it.
  std::vector<std::pair<double, int>> order;
  struct Join {
    int v, e;
    Vec2 at;
  };
  std::vector<Join> light;  // ends of lines lighter than the stroke they would join
  for (size_t vi = 0; vi < nv; ++vi) {
    const int v = static_cast<int>(vi);
    if (degree(v) != 1) continue;
    // Those with no join now come last, in their order: one may appear (a link made before).
    const double d = snap(v, false);
    order.push_back({d, v});
    if (!darkness_ || !std::isfinite(d)) continue;  // (a join found: `found` is its edge)
    const double own = line_darkness(v);
    if (own > 0 && own < kLight * core_darkness(found)) light.push_back({v, found, found_at});
  }
  // A light line (hatching, shading) stopping at a darker stroke joins it only where another
  // light line goes on across it (the two then make an X); elsewhere it ends there.
  auto side = [&](int e, Vec2 q) {
    const Vec2 a = pos(edge(e).a), b = pos(edge(e).b);
    return (b.x - a.x) * (q.y - a.y) - (b.y - a.y) * (q.x - a.x);
  };
  for (const Join& f : light) {
    bool across = false;
    for (const Join& g : light)
      across = across || (g.v != f.v && dist(g.at, f.at) <= kAcross * width(f.e) && side(f.e, pos(g.v)) * side(f.e, pos(f.v)) < 0);
    light_end_[f.v] = !across;
  }
  std::sort(order.begin(), order.end());
  for (const auto& [d, v] : order) snap(v, true);
  return done;
}

// Joins pairs of dangling ends across a gap in the ink: two ends facing each other (each within
// 30 degrees of the other's direction) by one edge, two ends whose directions meet ahead of both
// (a corner lost in the gap) by two edges through the meeting point, the two ends of one long
// chain running the same way with ink between them (a thin closed shape, a petal, left open at
// its tip) by one edge. Shortest bridges first, each end once; the new edges carry no ink.
size_t Graph::bridge_ends() {
  struct End {
    int v;
    Vec2 p, dir;
    double w;
    int other_end;  // the vertex where its chain ends (the chain's other end when of degree 1)
    double chain;   // the chain's length
  };
  std::vector<End> ends;
  for (size_t vi = 0; vi < r_.vertices.size(); ++vi) {
    const int v = static_cast<int>(vi);
    if (degree(v) != 1) continue;
    // The stroke's width (its widest edge near the end) and the end's direction over the last
    // width and a half of its chain.
    double w = 0;
    for (int e : walk_from(v, 3 * width(inc_[v][0])).edges) w = std::max(w, width(e));
    const Walk walk = walk_from(v, 1.5 * w);
    const Vec2 p = pos(v), q = pos(walk.end);
    const double len = dist(p, q);
    if (len <= 0 || walk.end == v) continue;
    const Walk whole = walk_from(v);
    ends.push_back({v, p, {(p.x - q.x) / len, (p.y - q.y) / len}, w, whole.end, whole.length});
  }
  std::sort(ends.begin(), ends.end(), [](const End& a, const End& b) { return a.p.x < b.p.x; });
  enum class Kind { link, corner, merge, tip };
  struct Bridge {
    double length;
    int i, j;
    Kind kind;
    Vec2 at;
  };
  std::vector<Bridge> bridges;
  const double reach_max = o_.bridge * std::max(max_width_, o_.min_width);
  for (size_t i = 0; i < ends.size(); ++i)
    for (size_t j = i + 1; j < ends.size() && ends[j].p.x - ends[i].p.x <= reach_max; ++j) {
      const End& e1 = ends[i];
      const End& e2 = ends[j];
      const double w = std::max(e1.w, e2.w), reach = o_.bridge * w;
      const double gap = dist(e1.p, e2.p);
      if (gap > reach || gap <= 0) continue;
      const int ii = static_cast<int>(i), jj = static_cast<int>(j);
      const Vec2 g{(e2.p.x - e1.p.x) / gap, (e2.p.y - e1.p.y) / gap};
      const double c1 = e1.dir.x * g.x + e1.dir.y * g.y, c2 = -(e2.dir.x * g.x + e2.dir.y * g.y);
      if (c1 >= kAhead && c2 >= kAhead) {
        bridges.push_back({gap, ii, jj, Kind::link, {}});
        continue;
      }
      // Ends within a stroke width running in opposite directions: one stroke broken with its
      // ends side by side; they become one vertex between them.
      if (gap <= w && e1.dir.x * e2.dir.x + e1.dir.y * e2.dir.y <= -kAhead) {
        bridges.push_back({gap, ii, jj, Kind::merge, {0.5 * (e1.p.x + e2.p.x), 0.5 * (e1.p.y + e2.p.y)}});
        continue;
      }
      // The two ends of one chain at least 4 reaches long, within 60 degrees of the same way,
      // the ink between them (the sides of a thin closed shape meeting at a tip left open): a
      // link closes it.
      if (e1.other_end == e2.v && e1.chain >= 4 * reach && e1.dir.x * e2.dir.x + e1.dir.y * e2.dir.y >= kForkCos &&
          over_ink(e1.p, e2.p)) {
        bridges.push_back({gap, ii, jj, Kind::tip, {}});
        continue;
      }
      // Where the two directions meet: e1.p + s e1.dir = e2.p + t e2.dir, s and t ahead of both.
      double s = 0, t = 0;
      if (!lines_meet(e1.p, e1.dir, e2.p, e2.dir, kCornerSine, s, t)) continue;  // near parallel: no corner
      if (s <= 0 || t <= 0 || s > reach || t > reach) continue;
      bridges.push_back({s + t, ii, jj, Kind::corner, {e1.p.x + s * e1.dir.x, e1.p.y + s * e1.dir.y}});
    }
  std::sort(bridges.begin(), bridges.end(), [](const Bridge& a, const Bridge& b) { return a.length < b.length; });
  std::vector<char> used(ends.size(), 0);
  size_t done = 0;
  for (const Bridge& b : bridges) {
    if (used[b.i] || used[b.j]) continue;
    const End& e1 = ends[b.i];
    const End& e2 = ends[b.j];
    if (degree(e1.v) != 1 || degree(e2.v) != 1) continue;
    // A short open chain would close on itself.
    const Walk own = walk_from(e1.v, 4 * b.length);
    if (own.end == e2.v && b.kind != Kind::tip) continue;
    const int f1 = inc_[e1.v][0], f2 = inc_[e2.v][0];
    const double w = 0.5 * (edge(f1).width + edge(f2).width);
    if (b.kind == Kind::link || b.kind == Kind::tip) {
      if (crosses(e1.p, e2.p, e1.v, e2.v, {})) continue;
      add_link(e1.v, e2.v, w);
    } else if (b.kind == Kind::corner) {
      if (crosses(e1.p, b.at, e1.v, -1, {}) || crosses(b.at, e2.p, -1, e2.v, {})) continue;
      const int c = add_vertex(b.at);
      add_link(e1.v, c, w);
      add_link(c, e2.v, w);
    } else {
      // e1.v moves to the middle and takes e2.v's edge.
      const int u1 = other(f1, e1.v), u2 = other(f2, e2.v);
      if (u1 == u2 || crosses(pos(u1), b.at, u1, -1, {f1, f2}) || crosses(b.at, pos(u2), -1, u2, {f1, f2})) continue;
      r_.vertices[e1.v] = b.at;
      detach(f2, e2.v);
      (edge(f2).a == e2.v ? edge(f2).a : edge(f2).b) = e1.v;
      inc_[e1.v].push_back(f2);
      r_.vertex_mass[e1.v] += r_.vertex_mass[e2.v];
      r_.vertex_mass[e2.v] = 0;
      register_edge(f1);
      register_edge(f2);
    }
    used[b.i] = used[b.j] = 1;
    ++done;
  }
  return done;
}

// Joins two paths that pass within a stroke width of each other over ink without meeting (a
// crossing or a touching drawn as two bends that kiss): of each such pair of vertices (degree 2
// or more, farther apart along the edges than kCrossReach widths), the closest pair is linked by
// an edge without ink, closest pairs first, each vertex once; merge_junctions() then makes the
// two one vertex.
size_t Graph::join_crossings() {
  if (!on_ink_) return 0;
  struct Pair {
    double d;
    int a, b;
  };
  std::vector<Pair> pairs;
  auto stroke = [&](int v) {
    double w = 0;
    for (int e : inc_[v]) w = std::max(w, width(e));
    return w;
  };
  for (size_t vi = 0; vi < r_.vertices.size(); ++vi) {
    const int v = static_cast<int>(vi);
    if (degree(v) < 2) continue;
    const Vec2 pv = pos(v);
    const double reach_max = o_.cross * std::max(stroke(v), max_width_);
    for (int e : edges_near(pv, pv, reach_max))
      for (int u : {edge(e).a, edge(e).b}) {
        if (u <= v || degree(u) < 2) continue;
        const double d = dist(pv, pos(u)), w = std::max(stroke(v), stroke(u));
        if (d <= 0 || d > o_.cross * w) continue;
        pairs.push_back({d, v, u});
      }
  }
  std::sort(pairs.begin(), pairs.end(), [](const Pair& x, const Pair& y) {
    return x.d != y.d ? x.d < y.d : std::make_pair(x.a, x.b) < std::make_pair(y.a, y.b);
  });
  pairs.erase(std::unique(pairs.begin(), pairs.end(), [](const Pair& x, const Pair& y) { return x.a == y.a && x.b == y.b; }),
              pairs.end());
  std::vector<char> used(r_.vertices.size(), 0);
  size_t done = 0;
  for (const Pair& p : pairs) {
    if (used[p.a] || used[p.b]) continue;
    const double w = std::max(stroke(p.a), stroke(p.b));
    if (within_reach(p.a, p.b, kCrossReach * w)) continue;
    if (!over_ink(pos(p.a), pos(p.b)) || crosses(pos(p.a), pos(p.b), p.a, p.b, {})) continue;
    add_link(p.a, p.b, w);
    used[p.a] = used[p.b] = 1;
    ++done;
  }
  return done;
}

// Is another dangling end within `reach` of vertex v?
bool Graph::another_end_near(int v, double reach) const {
  for (int e : edges_near(pos(v), pos(v), reach))
    for (int u : {edge(e).a, edge(e).b})
      if (u != v && degree(u) == 1 && dist(pos(v), pos(u)) <= reach) return true;
  return false;
}

// Removes hooks at dangling ends: a last edge no longer than a stroke width that turns back by
// more than 60 degrees from the chain it ends (noise at the end of a stroke), its ink going to
// the vertex it hangs from. A hook whose tip is within a stroke width of another end stays: it
// is a corner cut by a gap, which bridge_ends() closes.
size_t Graph::trim_hooks() {
  size_t done = 0;
  const double cos_turn = 0.5;
  for (size_t vi = 0; vi < r_.vertices.size(); ++vi) {
    for (int v = static_cast<int>(vi); degree(v) == 1;) {
      const int e = inc_[v][0];
      const int u = other(e, v);
      if (degree(u) != 2) break;
      const int f = inc_[u][0] == e ? inc_[u][1] : inc_[u][0];
      // The stroke's width: the widest edge of the chain within a few hook lengths.
      double w = 0;
      for (int g : walk_from(v, 3 * length(e)).edges) w = std::max(w, width(g));
      if (length(e) > o_.hook * w) break;
      const int n = other(f, u);
      const Vec2 pv = pos(v), pu = pos(u), pn = pos(n);
      const double l1 = dist(pv, pu), l2 = dist(pu, pn);
      if (l1 <= 0 || l2 <= 0) break;
      const double c = ((pv.x - pu.x) * (pu.x - pn.x) + (pv.y - pu.y) * (pu.y - pn.y)) / (l1 * l2);
      if (c >= cos_turn) break;
      if (another_end_near(v, w)) break;
      kill_edge(e, u);
      r_.vertex_mass[u] += r_.vertex_mass[v];
      r_.vertex_mass[v] = 0;
      ++done;
      v = u;
    }
  }
  return done;
}

// Removes doubled strokes: of two chains joining the same two junctions and lying within the
// stroke's width of each other along their whole length (a stroke split around a speck of paper
// or a noisy stretch), the one with less ink goes, its ink going to a junction; likewise of two
// branches from one junction to two ends, the lighter if it lies all along within the width of
// the other (a stroke's end drawn twice, or a short branch beside it). Given the ink, two chains
// between the same junctions that lie farther apart still double each other when one runs
// across the page (under half its length on ink: specks strung together beside a stroke) and
// the other along the ink (nine tenths or more): the first goes. Repeated while it finds some,
// since junctions left with two edges join chains.
size_t Graph::undouble() {
  struct Chain {
    int a, b;
    std::vector<int> edges, inner;
    std::vector<Vec2> points;
    double mass = 0, width = 0;
  };
  // Largest distance from the points of p to the polyline q.
  auto reach = [](const std::vector<Vec2>& p, const std::vector<Vec2>& q) {
    double worst = 0;
    for (const Vec2& x : p) {
      double best = std::numeric_limits<double>::infinity();
      for (size_t k = 0; k + 1 < q.size(); ++k) best = std::min(best, dist_to_segment(q[k], q[k + 1], x));
      worst = std::max(worst, best);
    }
    return worst;
  };
  // A chain goes, its ink (and that of its inner vertices and of `end`, if any) to its first vertex.
  auto remove = [&](Chain& gone, int end) {
    for (int e : gone.edges) kill_edge(e, gone.a);
    std::vector<int> verts = gone.inner;
    if (end >= 0) verts.push_back(end);
    for (int u : verts) r_.vertex_mass[gone.a] += r_.vertex_mass[u], r_.vertex_mass[u] = 0;
    gone.edges.clear();
  };
  size_t done = 0;
  for (bool again = true; again;) {
    again = false;
    std::vector<Chain> chains, forks;
    std::vector<char> seen(r_.edges.size(), 0);
    for (size_t vi = 0; vi < r_.vertices.size(); ++vi) {
      const int v = static_cast<int>(vi);
      if (degree(v) < 3) continue;
      for (int e0 : inc_[v]) {
        if (seen[e0]) continue;
        Chain c;
        c.a = v;
        c.points.push_back(pos(v));
        for (int e = e0, u = v;;) {
          seen[e] = 1;
          c.edges.push_back(e);
          c.mass += edge(e).mass;
          c.width = std::max(c.width, width(e));
          u = other(e, u);
          c.points.push_back(pos(u));
          if (degree(u) != 2 || u == v) { c.b = u; break; }
          c.inner.push_back(u);
          e = inc_[u][0] == e ? inc_[u][1] : inc_[u][0];
        }
        if (c.b != c.a && degree(c.b) >= 3) chains.push_back(std::move(c));
        else if (c.b != c.a && degree(c.b) == 1) forks.push_back(std::move(c));
      }
    }
    // Two branches from one junction to two ends, the lighter within the width of the other all
    // along.
    std::sort(forks.begin(), forks.end(), [](const Chain& x, const Chain& y) { return x.a < y.a; });
    for (size_t i = 0; i < forks.size(); ++i)
      for (size_t j = i + 1; j < forks.size() && forks[j].a == forks[i].a; ++j) {
        Chain& x = forks[i];
        Chain& y = forks[j];
        if (x.edges.empty() || y.edges.empty() || degree(x.a) < 3) continue;
        Chain& gone = x.mass < y.mass ? x : y;
        const Chain& kept = x.mass < y.mass ? y : x;
        if (reach(gone.points, kept.points) > o_.undouble * std::max(x.width, y.width)) continue;
        remove(gone, gone.b);
        ++done;
        again = true;
      }
    std::sort(chains.begin(), chains.end(), [](const Chain& x, const Chain& y) {
      return std::minmax(x.a, x.b) < std::minmax(y.a, y.b);
    });
    for (size_t i = 0; i < chains.size(); ++i)
      for (size_t j = i + 1; j < chains.size() && std::minmax(chains[j].a, chains[j].b) == std::minmax(chains[i].a, chains[i].b); ++j) {
        Chain& x = chains[i];
        Chain& y = chains[j];
        if (x.edges.empty() || y.edges.empty()) continue;
        if (degree(x.a) < 3 || degree(x.b) < 3) continue;
        const double w = o_.undouble * std::max(x.width, y.width);
        Chain* gone = nullptr;
        if (reach(x.points, y.points) <= w && reach(y.points, x.points) <= w) {
          gone = x.mass < y.mass ? &x : &y;
        } else if (on_ink_) {
          // Farther apart: a chain across the page beside one along the ink (specks strung
          // together next to a stroke) doubles it all the same.
          const double sx = ink_share(x.points), sy = ink_share(y.points);
          if (std::min(sx, sy) < kPageChainInk && std::max(sx, sy) >= kInkChainInk) gone = sx < sy ? &x : &y;
        }
        if (!gone) continue;
        remove(*gone, -1);
        ++done;
        again = true;
      }
  }
  return done;
}

// Removes stray strokes: a separate path (no junction) that runs within `undouble` widths of
// another, longer group of edges all along (a sketchy overdraw, or a faint edge of a stroke
// found apart from it) and so doubles it. Its ink goes to the nearest vertex of that group.
size_t Graph::drop_strays() {
  const std::vector<Group> all = groups();
  std::vector<int> comp(r_.vertices.size(), -1);
  std::vector<double> comp_length(all.size(), 0);
  std::vector<char> branched(all.size(), 0);
  for (size_t c = 0; c < all.size(); ++c) {
    for (int v : all[c].verts) comp[v] = static_cast<int>(c), branched[c] |= degree(v) >= 3;
    for (int e : all[c].edges) comp_length[c] += length(e);
  }
  size_t done = 0;
  for (size_t c = 0; c < all.size(); ++c) {
    const std::vector<int>& comp_edges = all[c].edges;
    if (branched[c] || comp_edges.empty()) continue;
    double w = 0;
    for (int e : comp_edges) w = std::max(w, width(e));
    // Every point along the path (each unit) near an edge of one longer group; `reach` is the
    // farthest the test below can accept (max_width_ bounds every edge's width).
    const double reach = 0.5 * o_.undouble * (w + max_width_);
    int host = -1, host_vertex = -1;
    bool doubled = true;
    for (int e : comp_edges) {
      const Vec2 a = pos(edge(e).a), b = pos(edge(e).b);
      const int n = std::max(1, static_cast<int>(std::ceil(length(e))));
      for (int k = 0; k <= n && doubled; ++k) {
        const double t = static_cast<double>(k) / n;
        const Vec2 p{a.x + t * (b.x - a.x), a.y + t * (b.y - a.y)};
        bool near = false;
        for (int f : edges_near(p, p, reach)) {
          const int g = comp[edge(f).a];
          if (g == static_cast<int>(c) || (host >= 0 && g != host) || comp_length[g] < 2 * comp_length[c]) continue;
          const auto [q, u] = closest_on_segment(pos(edge(f).a), pos(edge(f).b), p);
          if (dist(p, q) > 0.5 * o_.undouble * (w + width(f))) continue;
          near = true;
          if (host < 0) host = g, host_vertex = u < 0.5 ? edge(f).a : edge(f).b;
          break;
        }
        doubled = near;
      }
      if (!doubled) break;
    }
    if (!doubled || host < 0) continue;
    for (int e : comp_edges) kill_edge(e, host_vertex);
    for (int v : all[c].verts) r_.vertex_mass[host_vertex] += r_.vertex_mass[v], r_.vertex_mass[v] = 0;
    ++done;
  }
  return done;
}

// Removes small loops: a chain from a junction back to itself that stays within `undouble`
// widths of the strokes there (a speck touching a stroke, ringed by edges around it; a real loop
// has a hole, so it reaches farther than the stroke is wide). Its ink goes to the junction.
size_t Graph::drop_loops() {
  size_t done = 0;
  for (size_t vi = 0; vi < r_.vertices.size(); ++vi) {
    const int v = static_cast<int>(vi);
    if (degree(v) < 3) continue;
    for (size_t k = 0; k < inc_[v].size(); ++k) {
      const int first = inc_[v][k];
      const Walk loop = walk_from_edge(v, first);
      if (loop.end != v) continue;
      double w = 0, far = 0;
      for (int f : inc_[v])
        if (std::find(loop.edges.begin(), loop.edges.end(), f) == loop.edges.end()) w = std::max(w, width(f));
      for (int u : loop.inner) far = std::max(far, dist(pos(u), pos(v)));
      if (w <= 0 || far > o_.undouble * w) continue;
      for (int e : loop.edges) kill_edge(e, v);
      for (int u : loop.inner) r_.vertex_mass[v] += r_.vertex_mass[u], r_.vertex_mass[u] = 0;
      ++done;
      k = static_cast<size_t>(-1);  // the junction's edges changed: look again from the first
      if (degree(v) < 3) break;
    }
  }
  return done;
}

// Removes faint rungs: a chain between two junctions of degree 3, no longer than kFaintReach
// stroke widths, with under kFaint of the ink per length of the strokes at its ends, that is the
// stem of a T at both (the two other edges there within 30 degrees of a straight line) and whose
// ends stay joined without it within 2 kFaintReach widths: a speck in the gap between two
// strokes, or in the notch where two converge, joined to both across it (a small cycle of edges
// with a faint side; at a split X-junction, a triangle). Its ink goes to its two ends.
size_t Graph::drop_rungs() {
  size_t done = 0;
  for (size_t vi = 0; vi < r_.vertices.size(); ++vi) {
    const int a = static_cast<int>(vi);
    for (size_t k = 0; k < inc_[a].size() && degree(a) == 3; ++k) {
      const Walk rung = walk_from_edge(a, inc_[a][k]);
      const int b = rung.end;
      if (b == a || degree(a) != 3 || degree(b) != 3) continue;
      // At each end the stroke passes straight through (the rung the stem of a T).
      auto through = [&](int v, int own) {
        Vec2 d[2];
        int n = 0;
        for (int f : inc_[v])
          if (f != own) {
            const Vec2 p = pos(other(f, v));
            const double l = dist(p, pos(v));
            if (l <= 0) return false;
            d[n++] = {(p.x - pos(v).x) / l, (p.y - pos(v).y) / l};
          }
        return d[0].x * d[1].x + d[0].y * d[1].y <= -kAhead;
      };
      if (!through(a, rung.edges.front()) || !through(b, rung.edges.back())) continue;
      double mass = 0, w = 0, density = 0;
      for (int e : rung.edges) mass += edge(e).mass;
      stroke_beside(a, rung.edges.front(), w, density);
      stroke_beside(b, rung.edges.back(), w, density);
      if (mass <= 0 || rung.length > kFaintReach * w || mass >= kFaint * density * rung.length) continue;
      // Joined without it: from a, not through its first edge (its inner vertices lead nowhere else).
      if (!within_reach(a, b, 2 * kFaintReach * w, rung.edges.front())) continue;
      for (int e : rung.edges) {
        r_.vertex_mass[b] += 0.5 * edge(e).mass;
        edge(e).mass *= 0.5;
        kill_edge(e, a);
      }
      for (int u : rung.inner) {
        r_.vertex_mass[a] += 0.5 * r_.vertex_mass[u];
        r_.vertex_mass[b] += 0.5 * r_.vertex_mass[u];
        r_.vertex_mass[u] = 0;
      }
      ++done;
      k = static_cast<size_t>(-1);  // a's edges changed: look again from the first
    }
  }
  return done;
}

// The degree of the vertex that merging the two ends of edge e would make (its edges to one
// neighbour counted once, as fuse_parallel makes them one).
int Graph::merged_degree(int e) const {
  std::vector<int> neighbours;
  for (int v : {edge(e).a, edge(e).b})
    for (int f : inc_[v]) {
      const int u = other(f, v);
      if (f != e && std::find(neighbours.begin(), neighbours.end(), u) == neighbours.end()) neighbours.push_back(u);
    }
  return static_cast<int>(neighbours.size());
}

size_t Graph::merge_junctions() {
  size_t done = 0;
  for (bool again = true; again;) {
    again = false;
    for (size_t ei = 0; ei < r_.edges.size(); ++ei) {
      const int e = static_cast<int>(ei);
      if (!alive(e)) continue;
      const int a = edge(e).a, b = edge(e).b;
      if (degree(a) < 3 || degree(b) < 3) continue;
      if (length(e) > o_.merge * widest_at(e)) continue;
      // Merging stops at four strokes: two junctions whose merged vertex would have more than
      // four neighbours are crossings side by side (hatch lines across a flagpole), not one.
      if (merged_degree(e) > 4) continue;
      // The merged vertex sits between the two, weighted by degree.
      const double da = degree(a), db = degree(b);
      const Vec2 m{(da * pos(a).x + db * pos(b).x) / (da + db), (da * pos(a).y + db * pos(b).y) / (da + db)};
      std::vector<int> moved;
      for (int v : {a, b})
        for (int f : inc_[v])
          if (f != e) moved.push_back(f);
      // Two edges to the same neighbour will coincide: they become one (a doubled stroke).
      std::vector<int> ends;
      for (int f : moved) ends.push_back(other(f, edge(f).a == a || edge(f).b == a ? a : b));
      std::vector<int> ignore = moved;
      ignore.push_back(e);
      bool blocked = false;
      for (size_t k = 0; k < moved.size() && !blocked; ++k) blocked = crosses(m, pos(ends[k]), a, ends[k], ignore);
      // The moved edges among themselves share only the merged vertex; check them pairwise.
      for (size_t i = 0; i < moved.size() && !blocked; ++i)
        for (size_t j = i + 1; j < moved.size() && !blocked; ++j) {
          if (ends[i] == ends[j]) continue;
          blocked = overlap(KSegment(KPoint(m.x, m.y), KPoint(pos(ends[i]).x, pos(ends[i]).y)),
                            KSegment(KPoint(m.x, m.y), KPoint(pos(ends[j]).x, pos(ends[j]).y)));
        }
      if (blocked) continue;
      kill_edge(e, a);
      for (int f : std::vector<int>(inc_[b])) {
        ResultEdge& g = edge(f);
        (g.a == b ? g.a : g.b) = a;
        inc_[a].push_back(f);
      }
      inc_[b].clear();
      r_.vertex_mass[a] += r_.vertex_mass[b];
      r_.vertex_mass[b] = 0;
      r_.vertices[a] = m;
      fuse_parallel(a);
      for (int f : inc_[a]) register_edge(f);
      ++done;
      again = true;
    }
  }
  return done;
}

// Closes acute forks where they meet: where two arms of a junction of degree 3 meet at under 60
// degrees, the ink between them is a blob whose centreline forks late, so the junction sits up
// to a few stroke widths short of where the arms' straight courses meet, on the third branch
// (the stem). The junction moves down its stem to that meeting point when the point is on the
// stem (within half its width), the arms' new last edges run over ink all the way and nothing
// would cross. Needs the ink mask.
size_t Graph::close_forks() {
  if (!on_ink_) return 0;
  size_t done = 0;
  for (size_t ji = 0; ji < r_.vertices.size(); ++ji) {
    const int j = static_cast<int>(ji);
    if (degree(j) != 3) continue;
    for (int si = 0; si < 3; ++si) {
      const int stem = inc_[j][si];
      const int s1 = other(stem, j);
      const double ws = width(stem);
      // Each arm's straight course: the line through its points 1.5 and 5 stroke widths from the
      // junction along it (or its end, if nearer); its vertices nearer than the first point bend
      // into the junction's blob and go, if they lie within half a width of the new last edge.
      struct Arm {
        int start = -1;          // the first vertex kept, 1.5 widths along or more
        std::vector<int> bent;   // the vertices between the junction and `start`
        std::vector<int> edges;  // the edges from the junction to `start`
        Vec2 near, dir;          // the course: its point nearer the junction, and towards it
      } arm[2];
      bool ok = true;
      for (int k = 0, a = 0; k < 3 && ok; ++k) {
        if (k == si) continue;
        const Walk w = walk_from_edge(j, inc_[j][k], 2 * kForkFar * max_width_);
        Arm& m = arm[a++];
        std::vector<int> chain{j};
        for (int v : w.inner) chain.push_back(v);
        chain.push_back(w.end);
        double wa = 0;
        for (int e : w.edges) wa = std::max(wa, std::min(width(e), ws));
        const double l1 = kForkNear * wa, l2 = kForkFar * wa;
        // The points at arc lengths l1 and l2 (l2 clamped to the chain's end).
        double arc = 0;
        Vec2 p1{}, p2{};
        bool have1 = false, have2 = false;
        for (size_t i = 0; i + 1 < chain.size() && !have2; ++i) {
          const Vec2 q0 = pos(chain[i]), q1 = pos(chain[i + 1]);
          const double len = dist(q0, q1);
          auto at = [&](double l) { const double t = len > 0 ? (l - arc) / len : 0; return Vec2{q0.x + t * (q1.x - q0.x), q0.y + t * (q1.y - q0.y)}; };
          if (!have1 && arc + len >= l1) { p1 = at(l1); have1 = true; }
          if (have1 && arc + len >= l2) { p2 = at(l2); have2 = true; }
          if (!have1) {
            m.edges.push_back(w.edges[i]);
            if (i + 1 < chain.size() - 1) m.bent.push_back(chain[i + 1]);
          } else if (m.start < 0) {
            m.edges.push_back(w.edges[i]);
            m.start = chain[i + 1];
          }
          arc += len;
        }
        if (!have2 && have1) p2 = pos(chain.back()), have2 = dist(p1, p2) >= wa;
        const double len = dist(p1, p2);
        if (!have1 || !have2 || m.start < 0 || !(len > 0)) { ok = false; break; }
        m.near = p1;
        m.dir = {(p1.x - p2.x) / len, (p1.y - p2.y) / len};
      }
      if (!ok) continue;
      // Three separate chains (no triangle through the junction), so that the moves make no
      // doubled edge.
      for (const Arm& m : arm) {
        ok = ok && m.start != s1 && std::find(m.bent.begin(), m.bent.end(), s1) == m.bent.end();
        for (int f : inc_[m.start])
          ok = ok && (other(f, m.start) != j || std::find(m.edges.begin(), m.edges.end(), f) != m.edges.end());
      }
      // (and no loop: neither arm comes back to the junction or meets the other)
      for (const Arm& m : arm) ok = ok && m.start != j;
      for (int v : arm[0].bent) ok = ok && v != arm[1].start && std::find(arm[1].bent.begin(), arm[1].bent.end(), v) == arm[1].bent.end();
      for (int v : arm[1].bent) ok = ok && v != arm[0].start;
      if (!ok || arm[0].start == arm[1].start) continue;
      // Acute: the arms' courses within 60 degrees of each other.
      if (arm[0].dir.x * arm[1].dir.x + arm[0].dir.y * arm[1].dir.y < kForkCos) continue;
      // Where the two courses meet, ahead of both.
      const Vec2 n0 = arm[0].near, n1 = arm[1].near, d0 = arm[0].dir, d1 = arm[1].dir;
      // (Nearly parallel courses, under 15 degrees apart, are strands of one stroke, not a fork.)
      double t0 = 0, t1 = 0;
      if (!lines_meet(n0, d0, n1, d1, kCornerSine, t0, t1)) continue;
      if (t0 < 0 || t1 < 0) continue;
      const Vec2 x{n0.x + t0 * d0.x, n0.y + t0 * d0.y};
      // On the stem, beyond the junction by half a width to a few widths: the stem's vertices
      // passed (or within a quarter width of the new place) go, if they lie within half a width of
      // the stem's course from the junction.
      const Walk sw = walk_from_edge(j, stem, kForkReach * ws);
      std::vector<int> schain{j};
      for (int v : sw.inner) schain.push_back(v);
      schain.push_back(sw.end);
      size_t seg = 0;
      Vec2 p{};
      double best = std::numeric_limits<double>::infinity();
      for (size_t i = 0; i + 1 < schain.size(); ++i) {
        const Vec2 q = closest_on_segment(pos(schain[i]), pos(schain[i + 1]), x).first;
        if (dist(q, x) < best) best = dist(q, x), p = q, seg = i;
      }
      if (best > 0.5 * ws || dist(p, pos(j)) < 0.5 * ws || dist(p, pos(j)) > kForkReach * ws) continue;
      if (dist(p, pos(schain[seg + 1])) < 0.25 * ws) ++seg;  // that vertex goes too
      if (seg + 1 >= schain.size() || dist(p, pos(schain[seg + 1])) < 0.25 * ws) continue;
      std::vector<int> passed(schain.begin() + 1, schain.begin() + 1 + seg);
      const int s_next = schain[seg + 1];
      bool straight = s_next != j;
      for (int v : passed) straight = straight && dist_to_segment(pos(j), p, pos(v)) <= 0.5 * ws;
      for (const Arm& m : arm)
        for (size_t i = 1; i <= seg + 1; ++i)
          straight = straight && schain[i] != m.start && std::find(m.bent.begin(), m.bent.end(), schain[i]) == m.bent.end();
      if (!straight) continue;
      // The arms' new last edges, from where their courses start, over ink and crossing nothing.
      std::vector<int> mine(sw.edges.begin(), sw.edges.begin() + seg + 1);
      for (const Arm& m : arm) mine.insert(mine.end(), m.edges.begin(), m.edges.end());
      bool clear = !crosses(p, pos(s_next), j, s_next, mine);
      for (const Arm& m : arm) {
        clear = clear && over_ink(m.near, p) && !crosses(pos(m.start), p, m.start, j, mine);
        for (int v : m.bent) clear = clear && dist_to_segment(pos(m.start), p, pos(v)) <= 0.5 * ws;
      }
      if (!clear) continue;
      for (const Arm& m : arm)
        for (int v : m.bent) remove_degree2(v);
      for (int v : passed) remove_degree2(v);
      move_vertex(j, p);
      ++done;
      break;
    }
  }
  return done;
}

bool Graph::is_spur(const Walk& walk, int from) const {
  const int cur = walk.end, prev = walk.last_edge;
  if (degree(cur) < 3) return false;
  double w = 0, density = 0, mass = 0;
  stroke_beside(cur, prev, w, density);
  double area = 0;  // of the chain's stroke: length x width
  for (int e : walk.edges) mass += edge(e).mass, area += inked(e) ? length(e) * width(e) : 0;
  // A spur: shorter than the stroke is wide, or a faint branch (a speck pulled onto the line)
  // with far less ink per length than the stroke it hangs from, unless its free end (`from`) is
  // a light line's that stops at a darker stroke (a hatching line: it has two ends).
  const bool short_spur = walk.length <= o_.spur * w;
  const bool faint_spur = walk.length <= kFaintReach * w && mass < kFaint * density * walk.length &&
                          !(from >= 0 && light_end_[from]);
  // A branch whose ink covers little of its own stroke: a chain of specks, any length.
  const bool sparse_spur = mass < kSparse * area;
  return short_spur || faint_spur || sparse_spur;
}

size_t Graph::prune_spurs() {
  size_t done = 0;
  const size_t nv = r_.vertices.size();
  for (size_t vi = 0; vi < nv; ++vi) {
    const int v = static_cast<int>(vi);
    if (degree(v) != 1) continue;
    // Walk to the first vertex that is not of degree 2.
    const Walk walk = walk_from(v);
    if (!is_spur(walk, v)) continue;
    for (int e : walk.edges) kill_edge(e, walk.end);
    std::vector<int> verts = walk.inner;
    verts.push_back(v);
    for (int u : verts) {
      r_.vertex_mass[walk.end] += r_.vertex_mass[u];
      r_.vertex_mass[u] = 0;
    }
    ++done;
  }
  return done;
}

// Removes the vertices of degree 2 that sit within `deviation` of the chord of their two
// neighbours (small kinks, most often beside junctions), or within `wiggle` stroke widths of it
// where the neighbours are under two widths apart (noise on a short stretch) or where the vertex
// is within a stroke width of a junction, lightest kink first; each neighbour of a removed
// vertex keeps its place this pass. With `links_only`, only the last: vertices tied to their
// junction by a link (an edge without ink, from a join), whose jog the first pass left because
// a neighbour moved (as where two ends snapped onto an X).
size_t Graph::straighten(double deviation, double wiggle, bool links_only) {
  std::vector<std::pair<double, int>> kinks;
  for (size_t vi = 0; vi < r_.vertices.size(); ++vi) {
    const int v = static_cast<int>(vi);
    if (degree(v) != 2) continue;
    const int a = other(inc_[v][0], v), b = other(inc_[v][1], v);
    if (a == b) continue;
    const double d = dist_to_segment(pos(a), pos(b), pos(v));
    // Within a short stretch (neighbours under two stroke widths apart) a kink up to `wiggle`
    // stroke widths deep is noise.
    const double w = std::max(width(inc_[v][0]), width(inc_[v][1]));
    double allowed = dist(pos(a), pos(b)) <= 2 * w ? std::max(deviation, std::min(wiggle * w, o_.wiggle_max)) : deviation;
    if (links_only) allowed = 0;
    // So is one within a stroke width of a junction (the stroke there as wide as the junction's
    // widest edge): inside the junction's blob of ink the path's course is not seen.
    for (int u : {a, b}) {
      if (degree(u) < 3) continue;
      double wj = w;
      for (int f : inc_[u]) wj = std::max(wj, width(f));
      const bool link = (!inked(inc_[v][0]) && other(inc_[v][0], v) == u) || (!inked(inc_[v][1]) && other(inc_[v][1], v) == u);
      if (links_only && !link) continue;
      if (dist(pos(v), pos(u)) <= wj) allowed = std::max(allowed, std::min(wiggle * wj, o_.wiggle_max));
    }
    if (d <= allowed && allowed > 0) kinks.push_back({d, v});
  }
  std::sort(kinks.begin(), kinks.end());
  std::vector<char> fixed(r_.vertices.size(), 0);
  size_t done = 0;
  for (const auto& [d, v] : kinks) {
    if (fixed[v] || degree(v) != 2) continue;
    const int e1 = inc_[v][0], e2 = inc_[v][1];
    const int a = other(e1, v), b = other(e2, v);
    bool adjacent = false;
    for (int f : inc_[a]) adjacent |= other(f, a) == b;
    if (adjacent || crosses(pos(a), pos(b), a, b, {e1, e2})) continue;
    remove_degree2(v);
    fixed[a] = fixed[b] = 1;
    ++done;
  }
  return done;
}

// Removes switchbacks: where a path turns back by over 120 degrees at two neighbouring vertices
// of degree 2 joined by an edge no longer than `fold` stroke widths (a Z folded into the stroke
// by noise), the one whose removal leaves the straighter path goes. A single turn back (the tip
// of a spire) is never touched. Repeated until none is left.
size_t Graph::unfold() {
  // Does the path turn back at v (degree 2)?
  auto turns_back = [&](int v) {
    if (degree(v) != 2) return false;
    const Vec2 p = pos(v), a = pos(other(inc_[v][0], v)), b = pos(other(inc_[v][1], v));
    const double la = dist(p, a), lb = dist(p, b);
    return la > 0 && lb > 0 && (p.x - a.x) * (b.x - p.x) + (p.y - a.y) * (b.y - p.y) < -0.5 * la * lb;
  };
  size_t done = 0;
  for (bool again = true; again;) {
    again = false;
    for (size_t ei = 0; ei < r_.edges.size(); ++ei) {
      const int e = static_cast<int>(ei);
      if (!alive(e)) continue;
      const int u = edge(e).a, v = edge(e).b;
      if (!turns_back(u) || !turns_back(v)) continue;
      if (length(e) > o_.fold * widest_at(e)) continue;  // the stroke's width: the widest of the three edges
      // Remove the vertex whose neighbours' chord stays nearer to it.
      int best = -1;
      double best_d = std::numeric_limits<double>::infinity();
      for (int x : {u, v}) {
        const int a = other(inc_[x][0], x), b = other(inc_[x][1], x);
        if (a == b) continue;
        bool adjacent = false;
        for (int f : inc_[a]) adjacent |= other(f, a) == b;
        if (adjacent || crosses(pos(a), pos(b), a, b, {inc_[x][0], inc_[x][1]})) continue;
        const double d = dist_to_segment(pos(a), pos(b), pos(x));
        if (d < best_d) best_d = d, best = x;
      }
      if (best < 0) continue;
      remove_degree2(best);
      ++done;
      again = true;
    }
  }
  return done;
}

// Splits, at the ink, the edges next to a vertex of degree 2 turning moderately, where the ink
// beside the edge's middle lies off it (TidyOptions::curve_offset).
// Rounds the bends the ink rounds: a vertex of degree 2 turning by bend_min_turn to
// curve_max_turn degrees, whose ink crosses the bisector inside the turn, over curve_offset
// from the vertex (a polygon's vertex cutting across a rounded bend, not a sharp corner), gives
// way to the chord between the two points where a circle through that crossing touches its
// edges. One turn becomes two of half the angle, on the curve's own scale. Where the crossing
// is inside by less, the vertex moves there, onto the ink's centreline (the engine's vertex of
// chords around a bend sits outside it, and its turn reads sharper than the ink's).
size_t Graph::round_bends(std::span<const WeightedPoint> ink, const PointGrid& grid, size_t& settled) {
  const double cos_min = std::cos(o_.bend_min_turn * M_PI / 180), cos_max = std::cos(o_.curve_max_turn * M_PI / 180);
  size_t done = 0;
  const size_t nv = r_.vertices.size();
  for (size_t vi = 0; vi < nv; ++vi) {
    const int v = static_cast<int>(vi);
    if (degree(v) != 2) continue;
    const int ea = inc_[v][0], eb = inc_[v][1];
    const int ia = other(ea, v), ib = other(eb, v);
    const Vec2 p = pos(v), a = pos(ia), b = pos(ib);
    const double la = dist(a, p), lb = dist(p, b);
    if (la <= 0 || lb <= 0 || ia == ib) continue;
    const Vec2 ua{(a.x - p.x) / la, (a.y - p.y) / la}, ub{(b.x - p.x) / lb, (b.y - p.y) / lb};
    const double c = -(ua.x * ub.x + ua.y * ub.y);  // cosine of the turn
    if (!(c < cos_min && c > cos_max)) continue;
    // Inward along the bisector: where the ink's centreline crosses it.
    double nx = ua.x + ub.x, ny = ua.y + ub.y;
    const double nl = std::hypot(nx, ny);
    if (nl <= 0) continue;
    nx /= nl, ny /= nl;
    // The ink's points within `strip` of the bisector (a sharp corner's own two legs read
    // there as lying 0.5 strip tan(half the turn) inside on average).
    const double w = std::max(width(ea), width(eb)), reach = 0.5 * w + 2.0, strip = 0.5;
    double mass = 0, depth = 0;
    grid.around({p.x - reach, p.y - reach}, {p.x + reach, p.y + reach}, [&](int k) {
      const WeightedPoint& q = ink[k];
      const double dx = q.x - p.x, dy = q.y - p.y;
      const double along = dx * nx + dy * ny, across = -dx * ny + dy * nx;
      if (std::abs(across) > strip || along < -1.0 || along > reach) return;
      mass += q.mass;
      depth += q.mass * along;
    });
    if (mass <= 0) continue;
    depth /= mass;
    const double half = 0.5 * std::acos(std::clamp(c, -1.0, 1.0));  // half the turn
    if (depth <= 0.5 * strip * std::tan(half)) continue;  // no further in than a corner's legs
    if (depth < o_.curve_offset) {
      // Inside by a little: the vertex moves onto the ink.
      const Vec2 m{p.x + depth * nx, p.y + depth * ny};
      if (crosses(a, m, ia, v, {ea, eb}) || crosses(m, b, v, ib, {ea, eb})) continue;
      move_vertex(v, m);
      ++settled;
      continue;
    }
    // A circle tangent to both edges through that point: its radius and tangent length.
    const double radius = depth / (1 / std::cos(half) - 1);
    const double t = std::min({radius * std::tan(half), 0.45 * la, 0.45 * lb});
    if (t < 1.0) continue;
    const Vec2 p1{p.x + t * ua.x, p.y + t * ua.y}, p2{p.x + t * ub.x, p.y + t * ub.y};
    if (crosses(p1, p2, -1, -1, {ea, eb})) continue;
    // v's two edges are cut at the tangent points and v goes: the chord between them takes the
    // ink of the cut-off pieces.
    const int v1 = add_vertex(p1);
    split(ea, edge(ea).a == ia ? 1 - t / la : t / la, v1);
    const int v2 = add_vertex(p2);
    split(eb, edge(eb).a == v ? t / lb : 1 - t / lb, v2);
    remove_degree2(v);
    ++done;
  }
  return done;
}

size_t Graph::follow_curves(std::span<const WeightedPoint> ink, const PointGrid& grid) {
  // The edges to look at: both edges of every vertex of degree 2 that turns moderately.
  std::vector<char> look(r_.edges.size(), 0);
  const double cos_min = std::cos(o_.curve_min_turn * M_PI / 180), cos_max = std::cos(o_.curve_max_turn * M_PI / 180);
  for (size_t vi = 0; vi < r_.vertices.size(); ++vi) {
    const int v = static_cast<int>(vi);
    if (degree(v) != 2) continue;
    const Vec2 p = pos(v), a = pos(other(inc_[v][0], v)), b = pos(other(inc_[v][1], v));
    const double ux = p.x - a.x, uy = p.y - a.y, wx = b.x - p.x, wy = b.y - p.y;
    const double lu = std::hypot(ux, uy), lw = std::hypot(wx, wy);
    if (lu <= 0 || lw <= 0) continue;
    const double c = (ux * wx + uy * wy) / (lu * lw);  // cosine of the turn
    if (c < cos_min && c > cos_max) look[inc_[v][0]] = look[inc_[v][1]] = 1;
  }
  if (std::none_of(look.begin(), look.end(), [](char c) { return c; })) return 0;
  size_t done = 0;
  for (size_t ei = 0; ei < look.size(); ++ei) {
    const int e = static_cast<int>(ei);
    if (!look[ei] || !alive(e)) continue;
    const Vec2 a = pos(edge(e).a), b = pos(edge(e).b);
    const double len = length(e);
    if (len < o_.curve_min_length) continue;
    const double tx = (b.x - a.x) / len, ty = (b.y - a.y) / len, nx = -ty, ny = tx;
    // The ink beside the middle of the edge: along it t in [0.3, 0.7] of its length, across it
    // within half its stroke width and one more unit (at least 1.5).
    const double reach = std::max(1.5, 0.5 * edge(e).width + 1.0);
    const Vec2 mid{0.5 * (a.x + b.x), 0.5 * (a.y + b.y)};
    const double half = 0.2 * len + reach;
    double mass = 0, offset = 0;
    grid.around({mid.x - half, mid.y - half}, {mid.x + half, mid.y + half}, [&](int k) {
      const WeightedPoint& q = ink[k];
      const double qx = q.x - a.x, qy = q.y - a.y;
      const double t = (qx * tx + qy * ty) / len, d = qx * nx + qy * ny;
      if (t < 0.3 || t > 0.7 || std::abs(d) > reach) return;
      mass += q.mass;
      offset += q.mass * d;
    });
    if (mass <= 0) continue;
    offset /= mass;
    if (std::abs(offset) < o_.curve_offset || std::abs(offset) > 0.25 * len) continue;
    const Vec2 m{mid.x + offset * nx, mid.y + offset * ny};
    if (crosses(a, m, edge(e).a, -1, {e}) || crosses(m, b, -1, edge(e).b, {e})) continue;
    const int v = add_vertex(m);
    split(e, 0.5, v);
    ++done;
  }
  return done;
}

size_t Graph::drop_specks() {
  // The drawing's typical ink per length and stroke width (mass-weighted medians).
  std::vector<std::pair<double, double>> dens, wid;  // (value, mass)
  for (size_t e = 0; e < r_.edges.size(); ++e) {
    const int i = static_cast<int>(e);
    if (!alive(i) || edge(i).mass <= 0 || length(i) <= 0) continue;
    dens.push_back({edge(i).mass / length(i), edge(i).mass});
    wid.push_back({width(i), edge(i).mass});
  }
  auto median = [](std::vector<std::pair<double, double>>& v) {
    std::sort(v.begin(), v.end());
    double total = 0, acc = 0;
    for (auto& [x, m] : v) total += m;
    for (auto& [x, m] : v)
      if ((acc += m) >= 0.5 * total) return x;
    return v.empty() ? 0.0 : v.back().first;
  };
  if (dens.empty()) return 0;
  const double w = median(wid);
  const double least = o_.speck * median(dens) * w;
  size_t done = 0;
  for (const Group& g : groups()) {
    const std::vector<int>& verts = g.verts;
    const std::vector<int>& edges = g.edges;
    double mass = 0, mx = 0, my = 0;
    for (int e : edges) {
      const Vec2 a = pos(edge(e).a), b = pos(edge(e).b);
      mass += edge(e).mass;
      mx += edge(e).mass * 0.5 * (a.x + b.x);
      my += edge(e).mass * 0.5 * (a.y + b.y);
    }
    for (int v : verts) {
      mass += r_.vertex_mass[v];
      mx += r_.vertex_mass[v] * pos(v).x;
      my += r_.vertex_mass[v] * pos(v).y;
    }
    double area = 0, len = 0, inked_len = 0;
    for (int e : edges) {
      len += length(e);
      if (inked(e)) area += length(e) * width(e), inked_len += length(e);
    }
    // A light line left ending at a darker stroke (snap_ends) is a line, however faint, when it
    // is kLine of its own widths long.
    bool line = false;
    for (int v : verts) line = line || (light_end_[v] && inked_len > 0 && len >= kLine * area / inked_len);
    if ((mass >= least || line) && mass >= kSparse * area) continue;
    // A speck: one isolated vertex with all its mass, at its centre of mass.
    for (int e : edges) kill_edge(e, verts[0]);
    for (int v : verts) r_.vertex_mass[v] = 0;
    if (mass > 0) {
      r_.vertices[verts[0]] = {mx / mass, my / mass};
      r_.vertex_mass[verts[0]] = mass;
      r_.isolated.push_back({r_.vertices[verts[0]], mass});
    }
    ++done;
  }
  return done;
}

void Graph::compact() {
  // Vertices left with no edge and no mass go; the others are numbered again.
  std::vector<char> used(r_.vertices.size(), 0);
  for (const ResultEdge& e : r_.edges)
    if (e.a >= 0) used[e.a] = used[e.b] = 1;
  for (const ResultEdge& e : r_.filtered_edges) used[e.a] = used[e.b] = 1;
  std::vector<int> index(r_.vertices.size(), -1);
  std::vector<Vec2> vertices;
  std::vector<double> masses;
  for (size_t v = 0; v < r_.vertices.size(); ++v) {
    if (!used[v] && r_.vertex_mass[v] <= 0) continue;
    index[v] = static_cast<int>(vertices.size());
    vertices.push_back(r_.vertices[v]);
    masses.push_back(r_.vertex_mass[v]);
  }
  std::vector<ResultEdge> kept;
  for (const ResultEdge& e : r_.edges) {
    if (e.a < 0) continue;
    ResultEdge f = e;
    const double len = dist(pos(f.a), pos(f.b));
    f.relevance = f.normal + f.tangential > 0 ? f.mass * len * len / (f.normal + f.tangential)
                                              : std::numeric_limits<double>::infinity();
    f.a = index[f.a];
    f.b = index[f.b];
    kept.push_back(f);
  }
  for (ResultEdge& e : r_.filtered_edges) e.a = index[e.a], e.b = index[e.b];
  r_.edges.swap(kept);
  r_.vertices.swap(vertices);
  r_.vertex_mass.swap(masses);
}

} // namespace

TidyStats tidy_structure(Reconstruction& r, const TidyOptions& options, std::span<const WeightedPoint> ink,
                         const std::function<bool(double, double)>& on_ink,
                         const std::function<double(double, double)>& darkness) {
  TidyStats stats;
  if (r.edges.empty()) return stats;
  Graph g(r, options, on_ink, darkness);
  if (options.hook > 0) stats.hooks = g.trim_hooks();
  if (options.undouble > 0) stats.strays = g.drop_strays();
  if (options.snap > 0) stats.snapped = g.snap_ends();
  stats.light = g.light_ends();
  if (options.bridge > 0) stats.bridged = g.bridge_ends();
  if (options.cross > 0) stats.crossed = g.join_crossings();
  if (options.merge > 0) stats.merged = g.merge_junctions();
  if (options.undouble > 0) stats.undoubled = g.undouble();
  if (options.spur > 0) stats.pruned = g.prune_spurs();
  if (options.fork) stats.forks = g.close_forks();
  if (options.fork && stats.forks > 0 && options.merge > 0) stats.merged += g.merge_junctions();  // moved ones
  if (options.undouble > 0) stats.loops = g.drop_loops();
  if (options.undouble > 0) stats.rungs = g.drop_rungs();
  if (options.straighten > 0) stats.straightened = g.straighten(options.straighten, options.wiggle);
  if (options.straighten > 0) stats.straightened += g.straighten(options.straighten, options.wiggle, true);
  if (options.fold > 0) stats.unfolded = g.unfold();
  if (options.speck > 0) stats.specks = g.drop_specks();
  if (options.curve_offset > 0 && !ink.empty()) {
    const PointGrid grid(ink, 4.0);  // the ink, for both steps
    if (options.bend_min_turn > 0) stats.rounded = g.round_bends(ink, grid, stats.settled);
    stats.curved = g.follow_curves(ink, grid);
  }
  g.compact();
  return stats;
}

} // namespace otvec
