// Ends across a gap in the ink join each other.
#include "tidy/tidy_graph.h"

namespace otvec::tidy_detail {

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

} // namespace otvec::tidy_detail
