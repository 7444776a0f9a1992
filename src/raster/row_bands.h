#pragma once
// Per-row passes over an image on OpenCV's threads, split the same way whatever the thread count.
#include <opencv2/core.hpp>

#include <algorithm>
#include <cstdint>

namespace otvec::detail {

// The bands of rows the per-pixel passes split an image into.
inline int band_count(int rows) { return std::min(rows, 64); }

// Calls fn(b, y0, y1) on every band b of the rows [0, rows) (rows y0 to y1 - 1), on OpenCV's
// threads: for passes whose rows are independent (each writes its own rows, or its own band's
// share), so that the result is the same for any split.
template <class Fn>
void for_row_bands(int rows, Fn&& fn) {
  const int bands = band_count(rows);
  cv::parallel_for_(cv::Range(0, bands), [&](const cv::Range& r) {
    for (int b = r.start; b < r.end; ++b)
      fn(b, static_cast<int>(int64_t{b} * rows / bands), static_cast<int>(int64_t{b + 1} * rows / bands));
  });
}

} // namespace otvec::detail
