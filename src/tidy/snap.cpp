// Dangling ends that stop short of a stroke join it (T- and X-junctions); a lighter line (hatching) only where another goes on across the stroke.
#include "tidy/tidy_graph.h"

namespace otvec::tidy_detail {

constexpr double kTouch = 0.4;      // an end this many of its widths from an edge touches its stroke
constexpr double kTouchMax = 3.0;   // ... and at most this many input units (a wide stroke says little)
constexpr double kLight = 0.7;      // a line whose ink is under this share of a stroke's darkness is lighter than it
constexpr double kLightRay = 1.25;  // ... and joins a darker stroke its course meets this many widths ahead
constexpr double kAcross = 1.5;     // two light lines stopping at a stroke this many of its widths apart cross it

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

} // namespace otvec::tidy_detail
