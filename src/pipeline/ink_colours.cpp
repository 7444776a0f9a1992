// Edge colours: the inkiest pixels along each edge, averaged.
#include "pipeline/ink_colours.h"

#include <algorithm>
#include <cmath>
#include <cstdlib>

namespace otvec::detail {

void colour_edges(Reconstruction& r, const ColourImage& img) {
  r.edge_colors.assign(r.edges.size(), 0);
  if (img.empty()) return;
  for (size_t i = 0; i < r.edges.size(); ++i) {
    const ResultEdge& e = r.edges[i];
    const Vec2 a = r.vertices[e.a], b = r.vertices[e.b];
    const double len = std::hypot(b.x - a.x, b.y - a.y) / img.unit;
    const int n = std::max(1, static_cast<int>(std::ceil(len / 2)));
    const int reach = std::clamp(static_cast<int>(std::lround(e.width / 2 / img.unit)), 1, 4);
    double sum[3] = {0, 0, 0}, weight = 0;
    for (int s = 0; s < n; ++s) {
      const double t = (s + 0.5) / n;
      const int cx = static_cast<int>(std::floor((a.x + t * (b.x - a.x)) / img.unit));
      const int cy = static_cast<int>(std::floor((a.y + t * (b.y - a.y)) / img.unit));
      int best = -1, best_d = -1;
      for (int y = std::max(0, cy - reach); y <= std::min(img.height - 1, cy + reach); ++y)
        for (int x = std::max(0, cx - reach); x <= std::min(img.width - 1, cx + reach); ++x) {
          const uint8_t* p = img.rgb.data() + (static_cast<size_t>(y) * img.width + x) * 3;
          const int d = std::max({std::abs(p[0] - img.paper[0]), std::abs(p[1] - img.paper[1]), std::abs(p[2] - img.paper[2])});
          if (d > best_d) best_d = d, best = static_cast<int>((static_cast<size_t>(y) * img.width + x) * 3);
        }
      if (best < 0) continue;
      const double w = std::max(best_d, 1);
      for (int k = 0; k < 3; ++k) sum[k] += w * img.rgb[static_cast<size_t>(best) + k];
      weight += w;
    }
    uint32_t c = 0;
    for (int k = 0; k < 3; ++k)
      c = (c << 8) | static_cast<uint32_t>(std::clamp(std::lround(weight > 0 ? sum[k] / weight : 0), 0L, 255L));
    r.edge_colors[i] = c;
  }
}

} // namespace otvec::detail
