// Transport cost of points onto plain polylines and dots, with no triangulation: a uniform grid
// finds each point's nearest segment or dot, then the closed-form costs of transport_cost.h price
// each segment's plan, as the engine does for its edges (Sec. 2.4).
//
// A drawing has no ghost edges. In a triangulation the points around a segment's ends (beyond
// them, or just inside) are often nearer a ghost edge of the end vertex, and so go to that
// vertex; here they would all land on the segment, and a little extra mass at one end shifts the
// whole tangential plan of the segment (every bin moves). So each segment's plan also chooses
// how many of its points, taken from either end, go to that end's vertex instead: greedily,
// one point at a time while the cost falls.
#include "otvec/drawing_cost.h"

#include <algorithm>
#include <cmath>
#include <limits>

namespace otvec {
namespace {

struct Site {
  Vec2 a, b;  // a segment, or a dot when a == b
  bool dot = false;
};

double squared_distance(const Site& s, Vec2 p) {
  const double ux = s.b.x - s.a.x, uy = s.b.y - s.a.y, wx = p.x - s.a.x, wy = p.y - s.a.y;
  const double len2 = ux * ux + uy * uy;
  const double t = len2 > 0 ? std::clamp((wx * ux + wy * uy) / len2, 0.0, 1.0) : 0;
  const double dx = wx - t * ux, dy = wy - t * uy;
  return dx * dx + dy * dy;
}

// Buckets of the sites passing through each cell of a uniform grid.
class SiteGrid {
public:
  SiteGrid(const std::vector<Site>& sites, std::span<const WeightedPoint> points) : sites_(sites) {
    double x0 = std::numeric_limits<double>::infinity(), y0 = x0, x1 = -x0, y1 = -x0;
    auto grow = [&](Vec2 p) { x0 = std::min(x0, p.x); y0 = std::min(y0, p.y); x1 = std::max(x1, p.x); y1 = std::max(y1, p.y); };
    for (const auto& s : sites) { grow(s.a); grow(s.b); }
    for (const auto& p : points) grow({p.x, p.y});
    const double span = std::max({x1 - x0, y1 - y0, 1e-12});
    // About one site per cell, at most 2048 cells a side.
    h_ = std::max(span / 2048, span / std::sqrt(std::max<double>(1, sites.size())));
    x0_ = x0, y0_ = y0;
    nx_ = static_cast<int>(std::ceil((x1 - x0) / h_)) + 1;
    ny_ = static_cast<int>(std::ceil((y1 - y0) / h_)) + 1;
    start_.assign(static_cast<size_t>(nx_) * ny_ + 1, 0);
    // Two passes over the cells near each site: count, then fill.
    std::vector<uint32_t> fill;
    for (int pass = 0; pass < 2; ++pass) {
      if (pass == 1) {
        for (size_t i = 1; i < start_.size(); ++i) start_[i] += start_[i - 1];
        items_.resize(start_.back());
        fill.assign(start_.begin(), start_.end() - 1);
      }
      for (uint32_t k = 0; k < sites.size(); ++k) {
        const Site& s = sites[k];
        const int cx0 = cell_x(std::min(s.a.x, s.b.x)), cx1 = cell_x(std::max(s.a.x, s.b.x));
        const int cy0 = cell_y(std::min(s.a.y, s.b.y)), cy1 = cell_y(std::max(s.a.y, s.b.y));
        for (int cy = cy0; cy <= cy1; ++cy)
          for (int cx = cx0; cx <= cx1; ++cx) {
            const Vec2 c{x0_ + (cx + 0.5) * h_, y0_ + (cy + 0.5) * h_};
            if (squared_distance(s, c) > 0.5 * h_ * h_ * 1.0001) continue;  // misses the cell's circumcircle
            const size_t cell = static_cast<size_t>(cy) * nx_ + cx;
            if (pass == 0) ++start_[cell + 1];
            else items_[fill[cell]++] = k;
          }
      }
    }
  }

  // The nearest site to p: its index and squared distance.
  std::pair<uint32_t, double> nearest(Vec2 p) const {
    const int px = cell_x(p.x), py = cell_y(p.y);
    uint32_t best = 0;
    double best_d2 = std::numeric_limits<double>::infinity();
    for (int r = 0; r <= std::max(nx_, ny_); ++r) {
      // A site first met in ring r passes through a cell r cells away: at least (r - 1) h from p.
      if (r > 0 && std::isfinite(best_d2) && (r - 1) * h_ * (r - 1) * h_ >= best_d2) break;
      for (int cy = py - r; cy <= py + r; ++cy) {
        if (cy < 0 || cy >= ny_) continue;
        const bool full_row = cy == py - r || cy == py + r;
        for (int cx = px - r; cx <= px + r; cx += full_row ? 1 : 2 * r) {
          if (cx < 0 || cx >= nx_) continue;
          const size_t cell = static_cast<size_t>(cy) * nx_ + cx;
          for (uint32_t i = start_[cell]; i < start_[cell + 1]; ++i) {
            const double d2 = squared_distance(sites_[items_[i]], p);
            if (d2 < best_d2 || (d2 == best_d2 && items_[i] < best)) best_d2 = d2, best = items_[i];
          }
        }
      }
    }
    return {best, best_d2};
  }

private:
  int cell_x(double x) const { return std::clamp(static_cast<int>(std::floor((x - x0_) / h_)), 0, nx_ - 1); }
  int cell_y(double y) const { return std::clamp(static_cast<int>(std::floor((y - y0_) / h_)), 0, ny_ - 1); }

