#pragma once
// Points on a uniform grid, for the points near a place (the clean-up's and the curve stage's).
#include "otvec/geometry.h"

#include <algorithm>
#include <cstdint>
#include <span>
#include <vector>

namespace otvec::detail {

// Each cell's points in increasing order, the cells side by side in one array (a counting sort
// by cell).
struct PointGrid {
  double cell, x0, y0;
  int nx, ny;
  std::vector<uint32_t> start;  // cell c's points: index_of[start[c], start[c + 1])
  std::vector<int> index_of;
  PointGrid(std::span<const WeightedPoint> pts, double c) : cell(c) {
    double x1 = -1e300, y1 = -1e300;
    x0 = y0 = 1e300;
    for (const WeightedPoint& p : pts) { x0 = std::min(x0, p.x); y0 = std::min(y0, p.y); x1 = std::max(x1, p.x); y1 = std::max(y1, p.y); }
    if (pts.empty()) x0 = y0 = x1 = y1 = 0;
    nx = static_cast<int>((x1 - x0) / cell) + 1;
    ny = static_cast<int>((y1 - y0) / cell) + 1;
    start.assign(static_cast<size_t>(nx) * ny + 1, 0);
    std::vector<uint32_t> at(pts.size());
    for (size_t i = 0; i < pts.size(); ++i) ++start[(at[i] = static_cast<uint32_t>(index(pts[i].x, pts[i].y))) + 1];
    for (size_t k = 1; k < start.size(); ++k) start[k] += start[k - 1];
    index_of.resize(pts.size());
    std::vector<uint32_t> fill(start.begin(), start.end() - 1);
    for (size_t i = 0; i < pts.size(); ++i) index_of[fill[at[i]]++] = static_cast<int>(i);
  }
  size_t index(double x, double y) const {
    const int i = std::clamp(static_cast<int>((x - x0) / cell), 0, nx - 1), j = std::clamp(static_cast<int>((y - y0) / cell), 0, ny - 1);
    return static_cast<size_t>(j) * nx + i;
  }
  template <class F> void around(Vec2 lo, Vec2 hi, F&& f) const {
    const int i0 = std::clamp(static_cast<int>((lo.x - x0) / cell), 0, nx - 1), i1 = std::clamp(static_cast<int>((hi.x - x0) / cell), 0, nx - 1);
    const int j0 = std::clamp(static_cast<int>((lo.y - y0) / cell), 0, ny - 1), j1 = std::clamp(static_cast<int>((hi.y - y0) / cell), 0, ny - 1);
    for (int j = j0; j <= j1; ++j)
      for (int i = i0; i <= i1; ++i) {
        const size_t c = static_cast<size_t>(j) * nx + i;
        for (uint32_t k = start[c]; k < start[c + 1]; ++k) f(index_of[k]);
      }
  }
};

} // namespace otvec::detail
