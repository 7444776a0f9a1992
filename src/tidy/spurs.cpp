// Spurs shorter than a stroke width go.
#include "tidy/tidy_graph.h"

namespace otvec::tidy_detail {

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

} // namespace otvec::tidy_detail
