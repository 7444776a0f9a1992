// The scales of a point set (see point_scale.h): nearest neighbours among the chosen points,
// found on a uniform grid, the search box doubling until it holds enough of them within its inner
// circle; the spread of a neighbourhood from its covariance's eigenvalues.
#include "pipeline/point_scale.h"

#include "geometry/point_grid.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <vector>

namespace otvec::detail {
namespace {

// The spacing: the distance to this nearest neighbour.
constexpr size_t kSpacingNeighbour = 8;
// The neighbourhoods looked at for the scatter, and the share of them measured (every n-th).
constexpr std::array<size_t, 4> kScatterNeighbours{8, 16, 32, 64};
constexpr size_t kScatterEvery = 4;
// A neighbourhood lies along a line when its spread across is under this share of its spread along.
constexpr double kLineLike = 0.2;

double median(std::vector<double>& v) {
  if (v.empty()) return 0;
  std::nth_element(v.begin(), v.begin() + static_cast<long>(v.size() / 2), v.end());
  return v[v.size() / 2];
}

} // namespace

PointScale point_scale(std::span<const WeightedPoint> all, size_t samples) {
  std::vector<WeightedPoint> points;
  const size_t m = std::min(samples, all.size());
  points.reserve(m);
  for (size_t s = 0; s < m; ++s) points.push_back(all[s * all.size() / m]);
  const size_t n = points.size();
  PointScale out;
  if (n < 2) return out;
  double x0 = 1e300, y0 = 1e300, x1 = -1e300, y1 = -1e300;
  for (const WeightedPoint& p : points) x0 = std::min(x0, p.x), x1 = std::max(x1, p.x), y0 = std::min(y0, p.y), y1 = std::max(y1, p.y);
  const double extent = std::max(x1 - x0, y1 - y0);
  if (!(extent > 0)) return out;
  // About sqrt(n) cells a side: a cell holds a few points of a filled area and sqrt(n) of a
  // single line.
  const double cell = extent / std::max(1.0, std::sqrt(static_cast<double>(n)));
  const PointGrid grid(points, cell);
  const size_t most = std::min(kScatterNeighbours.back(), n - 1);
  std::vector<double> kth;
  std::vector<std::vector<double>> across(kScatterNeighbours.size()), ratio(kScatterNeighbours.size());
  std::vector<std::pair<double, int>> d;
  for (size_t i = 0; i < n; ++i) {
    const Vec2 p{points[i].x, points[i].y};
    const bool scatter = i % kScatterEvery == 0;
    const size_t want = scatter ? most : std::min(kSpacingNeighbour, n - 1);
    for (double r = cell;; r *= 2) {
      d.clear();
      grid.around({p.x - r, p.y - r}, {p.x + r, p.y + r}, [&](int j) {
        if (static_cast<size_t>(j) != i) d.push_back({std::hypot(points[j].x - p.x, points[j].y - p.y), j});
      });
      // Within the box, only those within r are surely the nearest.
      const size_t inside = static_cast<size_t>(std::count_if(d.begin(), d.end(), [r](const auto& x) { return x.first <= r; }));
      if (inside >= want || r > 2 * extent) break;
    }
    const size_t have = std::min(want, d.size());
    std::partial_sort(d.begin(), d.begin() + static_cast<long>(have), d.end());
    kth.push_back(d[std::min(kSpacingNeighbour, have) - 1].first);
    if (!scatter) continue;
    for (size_t s = 0; s < kScatterNeighbours.size() && kScatterNeighbours[s] <= have; ++s) {
      // The covariance of the point and its nearest k.
      const size_t k = kScatterNeighbours[s];
      double mx = p.x, my = p.y;
      for (size_t q = 0; q < k; ++q) mx += points[static_cast<size_t>(d[q].second)].x, my += points[static_cast<size_t>(d[q].second)].y;
      mx /= static_cast<double>(k + 1), my /= static_cast<double>(k + 1);
      double sxx = (p.x - mx) * (p.x - mx), sxy = (p.x - mx) * (p.y - my), syy = (p.y - my) * (p.y - my);
      for (size_t q = 0; q < k; ++q) {
        const WeightedPoint& o = points[static_cast<size_t>(d[q].second)];
        sxx += (o.x - mx) * (o.x - mx), sxy += (o.x - mx) * (o.y - my), syy += (o.y - my) * (o.y - my);
      }
      sxx /= static_cast<double>(k + 1), sxy /= static_cast<double>(k + 1), syy /= static_cast<double>(k + 1);
      const double mean = 0.5 * (sxx + syy), half = std::sqrt(0.25 * (sxx - syy) * (sxx - syy) + sxy * sxy);
      const double lo = std::max(0.0, mean - half), hi = mean + half;
      across[s].push_back(std::sqrt(lo));
      ratio[s].push_back(hi > 0 ? std::sqrt(lo / hi) : 1.0);
    }
  }
  out.spacing = median(kth);
  for (size_t s = 0; s < kScatterNeighbours.size(); ++s)
    if (!ratio[s].empty() && median(ratio[s]) < kLineLike) {
      out.noise = median(across[s]);
      break;
    }
  return out;
}

} // namespace otvec::detail