  const std::vector<Site>& sites_;
  double h_ = 1, x0_ = 0, y0_ = 0;
  int nx_ = 1, ny_ = 1;
  std::vector<uint32_t> start_;  // cell -> its first item
  std::vector<uint32_t> items_;  // site indices, by cell
};

double squared(double x) { return x * x; }

// The plan of one segment's points (sorted along it): the first `lo` go to a, the points from
// `hi` on go to b, the rest stay on the segment when that is cheaper than their endpoints.
struct SegmentPlan {
  double normal = 0, tangential = 0;
  bool solid = false;
};

class SegmentPlanner {
public:
  SegmentPlan plan(const Site& s, std::vector<WeightedPoint>& pts) {
    const double ux = s.b.x - s.a.x, uy = s.b.y - s.a.y;
    const double len = std::hypot(ux, uy);
    std::sort(pts.begin(), pts.end(), [&](const WeightedPoint& p, const WeightedPoint& q) {
      return (p.x - q.x) * ux + (p.y - q.y) * uy < 0;
    });
    const size_t n = pts.size();
    to_a_.resize(n + 1);
    to_b_.resize(n + 1);
    to_a_[0] = to_b_[n] = 0;
    double endpoint = 0;
    for (size_t i = 0; i < n; ++i) {
      const double da = squared(pts[i].x - s.a.x) + squared(pts[i].y - s.a.y);
      const double db = squared(pts[i].x - s.b.x) + squared(pts[i].y - s.b.y);
      to_a_[i + 1] = to_a_[i] + pts[i].mass * da;
      endpoint += pts[i].mass * std::min(da, db);
    }
    for (size_t i = n; i-- > 0;)
      to_b_[i] = to_b_[i + 1] + pts[i].mass * (squared(pts[i].x - s.b.x) + squared(pts[i].y - s.b.y));
    auto evaluate = [&](size_t lo, size_t hi) {
      samples_.clear();
      for (size_t i = lo; i < hi; ++i) samples_.push_back(project_onto_edge(s.a, s.b, pts[i]));
      scratch_.resize(samples_.size());
      const EdgeCost c = edge_cost(samples_, len, {0, 0}, scratch_);
      return std::pair{c, to_a_[lo] + to_b_[hi] + c.total()};
    };
    // Points peel off either end to its endpoint while that lowers the cost: in steps of
    // `step` points, halved when neither end gains, down to one point. Each evaluation is
    // O(n), and there are O(kSteps log n) of them, not O(n) (one point a step was quadratic:
    // 43 s for a segment in a corner of a 1500 x 489 page).
    constexpr size_t kSteps = 64;
    size_t lo = 0, hi = n;
    auto [best_edge, best] = evaluate(lo, hi);
    for (size_t step = std::max<size_t>(1, n / kSteps);; step /= 2) {
      while (hi - lo > step) {
        auto [ca, ta] = evaluate(lo + step, hi);
        auto [cb, tb] = evaluate(lo, hi - step);
        if (std::min(ta, tb) >= best) break;
        if (ta <= tb) { lo += step; best = ta; best_edge = ca; }
        else { hi -= step; best = tb; best_edge = cb; }
      }
      if (step == 1) break;
    }
    SegmentPlan out;
    if (endpoint <= best) {
      out.normal = endpoint;
      return out;
    }
    out.solid = true;
    out.normal = to_a_[lo] + to_b_[hi] + best_edge.normal;
    out.tangential = best_edge.tangential;
    return out;
  }

private:
  std::vector<double> to_a_, to_b_;
  std::vector<EdgeSample> samples_;
  std::vector<Atom1d> scratch_;
};

} // namespace

DrawingCost drawing_transport_cost(std::span<const WeightedPoint> points,
                                   const std::vector<std::vector<Vec2>>& polylines,
                                   const std::vector<Vec2>& dots) {
  std::vector<Site> sites;
  for (const auto& line : polylines)
    for (size_t i = 1; i < line.size(); ++i) {
      const Vec2 a = line[i - 1], b = line[i];
      if (a.x == b.x && a.y == b.y) continue;
      sites.push_back({a, b, false});
    }
  DrawingCost out;
  out.segments = sites.size();
  for (Vec2 d : dots) sites.push_back({d, d, true});
  if (sites.empty() || points.empty()) return out;

  // Step 1: each point to its nearest site, the points grouped by site.
  const SiteGrid grid(sites, points);
  std::vector<uint32_t> owner(points.size());
  std::vector<uint32_t> start(sites.size() + 1, 0);
  for (size_t i = 0; i < points.size(); ++i) {
    owner[i] = grid.nearest({points[i].x, points[i].y}).first;
    ++start[owner[i] + 1];
  }
  for (size_t k = 1; k < start.size(); ++k) start[k] += start[k - 1];
  std::vector<uint32_t> order(points.size());
  {
    std::vector<uint32_t> fill(start.begin(), start.end() - 1);
    for (uint32_t i = 0; i < points.size(); ++i) order[fill[owner[i]]++] = i;
  }

  // Step 2: each site's plan.
  double normal = 0, tangential = 0;
  SegmentPlanner planner;
  std::vector<WeightedPoint> group;
  for (size_t k = 0; k < sites.size(); ++k) {
    if (start[k] == start[k + 1]) continue;
    group.clear();
    for (uint32_t i = start[k]; i < start[k + 1]; ++i) group.push_back(points[order[i]]);
    if (sites[k].dot) {
      normal += vertex_cost(group, sites[k].a);
      continue;
    }
    const SegmentPlan plan = planner.plan(sites[k], group);
    normal += plan.normal;
    tangential += plan.tangential;
    out.solid_segments += plan.solid;
  }
  out.normal_cost = std::sqrt(normal);
  out.tangential_cost = std::sqrt(tangential);
  out.cost = std::sqrt(normal + tangential);
  return out;
}

} // namespace otvec
