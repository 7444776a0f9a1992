// The graph's shared judgements: which chains are spurs; the result made compact again.
#include "tidy/tidy_graph.h"

namespace otvec::tidy_detail {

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

} // namespace otvec::tidy_detail
