// Kinks and switchbacks of degree-2 vertices go.
#include "tidy/tidy_graph.h"

namespace otvec::tidy_detail {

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

} // namespace otvec::tidy_detail
