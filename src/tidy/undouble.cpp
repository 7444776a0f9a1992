// Doubled strokes become one; separate strays beside a longer stroke and small loops go.
#include "tidy/tidy_graph.h"

namespace otvec::tidy_detail {

// Of two chains between the same junctions, one with less than this share of its length on ink
// goes when the other has at least kInkChainInk of its own.
constexpr double kPageChainInk = 0.5, kInkChainInk = 0.9;

// Removes doubled strokes: of two chains joining the same two junctions and lying within the
// stroke's width of each other along their whole length (a stroke split around a speck of paper
// or a noisy stretch), the one with less ink goes, its ink going to a junction; likewise of two
// branches from one junction to two ends, the lighter if it lies all along within the width of
// the other (a stroke's end drawn twice, or a short branch beside it). Given the ink, two chains
// between the same junctions that lie farther apart still double each other when one runs
// across the page (under half its length on ink: specks strung together beside a stroke) and
// the other along the ink (nine tenths or more): the first goes. Repeated while it finds some,
// since junctions left with two edges join chains.
size_t Graph::undouble() {
  struct Chain {
    int a, b;
    std::vector<int> edges, inner;
    std::vector<Vec2> points;
    double mass = 0, width = 0;
  };
  // Largest distance from the points of p to the polyline q.
  auto reach = [](const std::vector<Vec2>& p, const std::vector<Vec2>& q) {
    double worst = 0;
    for (const Vec2& x : p) {
      double best = std::numeric_limits<double>::infinity();
      for (size_t k = 0; k + 1 < q.size(); ++k) best = std::min(best, dist_to_segment(q[k], q[k + 1], x));
      worst = std::max(worst, best);
    }
    return worst;
  };
  // A chain goes, its ink (and that of its inner vertices and of `end`, if any) to its first vertex.
  auto remove = [&](Chain& gone, int end) {
    for (int e : gone.edges) kill_edge(e, gone.a);
    std::vector<int> verts = gone.inner;
    if (end >= 0) verts.push_back(end);
    for (int u : verts) r_.vertex_mass[gone.a] += r_.vertex_mass[u], r_.vertex_mass[u] = 0;
    gone.edges.clear();
  };
  size_t done = 0;
  for (bool again = true; again;) {
    again = false;
    std::vector<Chain> chains, forks;
    std::vector<char> seen(r_.edges.size(), 0);
    for (size_t vi = 0; vi < r_.vertices.size(); ++vi) {
      const int v = static_cast<int>(vi);
      if (degree(v) < 3) continue;
      for (int e0 : inc_[v]) {
        if (seen[e0]) continue;
        Chain c;
        c.a = v;
        c.points.push_back(pos(v));
        for (int e = e0, u = v;;) {
          seen[e] = 1;
          c.edges.push_back(e);
          c.mass += edge(e).mass;
          c.width = std::max(c.width, width(e));
          u = other(e, u);
          c.points.push_back(pos(u));
          if (degree(u) != 2 || u == v) { c.b = u; break; }
          c.inner.push_back(u);
          e = inc_[u][0] == e ? inc_[u][1] : inc_[u][0];
        }
        if (c.b != c.a && degree(c.b) >= 3) chains.push_back(std::move(c));
        else if (c.b != c.a && degree(c.b) == 1) forks.push_back(std::move(c));
      }
    }
    // Two branches from one junction to two ends, the lighter within the width of the other all
    // along.
    std::sort(forks.begin(), forks.end(), [](const Chain& x, const Chain& y) { return x.a < y.a; });
    for (size_t i = 0; i < forks.size(); ++i)
      for (size_t j = i + 1; j < forks.size() && forks[j].a == forks[i].a; ++j) {
        Chain& x = forks[i];
        Chain& y = forks[j];
        if (x.edges.empty() || y.edges.empty() || degree(x.a) < 3) continue;
        Chain& gone = x.mass < y.mass ? x : y;
        const Chain& kept = x.mass < y.mass ? y : x;
        if (reach(gone.points, kept.points) > o_.undouble * std::max(x.width, y.width)) continue;
        remove(gone, gone.b);
        ++done;
        again = true;
      }
    std::sort(chains.begin(), chains.end(), [](const Chain& x, const Chain& y) {
      return std::minmax(x.a, x.b) < std::minmax(y.a, y.b);
    });
    for (size_t i = 0; i < chains.size(); ++i)
      for (size_t j = i + 1; j < chains.size() && std::minmax(chains[j].a, chains[j].b) == std::minmax(chains[i].a, chains[i].b); ++j) {
        Chain& x = chains[i];
        Chain& y = chains[j];
        if (x.edges.empty() || y.edges.empty()) continue;
        if (degree(x.a) < 3 || degree(x.b) < 3) continue;
        const double w = o_.undouble * std::max(x.width, y.width);
        Chain* gone = nullptr;
        if (reach(x.points, y.points) <= w && reach(y.points, x.points) <= w) {
          gone = x.mass < y.mass ? &x : &y;
        } else if (on_ink_) {
          // Farther apart: a chain across the page beside one along the ink (specks strung
          // together next to a stroke) doubles it all the same.
          const double sx = ink_share(x.points), sy = ink_share(y.points);
          if (std::min(sx, sy) < kPageChainInk && std::max(sx, sy) >= kInkChainInk) gone = sx < sy ? &x : &y;
        }
        if (!gone) continue;
        remove(*gone, -1);
        ++done;
        again = true;
      }
  }
  return done;
}

// Removes stray strokes: a separate path (no junction) that runs within `undouble` widths of
// another, longer group of edges all along (a sketchy overdraw, or a faint edge of a stroke
// found apart from it) and so doubles it. Its ink goes to the nearest vertex of that group.
size_t Graph::drop_strays() {
  const std::vector<Group> all = groups();
  std::vector<int> comp(r_.vertices.size(), -1);
  std::vector<double> comp_length(all.size(), 0);
  std::vector<char> branched(all.size(), 0);
  for (size_t c = 0; c < all.size(); ++c) {
    for (int v : all[c].verts) comp[v] = static_cast<int>(c), branched[c] |= degree(v) >= 3;
    for (int e : all[c].edges) comp_length[c] += length(e);
  }
  size_t done = 0;
  for (size_t c = 0; c < all.size(); ++c) {
    const std::vector<int>& comp_edges = all[c].edges;
    if (branched[c] || comp_edges.empty()) continue;
    double w = 0;
    for (int e : comp_edges) w = std::max(w, width(e));
    // Every point along the path (each unit) near an edge of one longer group; `reach` is the
    // farthest the test below can accept (max_width_ bounds every edge's width).
    const double reach = 0.5 * o_.undouble * (w + max_width_);
    int host = -1, host_vertex = -1;
    bool doubled = true;
    for (int e : comp_edges) {
      const Vec2 a = pos(edge(e).a), b = pos(edge(e).b);
      const int n = std::max(1, static_cast<int>(std::ceil(length(e))));
      for (int k = 0; k <= n && doubled; ++k) {
        const double t = static_cast<double>(k) / n;
        const Vec2 p{a.x + t * (b.x - a.x), a.y + t * (b.y - a.y)};
        bool near = false;
        for (int f : edges_near(p, p, reach)) {
          const int g = comp[edge(f).a];
          if (g == static_cast<int>(c) || (host >= 0 && g != host) || comp_length[g] < 2 * comp_length[c]) continue;
          const auto [q, u] = closest_on_segment(pos(edge(f).a), pos(edge(f).b), p);
          if (dist(p, q) > 0.5 * o_.undouble * (w + width(f))) continue;
          near = true;
          if (host < 0) host = g, host_vertex = u < 0.5 ? edge(f).a : edge(f).b;
          break;
        }
        doubled = near;
      }
      if (!doubled) break;
    }
    if (!doubled || host < 0) continue;
    for (int e : comp_edges) kill_edge(e, host_vertex);
    for (int v : all[c].verts) r_.vertex_mass[host_vertex] += r_.vertex_mass[v], r_.vertex_mass[v] = 0;
    ++done;
  }
  return done;
}

// Removes small loops: a chain from a junction back to itself that stays within `undouble`
// widths of the strokes there (a speck touching a stroke, ringed by edges around it; a real loop
// has a hole, so it reaches farther than the stroke is wide). Its ink goes to the junction.
size_t Graph::drop_loops() {
  size_t done = 0;
  for (size_t vi = 0; vi < r_.vertices.size(); ++vi) {
    const int v = static_cast<int>(vi);
    if (degree(v) < 3) continue;
    for (size_t k = 0; k < inc_[v].size(); ++k) {
      const int first = inc_[v][k];
      const Walk loop = walk_from_edge(v, first);
      if (loop.end != v) continue;
      double w = 0, far = 0;
      for (int f : inc_[v])
        if (std::find(loop.edges.begin(), loop.edges.end(), f) == loop.edges.end()) w = std::max(w, width(f));
      for (int u : loop.inner) far = std::max(far, dist(pos(u), pos(v)));
      if (w <= 0 || far > o_.undouble * w) continue;
      for (int e : loop.edges) kill_edge(e, v);
      for (int u : loop.inner) r_.vertex_mass[v] += r_.vertex_mass[u], r_.vertex_mass[u] = 0;
      ++done;
      k = static_cast<size_t>(-1);  // the junction's edges changed: look again from the first
      if (degree(v) < 3) break;
    }
  }
  return done;
}

} // namespace otvec::tidy_detail
