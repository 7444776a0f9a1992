// Hooks at ends: a short last edge that turns back goes.
#include "tidy/tidy_graph.h"

namespace otvec::tidy_detail {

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

} // namespace otvec::tidy_detail
