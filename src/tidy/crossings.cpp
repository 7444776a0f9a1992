// Paths that pass over each other's ink without meeting join there.
#include "tidy/tidy_graph.h"

namespace otvec::tidy_detail {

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

} // namespace otvec::tidy_detail
