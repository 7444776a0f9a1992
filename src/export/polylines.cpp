// Chaining edges into polylines.
#include "otvec/polylines.h"

#include <cmath>

namespace otvec {

std::vector<Polyline> chain_polylines(const Reconstruction& r) {
  const int nv = static_cast<int>(r.vertices.size());
  const int ne = static_cast<int>(r.edges.size());
  // Adjacency in compressed rows: for each vertex, its incident edges.
  std::vector<int> start(nv + 1, 0), adj(2 * ne);
  for (const ResultEdge& e : r.edges) { start[e.a + 1]++; start[e.b + 1]++; }
  for (int v = 0; v < nv; ++v) start[v + 1] += start[v];
  std::vector<int> fill(start.begin(), start.end() - 1);
  for (int i = 0; i < ne; ++i) { adj[fill[r.edges[i].a]++] = i; adj[fill[r.edges[i].b]++] = i; }
  auto degree = [&](int v) { return start[v + 1] - start[v]; };
  std::vector<char> used(ne, 0);
  std::vector<Polyline> out;
  auto walk = [&](int v, int e, Polyline& p) {
    // From v along e, on through vertices of degree 2, until an end, a junction or a used edge.
    p.vertices.push_back(v);
    for (;;) {
      used[e] = 1;
      p.edges.push_back(e);
      const int w = r.edges[e].a == v ? r.edges[e].b : r.edges[e].a;
      if (degree(w) != 2) { p.vertices.push_back(w); return; }
      int next = -1;
      for (int k = start[w]; k < start[w + 1]; ++k)
        if (!used[adj[k]]) next = adj[k];
      if (next < 0) {  // back at the start of a cycle
        if (w == p.vertices.front()) p.closed = true;
        else p.vertices.push_back(w);
        return;
      }
      p.vertices.push_back(w);
      v = w;
      e = next;
    }
  };
  for (int v = 0; v < nv; ++v) {
    if (degree(v) == 2) continue;
    for (int k = start[v]; k < start[v + 1]; ++k) {
      if (used[adj[k]]) continue;
      Polyline p;
      walk(v, adj[k], p);
      out.push_back(std::move(p));
    }
  }
  for (int e = 0; e < ne; ++e) {
    if (used[e]) continue;
    Polyline p;
    walk(r.edges[e].a, e, p);
    out.push_back(std::move(p));
  }
  return out;
}

double polyline_width(const Reconstruction& r, const Polyline& p) {
  double m = 0, n2 = 0, mw = 0;
  for (int e : p.edges) {
    const ResultEdge& x = r.edges[e];
    m += x.mass;
    n2 += x.normal;
    mw += x.mass * x.width;
  }
  if (!(m > 0)) return 0;
  if (mw > 0) return mw / m;
  return std::sqrt(12 * n2 / m);
}

} // namespace otvec
