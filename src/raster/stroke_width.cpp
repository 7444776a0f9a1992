// The ink's width and its centerline (see stroke_width.h).
#include "raster/stroke_width.h"

#include "memory/huge_pages.h"
#include "raster/row_bands.h"

#include <opencv2/imgproc.hpp>

#include <algorithm>
#include <array>
#include <cmath>
#include <limits>

namespace otvec::detail {
namespace {

// Background blobs of at most this many pixels, at least this deep in the ink, are pinholes.
constexpr int kPinhole = 4;
constexpr float kPinholeDepth = 2.0f;
// A ridge pixel whose distance to the background is below this fraction of the largest distance
// around it is a medial branch into a corner, not a stroke's axis.
constexpr float kBranchRatio = 0.6f;

// Bilinear sample of a CV_32F image at (x, y) in pixel-centre coordinates (0 outside).
float bilinear(const cv::Mat& m, float x, float y) {
  int x0 = static_cast<int>(x), y0 = static_cast<int>(y);  // floor, without a call
  x0 -= x0 > x;
  y0 -= y0 > y;
  const float fx = x - x0, fy = y - y0;
  if (x0 >= 0 && y0 >= 0 && x0 + 1 < m.cols && y0 + 1 < m.rows) {
    const float* r0 = m.ptr<float>(y0) + x0;
    const float* r1 = m.ptr<float>(y0 + 1) + x0;
    return (1 - fy) * ((1 - fx) * r0[0] + fx * r0[1]) + fy * ((1 - fx) * r1[0] + fx * r1[1]);
  }
  auto at = [&](int yy, int xx) { return (xx < 0 || yy < 0 || xx >= m.cols || yy >= m.rows) ? 0.f : m.at<float>(yy, xx); };
  return (1 - fy) * ((1 - fx) * at(y0, x0) + fx * at(y0, x0 + 1)) + fy * ((1 - fx) * at(y0 + 1, x0) + fx * at(y0 + 1, x0 + 1));
}

} // namespace

// The local stroke width at every kept pixel, and optionally the pixel's mass moved onto the
// stroke's medial ridge ("ink has width": the engine then sees the centerline's measure).
//
// D (`dist`) is the distance transform of the kept ink. Ridge pixels are local maxima of D across the
// stroke (along the gradient of D). Each ink pixel p has a nearest ridge pixel s; the stroke there
// is 2 D(s) - 1 pixels wide (distances run between pixel centres), and p lies D(s) - D(p) from the
// ridge along the gradient of D, which is where contraction moves it (keeping its sub-pixel
// position across the stroke). Points are in row-major order of the kept pixels.
// Fills pinholes in the ink mask: background blobs of at most kPinhole pixels lying at least
// kPinholeDepth pixels deep in the ink (a speck of paper or salt noise inside a stroke, a sliver
// between two strands of a sketched one), so that the distance to the page, and so the stroke's
// width and centreline, do not see them. Shallower blobs (a pocket between a speck and a stroke)
// stay. Only the mask changes: no point is added.
void fill_pinholes(cv::Mat& ink) {
  // Page components (4-connected) of at most kPinhole pixels, grown from the runs of page pixels
  // no longer than that along the rows (a longer run is in a larger component). Marks in the
  // mask while it works: kBig a page pixel known to be in a larger component, kHole one in a
  // small one, kSeen one in the component being grown.
  constexpr uint8_t kPage = 0, kBig = 1, kHole = 2, kSeen = 3, kInk = 255;
  const int rows = ink.rows, cols = ink.cols;
  std::vector<cv::Point> holes, grown, stack;  // the small components' pixels, one after another
  std::vector<size_t> hole_end;                // where each ends in `holes`
  auto at = [&](int x, int y) -> uint8_t& { return ink.at<uint8_t>(y, x); };
  for (int y = 0; y < rows; ++y) {
    const uint8_t* row = ink.ptr<uint8_t>(y);
    for (int x0 = 0; x0 < cols;) {
      if (row[x0] == kInk) { ++x0; continue; }
      // A run of page pixels is in one component: one already marked is done with (counting
      // marked pixels as page keeps the runs whole, so that they do not seed more growths).
      int x1 = x0;
      bool fresh = true;
      for (; x1 < cols && row[x1] != kInk; ++x1) fresh = fresh && row[x1] == kPage;
      if (fresh && x1 - x0 <= kPinhole) {
        grown.clear();
        stack.assign(1, {x0, y});
        at(x0, y) = kSeen;
        bool small = true;
        while (!stack.empty() && small) {
          const cv::Point p = stack.back();
          stack.pop_back();
          grown.push_back(p);
          for (const cv::Point d : {cv::Point(1, 0), cv::Point(-1, 0), cv::Point(0, 1), cv::Point(0, -1)}) {
            const cv::Point q = p + d;
            if (q.x < 0 || q.y < 0 || q.x >= cols || q.y >= rows) continue;
            uint8_t& v = at(q.x, q.y);
            if (v == kBig) small = false;
            if (v != kPage) continue;
            v = kSeen;
            stack.push_back(q);
          }
          if (grown.size() + stack.size() > static_cast<size_t>(kPinhole)) small = false;
        }
        grown.insert(grown.end(), stack.begin(), stack.end());
        for (const cv::Point& p : grown) at(p.x, p.y) = small ? kHole : kBig;
        if (small) {
          holes.insert(holes.end(), grown.begin(), grown.end());
          hole_end.push_back(holes.size());
        }
      }
      x0 = x1;
    }
  }
  // A hole is filled when it lies deep in the ink: once all small holes are filled, one of its
  // pixels has no page among its eight neighbours, i.e. its distance to the page is 2 or more
  // (the 5 x 5 chamfer distance of the L2 distance transform, which counts the outside of the
  // image as far).
  auto is_page = [&](int x, int y) {
    if (x < 0 || y < 0 || x >= cols || y >= rows) return false;
    const uint8_t v = at(x, y);
    return v == kPage || v == kBig;
  };
  std::vector<char> deep(hole_end.size(), 0);
  for (size_t h = 0; h < hole_end.size(); ++h)
    for (size_t i = h ? hole_end[h - 1] : 0; i < hole_end[h]; ++i) {
      const cv::Point& p = holes[i];
      bool inside = true;
      for (int dy = -1; dy <= 1 && inside; ++dy)
        for (int dx = -1; dx <= 1 && inside; ++dx) inside = !is_page(p.x + dx, p.y + dy);
      if (inside) { deep[h] = 1; break; }
    }
  static_assert(kPinholeDepth == 2.0f, "the test above is for a depth of 2");
  for (size_t h = 0; h < hole_end.size(); ++h)
    for (size_t i = h ? hole_end[h - 1] : 0; i < hole_end[h]; ++i) at(holes[i].x, holes[i].y) = deep[h] ? 255 : kPage;
  // The pixels of larger components are page again.
  for (int y = 0; y < rows; ++y) {
    uint8_t* row = ink.ptr<uint8_t>(y);
    for (int x = 0; x < cols; ++x)
      if (row[x] == kBig) row[x] = kPage;
  }
}

// The ink pixels numbered in row-major order: a bit per pixel, and for each 64-pixel word of a
// row the count of ink pixels before it, so that a pixel's number is a table read and a popcount.
class InkNumbers {
public:
  explicit InkNumbers(const cv::Mat& ink) : rows_(ink.rows), cols_(ink.cols), words_((ink.cols + 63) / 64) {
    bits_.assign(static_cast<size_t>(rows_) * words_, 0);
    before_.resize(bits_.size());
    for_row_bands(rows_, [&](int, int y0, int y1) {
      for (int y = y0; y < y1; ++y) {
        const uint8_t* k = ink.ptr<uint8_t>(y);
        uint64_t* b = &bits_[static_cast<size_t>(y) * words_];
        for (int x = 0; x < cols_; ++x)
          if (k[x]) b[x >> 6] |= uint64_t{1} << (x & 63);
      }
    });
    uint32_t n = 0;
    for (size_t w = 0; w < bits_.size(); ++w) {
      before_[w] = n;
      n += static_cast<uint32_t>(__builtin_popcountll(bits_[w]));
    }
    count_ = n;
  }
  uint32_t count() const { return count_; }
  int words() const { return words_; }
  // The bits of word w of row y (pixel 64 w + i is bit i).
  uint64_t word(int y, int w) const { return bits_[static_cast<size_t>(y) * words_ + w]; }
  // The number of the first ink pixel of word w of row y, or of the next one after it.
  uint32_t first(int y, int w) const { return before_[static_cast<size_t>(y) * words_ + w]; }
  bool ink(int x, int y) const {
    return x >= 0 && y >= 0 && x < cols_ && y < rows_ && (word(y, x >> 6) >> (x & 63) & 1);
  }
  // The number of the ink pixel (x, y).
  uint32_t number(int x, int y) const {
    const uint64_t below = (uint64_t{1} << (x & 63)) - 1;
    return first(y, x >> 6) + static_cast<uint32_t>(__builtin_popcountll(word(y, x >> 6) & below));
  }

private:
  int rows_, cols_, words_;
  uint32_t count_ = 0;
  std::vector<uint64_t> bits_;
  std::vector<uint32_t> before_;
};

// For every ink pixel (by its number), 1 + the index in `ridge` of the ridge pixel nearest to it
// through the ink, or 0 when none is reached: the 5 x 5 chamfer distance transform (weights 1,
// 1.4 and 2.1969, as OpenCV's for L2) from the ridge pixels over the ink alone (a knight's move
// of the mask may jump a gap of one pixel), in a forward and a backward raster scan, each ink
// pixel taking the label of the neighbour it is nearest through. Only the ink pixels are
// stored; a scan reads its neighbours from three rows laid out in full (this one and the two it
// has passed), where the page is infinitely far. (OpenCV's labelled transform runs over the
// whole image, page included: four times the work on a page of line art, and a pixel could take
// the axis of another stroke across the page.)
std::vector<int> nearest_ridge(const InkNumbers& ink, int rows, int cols, const std::vector<cv::Point>& ridge) {
  constexpr float kA = 1.0f, kB = 1.4f, kC = 2.1969f;
  constexpr float kFar = std::numeric_limits<float>::infinity();
  std::vector<int> label(ink.count(), 0);
  std::vector<float> dist(ink.count(), kFar);
  for (size_t i = 0; i < ridge.size(); ++i) {
    const uint32_t n = ink.number(ridge[i].x, ridge[i].y);
    label[n] = static_cast<int>(i) + 1;
    dist[n] = 0;
  }
  // Three rows of distances and labels, two pixels of page on either side.
  const int width = cols + 4;
  std::vector<float> ring_d(3 * static_cast<size_t>(width));
  std::vector<int> ring_l(3 * static_cast<size_t>(width));
  const int words = ink.words();
  // Calls fn(x, number) for the ink pixels of row y, left to right.
  auto each_in_row = [&](int y, auto&& fn) {
    uint32_t n = ink.first(y, 0);
    for (int w = 0; w < words; ++w)
      for (uint64_t bits = ink.word(y, w); bits; bits &= bits - 1) fn(64 * w + __builtin_ctzll(bits), n++);
  };
  // One scan, rows and columns ascending (dir 1) or descending (-1), over the half of the mask
  // already passed: x - dir in this row, x - dir .. x + dir in the row before, x -+ dir two rows
  // before, x -+ 2 dir in the row before (in this order: the first of equal distances wins).
  auto scan = [&](int dir) {
    std::fill(ring_d.begin(), ring_d.end(), kFar);  // (a page pixel's label is never read)
    uint32_t n = dir > 0 ? 0 : ink.count() - 1;  // the number of the pixel at hand
    for (int y = dir > 0 ? 0 : rows - 1, step = 0; y >= 0 && y < rows; y += dir, ++step) {
      // Row y takes the place of row y - 3 dir.
      float* d0 = ring_d.data() + static_cast<size_t>(step % 3) * width + 2;
      int* l0 = ring_l.data() + static_cast<size_t>(step % 3) * width + 2;
      const float* d1 = ring_d.data() + static_cast<size_t>((step + 2) % 3) * width + 2;
      const int* l1 = ring_l.data() + static_cast<size_t>((step + 2) % 3) * width + 2;
      const float* d2 = ring_d.data() + static_cast<size_t>((step + 1) % 3) * width + 2;
      const int* l2 = ring_l.data() + static_cast<size_t>((step + 1) % 3) * width + 2;
      std::fill(d0 - 2, d0 - 2 + width, kFar);
      each_in_row(y, [&](int x, uint32_t m) { d0[x] = dist[m]; l0[x] = label[m]; });
      for (int w = dir > 0 ? 0 : words - 1; w >= 0 && w < words; w += dir) {
        uint64_t bits = ink.word(y, w);
        while (bits) {
          const int b = dir > 0 ? __builtin_ctzll(bits) : 63 - __builtin_clzll(bits);
          bits &= ~(uint64_t{1} << b);
          const int x = 64 * w + b;
          const uint32_t here = n;
          n += dir;
          if (d0[x] == 0) continue;
          float best = d0[x];
          int lab = l0[x];
          auto take = [&](const float* d, const int* l, int xx, float wt) {
            const float c = d[xx] + wt;
            if (c < best) { best = c; lab = l[xx]; }
          };
          take(d0, l0, x - dir, kA);
          take(d1, l1, x - dir, kB);
          take(d1, l1, x, kA);
          take(d1, l1, x + dir, kB);
          take(d2, l2, x - dir, kC);
          take(d2, l2, x + dir, kC);
          take(d1, l1, x - 2 * dir, kC);
          take(d1, l1, x + 2 * dir, kC);
          d0[x] = dist[here] = best;
          l0[x] = label[here] = lab;
        }
      }
    }
  };
  scan(1);
  scan(-1);
  return label;
}

// first_point[y]: the kept pixels (points) before row y.
void assign_stroke_widths(const cv::Mat& kept, const cv::Mat& ink, const cv::Mat& dist, double unit_len, bool contract,
                          const std::vector<size_t>& first_point, std::vector<WeightedPoint>& pts) {
  const int rows = kept.rows, cols = kept.cols;
  auto D = [&](int y, int x) { return (x < 0 || y < 0 || x >= cols || y >= rows) ? 0.f : dist.at<float>(y, x); };
  cv::Mat not_ridge(rows, cols, CV_8U, cv::Scalar(255));
  std::vector<cv::Point> ridge;  // in row-major order: label k + 1 is ridge[k]
  for_row_bands(rows, [&](int, int y0, int y1) {
    for (int y = y0; y < y1; ++y) {
      const uint8_t* k = ink.ptr<uint8_t>(y);
      for (int x = 0; x < cols; ++x) {
        if (!k[x]) continue;
        const float gx = 0.5f * (D(y, x + 1) - D(y, x - 1)), gy = 0.5f * (D(y + 1, x) - D(y - 1, x));
        const float g = std::hypot(gx, gy);
        bool is_ridge = g < 0.25f;
        if (!is_ridge) {
          const int dx = static_cast<int>(std::lround(gx / g)), dy = static_cast<int>(std::lround(gy / g));
          is_ridge = D(y, x) >= D(y + dy, x + dx) && D(y, x) >= D(y - dy, x - dx);
        }
        if (is_ridge) not_ridge.at<uint8_t>(y, x) = 0;
      }
    }
  });
  // Prune the medial branches that run into corners: a ridge pixel well below the largest
  // distance within its own inscribed circle is a branch, not the stroke's axis.
  // (Each pixel reads the distances alone and writes its own mark: rows in any order.)
  std::vector<std::vector<cv::Point>> band_ridge(band_count(rows));
  for_row_bands(rows, [&](int b, int y0, int y1) {
    for (int y = y0; y < y1; ++y)
      for (int x = 0; x < cols; ++x) {
        if (not_ridge.at<uint8_t>(y, x)) continue;
        const float d = D(y, x);
        const int r = static_cast<int>(std::ceil(d)) + 1;
        // At most 17 x 17 samples of the window, so that a large blob stays linear in its area.
        const int step = std::max(1, r / 8);
        float top = d;
        for (int yy = std::max(0, y - r); yy <= std::min(rows - 1, y + r); yy += step) {
          const float* row = dist.ptr<float>(yy);
          for (int xx = std::max(0, x - r); xx <= std::min(cols - 1, x + r); xx += step) top = std::max(top, row[xx]);
        }
        if (d < kBranchRatio * top && top - d > 1.5f) not_ridge.at<uint8_t>(y, x) = 255;
        else band_ridge[b].push_back({x, y});
      }
  });
  for (const std::vector<cv::Point>& r : band_ridge) ridge.insert(ridge.end(), r.begin(), r.end());
  const InkNumbers numbers(ink);
  const std::vector<int> label = nearest_ridge(numbers, rows, cols, ridge);
  for_row_bands(rows, [&](int, int y0, int y1) {
    for (int y = y0; y < y1; ++y) {
      const uint8_t* k = kept.ptr<uint8_t>(y);
      const uint8_t* m = ink.ptr<uint8_t>(y);
      size_t i = first_point[y], n = numbers.first(y, 0);  // the kept pixel's point, the ink pixel's number
      for (int x = 0; x < cols; ++x) {
        if (!m[x]) continue;
        const int li = label[n++] - 1;
        if (!k[x]) continue;  // a filled pinhole
        WeightedPoint& p = pts[i++];
        if (li < 0 || li >= static_cast<int>(ridge.size())) {
          p.width = unit_len;
          continue;
        }
        const cv::Point s = ridge[li];
        const float ds = D(s.y, s.x);
        // Across the stroke: the gradient of D at p (or the way to s on a flat ridge).
        float gx = 0.5f * (D(y, x + 1) - D(y, x - 1)), gy = 0.5f * (D(y + 1, x) - D(y - 1, x));
        const float to_s = std::hypot(float(s.x - x), float(s.y - y));
        float g = std::hypot(gx, gy);
        float peak = 0;
        if (g >= 0.25f || to_s > 0) {
          if (g < 0.25f) {
            gx = s.x - x;
            gy = s.y - y;
            g = to_s;
          }
          gx /= g;
          gy /= g;
          // The axis lies between pixels when the stroke is an even number of pixels wide: the
          // peak of the parabola through D at s - g, s, s + g gives its offset from s along g.
          const float dm = bilinear(dist, s.x - gx, s.y - gy), dp = bilinear(dist, s.x + gx, s.y + gy);
          const float curve = dm - 2 * ds + dp;
          peak = curve < -1e-3f ? std::clamp(0.5f * (dm - dp) / curve, -0.5f, 0.5f) : 0.f;
        }
        // 2 D(s) - 1 pixels across an odd width; one more when the axis is between pixels.
        p.width = std::max(1.0, 2.0 * ds - 1.0 + 2.0 * std::abs(peak)) * unit_len;
        if (!contract) continue;
        if (g < 0.25f && to_s == 0) continue;  // on a ridge with no slope: at the axis already
        // The point goes to its ridge pixel, then across the stroke to the axis.
        p.x = (s.x + 0.5 + peak * gx) * unit_len;
        p.y = (s.y + 0.5 + peak * gy) * unit_len;
      }
    }
  });
}

// Sorts (cell key, index) pairs as std::sort would, the key being (cell row << 32 | cell column):
// by rows through a counting sort (stable, so the indices stay in order), then each row's few
// pairs by column. (The points come in row-major order of their pixels, so the rows are short.)
void sort_by_cell(std::vector<std::pair<uint64_t, uint32_t>>& keyed) {
  if (keyed.empty()) return;
  uint64_t top = 0;
  for (const auto& k : keyed) top = std::max(top, k.first >> 32);
  if (top > 4 * keyed.size() + 1024) {  // rows too many for their count: not worth it
    std::sort(keyed.begin(), keyed.end());
    return;
  }
  std::vector<size_t> start(top + 2, 0);
  for (const auto& k : keyed) ++start[(k.first >> 32) + 1];
  for (size_t r = 1; r < start.size(); ++r) start[r] += start[r - 1];
  std::vector<std::pair<uint64_t, uint32_t>> out;
  reserve_on_huge_pages(out, keyed.size());
  out.resize(keyed.size());
  std::vector<size_t> next(start.begin(), start.end() - 1);
  for (const auto& k : keyed) out[next[k.first >> 32]++] = k;
  // Each row's pairs apart (keys are unique: any order of sorting the rows gives the same).
  const int rows = static_cast<int>(start.size() - 1);
  for_row_bands(rows, [&](int, int r0, int r1) {
    for (int r = r0; r < r1; ++r) std::sort(out.begin() + start[r], out.begin() + start[r + 1]);
  });
  keyed.swap(out);
}

// Merges the points within one square cell of side `cell` into one at their centre of mass, with
// their total mass and mass-weighted width: contraction piles a stroke's pixels onto its ridge,
// and the engine's work grows with the number of distinct points. Cells in row-major order.
void merge_close_points(std::vector<WeightedPoint>& pts, double cell) {
  std::vector<std::pair<uint64_t, uint32_t>> keyed;
  reserve_on_huge_pages(keyed, pts.size());
  keyed.resize(pts.size());
  const int chunks = static_cast<int>(std::min<size_t>(64, pts.size()));  // of the points, as "rows"
  for_row_bands(chunks, [&](int, int c0, int c1) {
    const size_t end = pts.size() * c1 / chunks;
    for (size_t i = pts.size() * c0 / chunks; i < end; ++i) {
      const double cx = std::max(0.0, std::floor(pts[i].x / cell)), cy = std::max(0.0, std::floor(pts[i].y / cell));
      keyed[i] = {(static_cast<uint64_t>(cy) << 32) | static_cast<uint32_t>(cx), static_cast<uint32_t>(i)};
    }
  });
  sort_by_cell(keyed);
  // The cells by chunks of the sorted pairs, each chunk starting at a cell of its own: a chunk
  // counts its cells, then writes its merged points in their place.
  std::vector<size_t> from(chunks + 1, keyed.size()), cells(chunks + 1, 0);
  for (int c = 0; c < chunks; ++c) {
    size_t b = keyed.size() * c / chunks;
    while (b > 0 && b < keyed.size() && keyed[b].first == keyed[b - 1].first) ++b;
    from[c] = std::max(b, c ? from[c - 1] : 0);
  }
  auto each_cell = [&](int c, auto&& fn) {
    for (size_t i = from[c]; i < from[c + 1];) {
      size_t j = i;
      while (j < from[c + 1] && keyed[j].first == keyed[i].first) ++j;
      fn(i, j);
      i = j;
    }
  };
  for_row_bands(chunks, [&](int, int c0, int c1) {
    for (int c = c0; c < c1; ++c) each_cell(c, [&](size_t, size_t) { ++cells[c + 1]; });
  });
  for (int c = 0; c < chunks; ++c) cells[c + 1] += cells[c];
  std::vector<WeightedPoint> merged;
  reserve_on_huge_pages(merged, cells[chunks]);
  merged.resize(cells[chunks]);
  for_row_bands(chunks, [&](int, int c0, int c1) {
    for (int c = c0; c < c1; ++c) {
      size_t k = cells[c];
      each_cell(c, [&](size_t i, size_t j) {
        double m = 0, mx = 0, my = 0, mw = 0;
        for (size_t q = i; q < j; ++q) {
          const WeightedPoint& p = pts[keyed[q].second];
          m += p.mass, mx += p.mass * p.x, my += p.mass * p.y, mw += p.mass * p.width;
        }
        merged[k++] = j == i + 1 ? pts[keyed[i].second] : WeightedPoint{mx / m, my / m, m, mw / m};
      });
    }
  });
  pts.swap(merged);
}

// Share of the kept pixels that lie in specks: connected blobs whose area is at most twice the
// square of their width (twice their largest inscribed radius), i.e. no longer than two widths.
// `dist` is the distance transform of the kept ink.
double speck_fraction(const cv::Mat& kept, const cv::Mat& dist) {
  // The blobs are found as runs of ink along the rows, joined (union-find) to the runs of the
  // row above that they touch, diagonally included.
  struct Run { int x0, x1; };  // [x0, x1)
  std::vector<int> parent;
  std::vector<double> area;
  std::vector<float> radius;
  auto find = [&](int i) {
    while (parent[i] != i) i = parent[i] = parent[parent[i]];
    return i;
  };
  auto join = [&](int a, int b) {
    a = find(a), b = find(b);
    if (a == b) return;
    if (a > b) std::swap(a, b);
    parent[b] = a;
    area[a] += area[b];
    radius[a] = std::max(radius[a], radius[b]);
  };
  // A row's runs are numbered on from the row before: run i of a row is `first + i`.
  std::vector<Run> above, here;
  int above_first = 0;
  for (int y = 0; y < kept.rows; ++y) {
    const uint8_t* k = kept.ptr<uint8_t>(y);
    const float* d = dist.ptr<float>(y);
    const int here_first = static_cast<int>(parent.size());
    here.clear();
    for (int x = 0; x < kept.cols;) {
      if (!k[x]) { ++x; continue; }
      const int x0 = x;
      float r = 0;
      for (; x < kept.cols && k[x]; ++x) r = std::max(r, d[x]);
      parent.push_back(static_cast<int>(parent.size()));
      area.push_back(x - x0);
      radius.push_back(r);
      here.push_back({x0, x});
    }
    // Runs of both rows in order of x: each touches those above it whose span reaches within one pixel.
    size_t j = 0;
    for (size_t i = 0; i < here.size(); ++i) {
      while (j < above.size() && above[j].x1 < here[i].x0) ++j;  // ends left of this run's reach
      for (size_t m = j; m < above.size() && above[m].x0 <= here[i].x1; ++m)
        join(here_first + static_cast<int>(i), above_first + static_cast<int>(m));
    }
    above.swap(here);
    above_first = here_first;
  }
  double speck = 0, total = 0;
  for (size_t i = 0; i < parent.size(); ++i) {
    if (parent[i] != static_cast<int>(i)) continue;
    const double width = 2.0 * radius[i];
    total += area[i];
    if (area[i] <= 2 * width * width) speck += area[i];
  }
  return total > 0 ? speck / total : 0;
}

} // namespace otvec::detail
