// Kinks and switchbacks of degree-2 vertices go.
#include "tidy/tidy_graph.h"

namespace otvec::tidy_detail {

// Removes the vertices of degree 2 that sit within `deviation` of the chord of their two
// neighbours (small kinks, most often beside junctions), lightest kink first; each neighbour of
// a removed vertex keeps its place this pass.
size_t Graph::straighten(double deviation) {
  std::vector<std::pair<double, int>> kinks;
  for (size_t vi = 0; vi < r_.vertices.size(); ++vi) {
    const int v = static_cast<int>(vi);
    if (degree(v) != 2) continue;
    const int a = other(inc_[v][0], v), b = other(inc_[v][1], v);
    if (a == b) continue;
    const double d = dist_to_segment(pos(a), pos(b), pos(v));
    if (d <= deviation) kinks.push_back({d, v});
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

} // namespace otvec::tidy_detail
