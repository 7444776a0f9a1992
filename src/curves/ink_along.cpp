// The ink along each polyline (see ink_along.h).
#include "curves/ink_along.h"

#include "geometry/point_grid.h"

#include <algorithm>
#include <cmath>
#include <numeric>

namespace otvec::detail {
namespace {

// A point belongs to an edge within this many of its stroke widths (half a width is the ink's
// edge; contracted ink lies on the ridge), and never less than kMinReach input units.
constexpr double kReachPerWidth = 0.75, kMinReach = 1.5;
// Samples average the ink over this much arc length, input units, and across the stroke over
// this many of its widths (at least kMinCore input units) either side of its ridge.
constexpr double kBin = 5.0;
constexpr double kCorePerWidth = 0.25, kMinCore = 1.0;
// The ridge is found in this many mean-shift steps from the edge.
constexpr int kShiftRounds = 4;
// Edges are looked at in chunks of at most this length (a chunk's box holds few points).
constexpr double kChunk = 8;

} // namespace

std::vector<InkAlong> ink_along(const Reconstruction& r, const std::vector<Polyline>& polylines,
                                std::span<const WeightedPoint> ink) {
  std::vector<InkAlong> out(polylines.size());
  if (ink.empty() || polylines.empty()) return out;
  const PointGrid grid(ink, 4.0);
  // For each ink point: its nearest edge so far, as (polyline, arc length, distance).
  std::vector<float> best(ink.size(), std::numeric_limits<float>::infinity());
  std::vector<int> owner(ink.size(), -1);
  std::vector<double> along(ink.size(), 0.0);
  // Its signed distance from that edge, and the edge's stroke width.
  std::vector<float> offset(ink.size(), 0.0f), wide(ink.size(), 0.0f);
  for (size_t pi = 0; pi < polylines.size(); ++pi) {
    const Polyline& pl = polylines[pi];
    const size_t ne = pl.edges.size();
    double s0 = 0;
    for (size_t k = 0; k < ne; ++k) {
      const ResultEdge& e = r.edges[static_cast<size_t>(pl.edges[k])];
      const Vec2 a = r.vertices[static_cast<size_t>(pl.vertices[k])];
      const Vec2 b = r.vertices[static_cast<size_t>(pl.vertices[(k + 1) % pl.vertices.size()])];
      const double dx = b.x - a.x, dy = b.y - a.y, len = std::hypot(dx, dy);
      const double reach = std::max(kMinReach, kReachPerWidth * e.width);
      const bool open_start = !pl.closed && k == 0, open_end = !pl.closed && k + 1 == ne;
      const int chunks = std::max(1, static_cast<int>(std::ceil(len / kChunk)));
      for (int c = 0; c < chunks; ++c) {
        const double t0 = static_cast<double>(c) / chunks, t1 = static_cast<double>(c + 1) / chunks;
        const Vec2 p0{a.x + t0 * dx, a.y + t0 * dy}, p1{a.x + t1 * dx, a.y + t1 * dy};
        grid.around({std::min(p0.x, p1.x) - reach, std::min(p0.y, p1.y) - reach},
                    {std::max(p0.x, p1.x) + reach, std::max(p0.y, p1.y) + reach}, [&](int i) {
                      const WeightedPoint& q = ink[static_cast<size_t>(i)];
                      double t = len > 0 ? ((q.x - a.x) * dx + (q.y - a.y) * dy) / (len * len) : 0;
                      // Past the edge: the nearest point is its end (the first or last chunk's);
                      // past an open end, the point is the end's blob, no stroke's.
                      bool past_start = false, past_end = false;
                      if (t < t0) {
                        if (c > 0) return;
                        t = 0, past_start = true;
                      }
                      if (t > t1) {
                        if (c + 1 < chunks) return;
                        t = 1, past_end = true;
                      }
                      const double d = std::hypot(q.x - a.x - t * dx, q.y - a.y - t * dy);
                      if (d > reach || d >= best[static_cast<size_t>(i)]) return;
                      best[static_cast<size_t>(i)] = static_cast<float>(d);
                      owner[static_cast<size_t>(i)] =
                          (open_start && past_start) || (open_end && past_end) ? -1 : static_cast<int>(pi);
                      along[static_cast<size_t>(i)] = s0 + t * len;
                      const double side = len > 0 ? ((q.y - a.y) * dx - (q.x - a.x) * dy) / len : 0;
                      offset[static_cast<size_t>(i)] = static_cast<float>(side < 0 ? -d : d);
                      wide[static_cast<size_t>(i)] = static_cast<float>(e.width);
                    });
      }
      s0 += len;
    }
  }
  // Average each polyline's points over stretches of kBin: those across the stroke within the
  // core of the ridge nearest the edge, so that a second stroke beside it or a speck within reach
  // does not pull the sample off its own ridge.
  std::vector<std::vector<size_t>> members(polylines.size());
  for (size_t i = 0; i < ink.size(); ++i)
    if (owner[i] >= 0) members[static_cast<size_t>(owner[i])].push_back(i);
  std::vector<size_t> bin_points;
  for (size_t pi = 0; pi < polylines.size(); ++pi) {
    std::vector<size_t>& m = members[pi];
    std::sort(m.begin(), m.end(), [&](size_t x, size_t y) { return along[x] < along[y]; });
    for (size_t i = 0; i < m.size();) {
      const double bin = std::floor(along[m[i]] / kBin);
      size_t j = i;
      double total = 0, width = 0;
      for (; j < m.size() && std::floor(along[m[j]] / kBin) == bin; ++j) total += ink[m[j]].mass, width = std::max<double>(width, wide[m[j]]);
      bin_points.assign(m.begin() + static_cast<long>(i), m.begin() + static_cast<long>(j));
      // The ridge nearest the edge: from the edge, the mean offset of the points within the core
      // of the last (a mean shift), or the median offset when none is near the edge.
      const double core = std::max(kMinCore, kCorePerWidth * width);
      auto core_mean = [&](double centre, double& mean) {
        double w = 0, sum = 0;
        for (size_t k : bin_points)
          if (std::abs(offset[k] - centre) <= core) w += ink[k].mass, sum += ink[k].mass * offset[k];
        if (w > 0) mean = sum / w;
        return w > 0;
      };
      double centre = 0;
      if (core_mean(0, centre)) {
        for (int round = 1; round < kShiftRounds; ++round) core_mean(centre, centre);
      } else {
        std::sort(bin_points.begin(), bin_points.end(), [&](size_t x, size_t y) { return offset[x] < offset[y]; });
        double below = 0;
        for (size_t k : bin_points) {
          below += ink[k].mass;
          centre = offset[k];
          if (below >= 0.5 * total) break;
        }
      }
      double w = 0, sx = 0, sy = 0, ss = 0;
      for (size_t k : bin_points) {
        if (std::abs(offset[k] - centre) > core) continue;
        const WeightedPoint& q = ink[k];
        w += q.mass;
        sx += q.mass * q.x;
        sy += q.mass * q.y;
        ss += q.mass * along[k];
      }
      if (w > 0) {
        out[pi].s.push_back(ss / w);
        out[pi].p.push_back({sx / w, sy / w});
      }
      i = j;
    }
  }
  return out;
}

} // namespace otvec::detail
