// Region boundaries as loops (see boundary_loops.h).
#include "outline/boundary_loops.h"

#include <cstddef>
#include <unordered_map>

namespace otvec::detail {

std::vector<std::vector<Vec2>> boundary_loops(const std::vector<uint8_t>& on, int width, int height, double unit) {
  auto inside = [&](int x, int y) {
    return x >= 0 && y >= 0 && x < width && y < height && on[static_cast<size_t>(y) * width + x] != 0;
  };
  // A crossing is the edge between two neighbouring pixels, one inside: horizontal (kind 0)
  // between (x, y) and (x + 1, y), vertical (kind 1) between (x, y) and (x, y + 1).
  const uint64_t row = static_cast<uint64_t>(width) + 2;
  auto key = [&](int kind, int x, int y) { return ((static_cast<uint64_t>(y + 1) * row + static_cast<uint64_t>(x + 1)) << 1) | kind; };
  auto point = [&](uint64_t k) {
    const int kind = static_cast<int>(k & 1);
    const int x = static_cast<int>((k >> 1) % row) - 1, y = static_cast<int>((k >> 1) / row) - 1;
    return kind == 0 ? Vec2{(x + 1.0) * unit, (y + 0.5) * unit} : Vec2{(x + 0.5) * unit, (y + 1.0) * unit};
  };
  // Each cell of four pixel centres a (x, y), b (x + 1, y), c (x + 1, y + 1), d (x, y + 1): its
  // crossings clockwise (top a-b, right b-c, bottom c-d, left d-a), each entering the inside or
  // leaving it; a segment runs from each entering crossing to the one before it clockwise, so
  // that the inside is on its left and a saddle joins its two inside corners.
  std::unordered_map<uint64_t, uint64_t> next;
  std::vector<uint64_t> starts;
  for (int y = -1; y < height; ++y)
    for (int x = -1; x < width; ++x) {
      const bool v[4] = {inside(x, y), inside(x + 1, y), inside(x + 1, y + 1), inside(x, y + 1)};
      if (v[0] == v[1] && v[1] == v[2] && v[2] == v[3]) continue;
      const uint64_t edge[4] = {key(0, x, y), key(1, x + 1, y), key(0, x, y + 1), key(1, x, y)};
      int crossing[4], n = 0;
      for (int i = 0; i < 4; ++i)
        if (v[i] != v[(i + 1) % 4]) crossing[n++] = i;
      for (int j = 0; j < n; ++j) {
        const int i = crossing[j];
        if (v[i] || !v[(i + 1) % 4]) continue;  // leaving
        const int before = crossing[(j + n - 1) % n];
        next.emplace(edge[i], edge[before]);
        starts.push_back(edge[i]);
      }
    }
  std::vector<std::vector<Vec2>> loops;
  std::unordered_map<uint64_t, bool> seen;
  seen.reserve(next.size());
  for (const uint64_t s : starts) {
    if (seen.count(s)) continue;
    std::vector<Vec2> loop;
    uint64_t k = s;
    do {
      seen.emplace(k, true);
      loop.push_back(point(k));
      k = next.at(k);
    } while (k != s);
    loops.push_back(std::move(loop));
  }
  return loops;
}

double loop_area(const std::vector<Vec2>& loop) {
  double a = 0;
  for (size_t i = 0, n = loop.size(); i < n; ++i) {
    const Vec2 p = loop[i], q = loop[(i + 1) % n];
    a += p.x * q.y - q.x * p.y;
  }
  return a / 2;
}

} // namespace otvec::detail
