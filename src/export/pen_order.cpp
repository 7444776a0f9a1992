// Pen order: nearest neighbour, then 2-opt over each end's nearest ends.
#include "export/pen_order.h"

#include "geometry/point_grid.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <utility>

namespace otvec::detail {
namespace {

double dist(Vec2 a, Vec2 b) { return std::hypot(a.x - b.x, a.y - b.y); }

constexpr int kNeighbours = 16;
constexpr int kMaxPasses = 50;

// The grid of all ends (end e is item e / 2's start when even, its end when odd) and each end's
// nearest ends of other items.
struct Ends {
  std::vector<WeightedPoint> at;
  PointGrid grid;
  std::vector<int> near;  // kNeighbours entries an end (-1: none)

  static double cell_for(const std::vector<WeightedPoint>& p) {
    double x0 = 1e300, y0 = 1e300, x1 = -1e300, y1 = -1e300;
    for (const WeightedPoint& q : p) x0 = std::min(x0, q.x), y0 = std::min(y0, q.y), x1 = std::max(x1, q.x), y1 = std::max(y1, q.y);
    const double area = std::max((x1 - x0) * (y1 - y0), 1e-300);
    const double c = std::sqrt(area / std::max<size_t>(p.size(), 1)) * 2;
    return std::max({c, (x1 - x0) / 4096, (y1 - y0) / 4096, 1e-12});
  }
  explicit Ends(std::vector<WeightedPoint> p) : at(std::move(p)), grid(at, cell_for(at)) {
    const int n = static_cast<int>(at.size());
    near.assign(static_cast<size_t>(n) * kNeighbours, -1);
    std::vector<std::pair<double, int>> found;
    for (int e = 0; e < n; ++e) {
      for (double r = grid.cell;; r *= 2) {
        found.clear();
        const Vec2 c{at[e].x, at[e].y};
        grid.around({c.x - r, c.y - r}, {c.x + r, c.y + r}, [&](int f) {
          if (f / 2 != e / 2) found.emplace_back(dist(c, {at[f].x, at[f].y}), f);
        });
        const bool all = r > grid.cell * (grid.nx + grid.ny);
        if (found.size() >= kNeighbours || all) {
          const size_t k = std::min<size_t>(kNeighbours, found.size());
          std::partial_sort(found.begin(), found.begin() + k, found.end());
          // Only ends within the box's inscribed circle are surely the nearest.
          if (all || found[k - 1].first <= r) {
            for (size_t i = 0; i < k; ++i) near[static_cast<size_t>(e) * kNeighbours + i] = found[i].second;
            break;
          }
        }
      }
    }
  }
  Vec2 point(int e) const { return {at[e].x, at[e].y}; }
};

// The nearest-neighbour order: from the end nearest the top left, on to the nearest free end.
void nearest_neighbour(const Ends& ends, PenOrder& out) {
  const int m = static_cast<int>(ends.at.size()), n = m / 2;
  std::vector<char> done(n, 0);
  int e = 0;
  for (int f = 1; f < m; ++f)
    if (ends.at[f].x + ends.at[f].y < ends.at[e].x + ends.at[e].y) e = f;
  for (int placed = 0; placed < n; ++placed) {
    const int item = e / 2;
    done[item] = 1;
    out.order.push_back(item);
    out.reversed[item] = e % 2;  // entered at its end: drawn backwards
    if (placed + 1 == n) break;
    const int leave = e ^ 1;
    const Vec2 c = ends.point(leave);
    int best = -1;
    double best_d = std::numeric_limits<double>::infinity();
    for (int k = 0; k < kNeighbours; ++k) {
      const int f = ends.near[static_cast<size_t>(leave) * kNeighbours + k];
      if (f >= 0 && !done[f / 2] && dist(c, ends.point(f)) < best_d) best_d = dist(c, ends.point(f)), best = f;
    }
    for (double r = ends.grid.cell; best < 0 || best_d > r; r *= 2) {
      ends.grid.around({c.x - r, c.y - r}, {c.x + r, c.y + r}, [&](int f) {
        if (!done[f / 2] && dist(c, ends.point(f)) < best_d) best_d = dist(c, ends.point(f)), best = f;
      });
      if (r > ends.grid.cell * (ends.grid.nx + ends.grid.ny)) break;
    }
    e = best;
  }
}

// 2-opt on the open order: reversing the stretch [l, r] (each item in it turned) replaces the
// jumps end(l-1) -> start(l) and end(r) -> start(r+1) by end(l-1) -> end(r) and start(l) -> start(r+1).
void two_opt(const Ends& ends, PenOrder& po) {
  const int n = static_cast<int>(po.order.size());
  std::vector<int> pos(n);
  for (int i = 0; i < n; ++i) pos[po.order[i]] = i;
  // The end of the item at position i that is drawn first / last.
  auto first = [&](int i) { const int it = po.order[i]; return ends.point(2 * it + (po.reversed[it] ? 1 : 0)); };
  auto last = [&](int i) { const int it = po.order[i]; return ends.point(2 * it + (po.reversed[it] ? 0 : 1)); };
  auto reverse = [&](int l, int r) {
    std::reverse(po.order.begin() + l, po.order.begin() + r + 1);
    for (int i = l; i <= r; ++i) {
      pos[po.order[i]] = i;
      po.reversed[po.order[i]] ^= 1;
    }
  };
  auto gain = [&](int l, int r) {
    double before = 0, after = 0;
    if (l > 0) before += dist(last(l - 1), first(l)), after += dist(last(l - 1), last(r));
    if (r + 1 < n) before += dist(last(r), first(r + 1)), after += dist(first(l), first(r + 1));
    return before - after;
  };
  for (int pass = 0; pass < kMaxPasses; ++pass) {
    bool improved = false;
    for (int e = 0; e < 2 * n; ++e) {
      const int item = e / 2, i = pos[item];
      const bool is_last = (e % 2 == 1) != bool(po.reversed[item]);
      for (int k = 0; k < kNeighbours; ++k) {
        const int f = ends.near[static_cast<size_t>(e) * kNeighbours + k];
        if (f < 0) break;
        const int j = pos[f / 2];
        const bool f_last = (f % 2 == 1) != bool(po.reversed[f / 2]);
        // Two last ends a jump apart: reverse what lies after the earlier up to the later.
        if (is_last && f_last) {
          const int l = std::min(i, j) + 1, r = std::max(i, j);
          if (gain(l, r) > 1e-9) { reverse(l, r); improved = true; break; }
        }
        // Two first ends: reverse from the earlier up to just before the later.
        if (!is_last && !f_last) {
          const int l = std::min(i, j), r = std::max(i, j) - 1;
          if (gain(l, r) > 1e-9) { reverse(l, r); improved = true; break; }
        }
      }
    }
    // Turning the first or the last item alone (an open order's free ends).
    if (n > 0 && gain(0, 0) > 1e-9) reverse(0, 0), improved = true;
    if (n > 1 && gain(n - 1, n - 1) > 1e-9) reverse(n - 1, n - 1), improved = true;
    // Or-opt: an item taken out and put, either way round, between two items one of which has
    // an end near one of its own.
    for (int item = 0; item < n && n > 2; ++item) {
      const int p = pos[item];
      const Vec2 s = first(p), t = last(p);
      const double out = (p > 0 ? dist(last(p - 1), s) : 0) + (p + 1 < n ? dist(t, first(p + 1)) : 0) -
                         (p > 0 && p + 1 < n ? dist(last(p - 1), first(p + 1)) : 0);
      double best = 1e-9;
      int best_q = -2;  // the gap (q, q + 1) it goes into; -1: before the first
      bool best_turn = false;
      for (int side = 0; side < 2; ++side)
        for (int k = 0; k < kNeighbours; ++k) {
          const int f = ends.near[static_cast<size_t>(2 * item + side) * kNeighbours + k];
          if (f < 0) break;
          const int j = pos[f / 2];
          for (int q : {j - 1, j}) {
            if (q == p || q + 1 == p) continue;  // the gaps beside it: where it is already
            const bool has_a = q >= 0, has_b = q + 1 < n;
            const Vec2 a = has_a ? last(q) : Vec2{}, b = has_b ? first(q + 1) : Vec2{};
            for (bool turn : {false, true}) {
              const Vec2 enter = turn ? t : s, leave = turn ? s : t;
              const double cost = (has_a ? dist(a, enter) : 0) + (has_b ? dist(leave, b) : 0) - (has_a && has_b ? dist(a, b) : 0);
              if (out - cost > best) best = out - cost, best_q = q, best_turn = turn;
            }
          }
        }
      if (best_q < -1) continue;
      po.order.erase(po.order.begin() + p);
      const int at = best_q < p ? best_q + 1 : best_q;  // its index once taken out
      po.order.insert(po.order.begin() + at, item);
      if (best_turn) po.reversed[item] ^= 1;
      for (int i = std::min(p, at); i <= std::max(p, at); ++i) pos[po.order[i]] = i;
      improved = true;
    }
    if (!improved) break;
  }
}

} // namespace

PenOrder pen_order(const std::vector<Vec2>& starts, const std::vector<Vec2>& ends_in) {
  const size_t n = starts.size();
  PenOrder po;
  po.reversed.assign(n, 0);
  if (n == 0) return po;
  std::vector<WeightedPoint> at(2 * n);
  for (size_t i = 0; i < n; ++i) {
    at[2 * i] = {starts[i].x, starts[i].y, 1};
    at[2 * i + 1] = {ends_in[i].x, ends_in[i].y, 1};
  }
  const Ends ends(std::move(at));
  nearest_neighbour(ends, po);
  two_opt(ends, po);
  return po;
}

} // namespace otvec::detail
