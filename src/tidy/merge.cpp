// Junctions closer than a stroke width become one vertex.
#include "tidy/tidy_graph.h"

namespace otvec::tidy_detail {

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

} // namespace otvec::tidy_detail
