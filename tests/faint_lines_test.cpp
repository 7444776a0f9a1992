// Faint lines among specks: on a page where specks hold most of the ink, a faint ring too short
// to reach the component relevance still comes back, since it lies on ink all along, while the
// specks strung together across the paper between them stay out.
#include "image_helpers.h"
#include "otvec/vectorize.h"

#include <gtest/gtest.h>
#include <opencv2/core.hpp>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <utility>
#include <vector>

namespace otvec {
namespace {

TEST(FaintLines, SmallFaintRingsAmongSpecksAreKept) {
  // A black bar, twelve rings of radius 6 in light grey (160) and 1,200 specks of 2 x 2 pixels
  // in a darker grey (110), at places from a fixed linear congruential sequence.
  constexpr int kSize = 300;
  constexpr double kRadius = 6;
  cv::Mat img(kSize, kSize, CV_8UC1, cv::Scalar(255));
  img(cv::Rect(20, 20, 260, 4)).setTo(0);
  std::vector<Vec2> centres;
  for (int i = 0; i < 4; ++i)
    for (int j = 0; j < 3; ++j) centres.push_back({60.0 + 60 * i, 80.0 + 60 * j});
  for (int y = 0; y < kSize; ++y)
    for (int x = 0; x < kSize; ++x)
      for (const Vec2& c : centres)
        if (std::abs(std::hypot(x + 0.5 - c.x, y + 0.5 - c.y) - kRadius) < 0.8) img.at<uint8_t>(y, x) = 160;
  uint64_t s = 12345;
  auto next = [&] { return (s = (s * 1103515245 + 12345) % (uint64_t{1} << 31)) % (kSize - 2); };
  for (int k = 0; k < 1200; ++k) {
    const int x = static_cast<int>(next()), y = static_cast<int>(next());
    cv::Mat block = img(cv::Rect(x, y, 2, 2));
    cv::min(block, cv::Scalar(110), block);
  }
  const VectorizeResult res = vectorize_pixels(test::pixel_view(img), VectorizeOptions{}, "rings");
  ASSERT_GT(res.speck_fraction, 0.25);  // a page of salt and pepper, where the stronger rule applies

  // The output every half pixel.
  const Reconstruction& r = res.reconstruction.result;
  std::vector<Vec2> drawn;
  for (const ResultEdge& e : r.edges) {
    const Vec2 a = r.vertices[e.a], b = r.vertices[e.b];
    const int n = std::max(1, static_cast<int>(std::ceil(2 * std::hypot(b.x - a.x, b.y - a.y))));
    for (int k = 0; k <= n; ++k) drawn.push_back({a.x + (b.x - a.x) * k / n, a.y + (b.y - a.y) * k / n});
  }
  auto near_drawn = [&](Vec2 p) {
    return std::any_of(drawn.begin(), drawn.end(), [&](Vec2 q) { return std::hypot(p.x - q.x, p.y - q.y) < 1.5; });
  };
  int rings = 0;
  for (const Vec2& c : centres) {
    int hit = 0;
    for (int k = 0; k < 180; ++k) {
      const double t = 2 * 3.14159265358979323846 * k / 180;
      hit += near_drawn({c.x + kRadius * std::cos(t), c.y + kRadius * std::sin(t)});
    }
    rings += hit >= 0.9 * 180;
  }
  EXPECT_GE(rings, 10) << "of 12";  // (one before the rule)
  // Nothing else but the bar: under 5% of what is drawn lies off the rings and the bar.
  size_t off = 0;
  for (const Vec2& p : drawn) {
    double to_ring = 1e9;
    for (const Vec2& c : centres) to_ring = std::min(to_ring, std::abs(std::hypot(p.x - c.x, p.y - c.y) - kRadius));
    const bool on_bar = p.x > 18 && p.x < 282 && std::abs(p.y - 22) < 4;
    off += to_ring > 2 && !on_bar;
  }
  EXPECT_LT(static_cast<double>(off), 0.05 * static_cast<double>(drawn.size()));
}

} // namespace
} // namespace otvec
