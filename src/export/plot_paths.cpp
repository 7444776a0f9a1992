// The drawn paths: chains joined through junctions, widths in classes, a short pen order.
#include "otvec/plot_paths.h"

#include "export/pen_order.h"
#include "otvec/curves.h"
#include "otvec/polylines.h"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <numeric>
#include <utility>

namespace otvec {
namespace {

double dist(Vec2 a, Vec2 b) { return std::hypot(a.x - b.x, a.y - b.y); }
double round3(double w) { return std::round(w * 1000) / 1000; }

// Strokes whose widths differ by less than this ratio are alike: one class.
constexpr double kAlikeRatio = 1.3;

// Each width's class: a weighted 1-D k-means from the weighted quantiles, then neighbouring
// classes closer than kAlikeRatio merged. Returns the class widths, ascending.
std::vector<double> width_classes(const std::vector<double>& w, const std::vector<double>& weight, int k_max, std::vector<int>& cls) {
  const size_t n = w.size();
  cls.assign(n, 0);
  if (n == 0) return {};
  std::vector<size_t> by(n);
  std::iota(by.begin(), by.end(), 0);
  std::sort(by.begin(), by.end(), [&](size_t a, size_t b) { return w[a] < w[b]; });
  std::vector<double> centre;
  if (k_max <= 0) {
    for (size_t i : by)
      if (centre.empty() || round3(w[i]) != centre.back()) centre.push_back(round3(w[i]));
  } else {
    const double total = std::accumulate(weight.begin(), weight.end(), 0.0);
    double acc = 0;
    size_t q = 0;
    for (size_t i : by) {  // the widths at the middles of k equal shares of the weight
      acc += weight[i];
      while (q < static_cast<size_t>(k_max) && acc >= total * (q + 0.5) / k_max) {
        if (centre.empty() || w[i] != centre.back()) centre.push_back(w[i]);
        ++q;
      }
    }
    for (int it = 0;; ++it) {
      std::vector<double> sum(centre.size(), 0), mass(centre.size(), 0);
      size_t c = 0;
      for (size_t i : by) {  // sorted widths: the nearest centre only moves up
        while (c + 1 < centre.size() && std::abs(w[i] - centre[c + 1]) <= std::abs(w[i] - centre[c])) ++c;
        sum[c] += weight[i] * w[i];
        mass[c] += weight[i];
      }
      std::vector<double> next;
      for (size_t k = 0; k < centre.size(); ++k)
        if (mass[k] > 0) next.push_back(sum[k] / mass[k]);
      // Merge the closest alike neighbours, one pair a round, until none are alike.
      size_t best = 0;
      double best_ratio = 1e300;
      for (size_t k = 0; k + 1 < next.size(); ++k)
        if (next[k + 1] / next[k] < best_ratio) best_ratio = next[k + 1] / next[k], best = k;
      const bool merge = best_ratio < kAlikeRatio;
      if (merge) {
        next[best] = (next[best] + next[best + 1]) / 2;
        next.erase(next.begin() + best + 1);
      }
      const bool same = next == centre;
      centre = std::move(next);
      if ((same && !merge) || it > 100) break;
    }
    for (double& c : centre) c = round3(c);
    centre.erase(std::unique(centre.begin(), centre.end()), centre.end());
  }
  for (size_t i = 0; i < n; ++i) {  // the nearest centre (ascending: beside where w[i] would go)
    size_t c = static_cast<size_t>(std::lower_bound(centre.begin(), centre.end(), w[i]) - centre.begin());
    if (c == centre.size() || (c > 0 && w[i] - centre[c - 1] <= centre[c] - w[i])) --c;
    cls[i] = static_cast<int>(c);
  }
  return centre;
}

Vec2 unit(Vec2 a, Vec2 b) {
  const double d = dist(a, b);
  return d > 0 ? Vec2{(b.x - a.x) / d, (b.y - a.y) / d} : Vec2{};
}

void append(CurvePath& to, const CurvePath& from) {
  if (to.pieces.empty()) to.start = from.start;
  to.pieces.insert(to.pieces.end(), from.pieces.begin(), from.pieces.end());
}

// Pairs of chain ends (2 * chain + 0 at its start, + 1 at its end) joined at shared junctions:
// at each node, the pairs of ends of one class (width, and colour) that continue straightest, greedily.
std::vector<int> join_ends(const Reconstruction& r, const std::vector<Polyline>& chains, const std::vector<int64_t>& cls) {
  const size_t m = chains.size();
  std::vector<int> partner(2 * m, -1);
  std::vector<std::vector<int>> at(r.vertices.size());
  std::vector<Vec2> out(2 * m);  // the direction leaving the node along the chain
  for (size_t c = 0; c < m; ++c) {
    const Polyline& p = chains[c];
    if (p.closed) continue;
    const size_t k = p.vertices.size();
    at[p.vertices[0]].push_back(static_cast<int>(2 * c));
    at[p.vertices[k - 1]].push_back(static_cast<int>(2 * c + 1));
    out[2 * c] = unit(r.vertices[p.vertices[0]], r.vertices[p.vertices[1]]);
    out[2 * c + 1] = unit(r.vertices[p.vertices[k - 1]], r.vertices[p.vertices[k - 2]]);
  }
  std::vector<std::pair<double, std::pair<int, int>>> pairs;
  for (const std::vector<int>& ends : at) {
    if (ends.size() < 2) continue;
    pairs.clear();
    for (size_t i = 0; i < ends.size(); ++i)
      for (size_t j = i + 1; j < ends.size(); ++j) {
        const int a = ends[i], b = ends[j];
        if (cls[a / 2] != cls[b / 2]) continue;
        pairs.push_back({out[a].x * out[b].x + out[a].y * out[b].y, {a, b}});
      }
    std::sort(pairs.begin(), pairs.end());
    for (const auto& [score, ab] : pairs)
      if (partner[ab.first] < 0 && partner[ab.second] < 0) partner[ab.first] = ab.second, partner[ab.second] = ab.first;
  }
  return partner;
}

// A chain's colour: its edges' mass-weighted mean, each channel to 16 levels (0x00, 0x11, ... 0xff).
uint32_t chain_color(const Reconstruction& r, const Polyline& p) {
  double sum[3] = {0, 0, 0}, m = 0;
  for (int e : p.edges) {
    const double w = std::max(r.edges[e].mass, 1e-12);
    for (int k = 0; k < 3; ++k) sum[k] += w * ((r.edge_colors[e] >> (16 - 8 * k)) & 0xff);
    m += w;
  }
  uint32_t c = 0;
  for (int k = 0; k < 3; ++k) c = (c << 8) | static_cast<uint32_t>(17 * std::lround(sum[k] / m / 17));
  return c;
}

// Closed paths start (and end) at the node nearest the jumps to and from them.
void rotate_closed(std::vector<CurvePath>& paths) {
  for (size_t i = 0; i < paths.size(); ++i) {
    CurvePath& p = paths[i];
    if (!p.closed || p.pieces.size() < 2 || paths.size() < 2) continue;
    const bool has_prev = i > 0, has_next = i + 1 < paths.size();
    auto cost = [&](Vec2 v) {
      return (has_prev ? dist(path_end(paths[i - 1]), v) : 0) + (has_next ? dist(v, paths[i + 1].start) : 0);
    };
    size_t best = p.pieces.size() - 1;  // the piece ending at the start
    for (size_t k = 0; k < p.pieces.size(); ++k)
      if (cost(p.pieces[k].end) < cost(p.pieces[best].end)) best = k;
    if (best == p.pieces.size() - 1) continue;
    std::rotate(p.pieces.begin(), p.pieces.begin() + best + 1, p.pieces.end());
    p.start = p.pieces.back().end;
  }
}

} // namespace

Vec2 path_end(const CurvePath& p) { return p.closed || p.pieces.empty() ? p.start : p.pieces.back().end; }

CurvePath reversed(const CurvePath& p) {
  CurvePath q = p;
  q.pieces.clear();
  q.start = path_end(p);
  for (size_t k = p.pieces.size(); k-- > 0;) {
    const CurvePiece& a = p.pieces[k];
    CurvePiece b = a;
    b.c1 = a.c2;
    b.c2 = a.c1;
    b.end = k > 0 ? p.pieces[k - 1].end : p.start;
    b.corner = k > 0 ? p.pieces[k - 1].corner : p.closed && p.pieces.back().corner;
    q.pieces.push_back(b);
  }
  return q;
}

double pen_travel(const std::vector<CurvePath>& paths) {
  double t = 0;
  for (size_t i = 1; i < paths.size(); ++i) t += dist(path_end(paths[i - 1]), paths[i].start);
  return t;
}

PlotPaths plot_paths(const Reconstruction& r, const PlotOptions& o) {
  const std::vector<Polyline> chains = chain_polylines(r);
  const bool curves = o.curves && r.curves.size() == chains.size();
  const size_t m = chains.size();
  std::vector<CurvePath> paths(m);
  std::vector<double> width(m), length(m);
  for (size_t c = 0; c < m; ++c) {
    paths[c] = curves ? r.curves[c] : polyline_path(r, chains[c]);
    width[c] = o.auto_width ? (curves ? r.curves[c].width : polyline_width(r, chains[c])) : o.stroke_width;
    if (!(width[c] > 0)) width[c] = 1.0;
    for (size_t i = 1; i < chains[c].vertices.size(); ++i)
      length[c] += dist(r.vertices[chains[c].vertices[i - 1]], r.vertices[chains[c].vertices[i]]);
  }
  PlotPaths out;
  out.curves = curves;
  std::vector<int> cls;
  out.class_widths = width_classes(width, length, o.auto_width ? o.width_classes : 1, cls);

  // Chains joined into paths: from each free end along its partners, then the cycles left.
  const bool colored = o.colors && r.edge_colors.size() == r.edges.size();
  std::vector<uint32_t> color(m, 0);
  std::vector<int64_t> key(m);
  for (size_t c = 0; c < m; ++c) {
    if (colored) color[c] = chain_color(r, chains[c]);
    key[c] = (static_cast<int64_t>(cls[c]) << 24) | color[c];
  }
  const std::vector<int> partner = o.join ? join_ends(r, chains, key) : std::vector<int>(2 * m, -1);
  std::vector<char> used(m, 0);
  std::vector<CurvePath> joined;
  std::vector<int> joined_class;
  std::vector<uint32_t> joined_color;
  auto walk = [&](size_t c0, int w0) {
    CurvePath path;
    size_t c = c0;
    int w = w0;
    for (;;) {
      used[c] = 1;
      append(path, w == 0 ? paths[c] : reversed(paths[c]));
      const int next = partner[2 * c + (1 - w)];
      if (next < 0) break;
      if (used[next / 2]) {
        path.closed = next == static_cast<int>(2 * c0 + w0);
        break;
      }
      c = next / 2;
      w = next % 2;
    }
    if (chains[c0].closed) path.closed = true;
    path.width = out.class_widths[cls[c0]];
    joined.push_back(std::move(path));
    joined_class.push_back(cls[c0]);
    joined_color.push_back(color[c0]);
  };
  for (size_t c = 0; c < m; ++c)
    for (int w = 0; w < 2 && !used[c]; ++w)
      if (!chains[c].closed && partner[2 * c + w] < 0) walk(c, w);
  for (size_t c = 0; c < m; ++c)
    if (!used[c]) walk(c, 0);

  // Class by class (a pen a width), each in pen order.
  for (size_t k = 0; k < out.class_widths.size(); ++k) {
    std::vector<int> members;
    for (size_t i = 0; i < joined.size(); ++i)
      if (joined_class[i] == static_cast<int>(k)) members.push_back(static_cast<int>(i));
    std::vector<Vec2> starts, ends;
    for (int i : members) starts.push_back(joined[i].start), ends.push_back(path_end(joined[i]));
    detail::PenOrder po;
    if (o.order) po = detail::pen_order(starts, ends);
    else po.order.resize(members.size()), std::iota(po.order.begin(), po.order.end(), 0), po.reversed.assign(members.size(), 0);
    for (int j : po.order) {
      out.paths.push_back(po.reversed[j] ? reversed(joined[members[j]]) : std::move(joined[members[j]]));
      out.width_class.push_back(static_cast<int>(k));
      if (colored) out.colors.push_back(joined_color[members[j]]);
    }
  }
  if (o.order) rotate_closed(out.paths);
  out.travel = pen_travel(out.paths);
  return out;
}

} // namespace otvec
