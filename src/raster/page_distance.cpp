// Borgefors' 5 x 5 chamfer transform as OpenCV computes it (Debian's 4.6, distransform.cpp;
// test Raster.PageDistanceIsOpenCVsDistanceTransform compares the floats): distances in fixed
// point (16 fractional bits) with the weights 1, 1.4 and 2.1969 rounded, a forward raster scan
// over the upper half of the mask (far pixels kept at INT_MAX / 4), a backward one over the
// lower half, then floats. The integers live in the result's own memory, and each scan keeps
// the rows it reads in a ring of three: a 12-megapixel page needs 48 MB less than with OpenCV's
// whole-image buffer beside the result, and memory new to this machine's virtualized kernel
// costs more to touch than the transform itself.
#include "raster/page_distance.h"

#include <climits>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <vector>

namespace otvec::detail {

cv::Mat page_distance(const cv::Mat& mask) {
  CV_Assert(mask.type() == CV_8UC1);
  constexpr int kShift = 16;
  constexpr int kFar = INT_MAX >> 2;  // outside the image
  const int hv = static_cast<int>(std::lrint(1.0f * (1 << kShift)));
  const int diag = static_cast<int>(std::lrint(1.4f * (1 << kShift)));
  const int knight = static_cast<int>(std::lrint(2.1969f * (1 << kShift)));
  const float scale = 1.f / (1 << kShift);
  const int rows = mask.rows, cols = mask.cols;
  cv::Mat out(rows, cols, CV_32F);
  if (rows == 0 || cols == 0) return out;
  static_assert(sizeof(int) == sizeof(float), "the integers take the floats' place");
  auto row = [&](int y) { return reinterpret_cast<int*>(out.ptr<float>(y)); };
  // A row of integers with two far pixels on either side.
  const int width = cols + 4;
  std::vector<int> far(width, kFar);
  // Forward: each ink pixel the least of its upper neighbours' distances plus their weights. The
  // rows are read from a padded copy of the two rows before.
  std::vector<int> pad(3 * static_cast<size_t>(width), kFar);
  auto padded = [&](int y) -> int* { return &pad[static_cast<size_t>(((y % 3) + 3) % 3) * width + 2]; };
  for (int y = 0; y < rows; ++y) {
    const uint8_t* s = mask.ptr<uint8_t>(y);
    int* t = padded(y);
    const int* u1 = y >= 1 ? padded(y - 1) : far.data() + 2;
    const int* u2 = y >= 2 ? padded(y - 2) : far.data() + 2;
    for (int x = 0; x < cols; ++x) {
      if (!s[x]) {
        t[x] = 0;
        continue;
      }
      int d = u2[x - 1] + knight;
      d = std::min(d, u2[x + 1] + knight);
      d = std::min(d, u1[x - 2] + knight);
      d = std::min(d, u1[x - 1] + diag);
      d = std::min(d, u1[x] + hv);
      d = std::min(d, u1[x + 1] + diag);
      d = std::min(d, u1[x + 2] + knight);
      d = std::min(d, t[x - 1] + hv);
      t[x] = std::min(d, kFar);  // no page in reach yet: far, however far
    }
    std::memcpy(row(y), t, sizeof(int) * cols);
  }
  // Backward: each pixel farther than one step also looks at its lower neighbours. The finished
  // integers of the two rows below stay in the ring until the row above them is done.
  std::fill(pad.begin(), pad.end(), kFar);
  for (int y = rows - 1; y >= 0; --y) {
    int* t = padded(y);
    std::memcpy(t, row(y), sizeof(int) * cols);
    const int* l1 = y + 1 < rows ? padded(y + 1) : far.data() + 2;
    const int* l2 = y + 2 < rows ? padded(y + 2) : far.data() + 2;
    for (int x = cols - 1; x >= 0; --x) {
      int d = t[x];
      if (d <= hv) continue;
      d = std::min(d, l2[x + 1] + knight);
      d = std::min(d, l2[x - 1] + knight);
      d = std::min(d, l1[x + 2] + knight);
      d = std::min(d, l1[x + 1] + diag);
      d = std::min(d, l1[x] + hv);
      d = std::min(d, l1[x - 1] + diag);
      d = std::min(d, l1[x - 2] + knight);
      d = std::min(d, t[x + 1] + hv);
      t[x] = d;
    }
    float* f = out.ptr<float>(y);
    for (int x = 0; x < cols; ++x) f[x] = static_cast<float>(t[x] * scale);
  }
  return out;
}

} // namespace otvec::detail
