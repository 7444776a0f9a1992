// Groups of edges with less ink than a short stroke become isolated vertices.
#include "tidy/tidy_graph.h"

namespace otvec::tidy_detail {

constexpr double kLine = 4;         // a light line left ending at a stroke, this many of its widths long, is no speck

size_t Graph::drop_specks() {
  // The drawing's typical ink per length and stroke width (mass-weighted medians).
  std::vector<std::pair<double, double>> dens, wid;  // (value, mass)
  for (size_t e = 0; e < r_.edges.size(); ++e) {
    const int i = static_cast<int>(e);
    if (!alive(i) || edge(i).mass <= 0 || length(i) <= 0) continue;
    dens.push_back({edge(i).mass / length(i), edge(i).mass});
    wid.push_back({width(i), edge(i).mass});
  }
  auto median = [](std::vector<std::pair<double, double>>& v) {
    std::sort(v.begin(), v.end());
    double total = 0, acc = 0;
    for (auto& [x, m] : v) total += m;
    for (auto& [x, m] : v)
      if ((acc += m) >= 0.5 * total) return x;
    return v.empty() ? 0.0 : v.back().first;
  };
  if (dens.empty()) return 0;
  const double w = median(wid);
  const double least = o_.speck * median(dens) * w;
  size_t done = 0;
  for (const Group& g : groups()) {
    const std::vector<int>& verts = g.verts;
    const std::vector<int>& edges = g.edges;
    double mass = 0, mx = 0, my = 0;
    for (int e : edges) {
      const Vec2 a = pos(edge(e).a), b = pos(edge(e).b);
      mass += edge(e).mass;
      mx += edge(e).mass * 0.5 * (a.x + b.x);
      my += edge(e).mass * 0.5 * (a.y + b.y);
    }
    for (int v : verts) {
      mass += r_.vertex_mass[v];
      mx += r_.vertex_mass[v] * pos(v).x;
      my += r_.vertex_mass[v] * pos(v).y;
    }
    double area = 0, len = 0, inked_len = 0;
    for (int e : edges) {
      len += length(e);
      if (inked(e)) area += length(e) * width(e), inked_len += length(e);
    }
    // A light line left ending at a darker stroke (snap_ends) is a line, however faint, when it
    // is kLine of its own widths long.
    bool line = false;
    for (int v : verts) line = line || (light_end_[v] && inked_len > 0 && len >= kLine * area / inked_len);
    if ((mass >= least || line) && mass >= kSparse * area) continue;
    // A speck: one isolated vertex with all its mass, at its centre of mass.
    for (int e : edges) kill_edge(e, verts[0]);
    for (int v : verts) r_.vertex_mass[v] = 0;
    if (mass > 0) {
      r_.vertices[verts[0]] = {mx / mass, my / mass};
      r_.vertex_mass[verts[0]] = mass;
      r_.isolated.push_back({r_.vertices[verts[0]], mass});
    }
    ++done;
  }
  return done;
}

} // namespace otvec::tidy_detail
