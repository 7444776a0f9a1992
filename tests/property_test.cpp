// Invariants of the engine on thousands of random inputs of many shapes (reliability).
#include "helpers.h"
#include "otvec/reconstruct.h"

#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <functional>
#include <random>

using namespace otvec;
using namespace otvec::test;

namespace {

using Points = std::vector<WeightedPoint>;

// Families of inputs: each makes a small point set from a seed.
struct Family {
  const char* name;
  std::function<Points(std::mt19937_64&)> make;
};

std::vector<Family> families() {
  auto noisy_curve = [](std::mt19937_64& rng) {
    std::uniform_int_distribution<int> corners(3, 7);
    std::uniform_real_distribution<double> u(-10, 10);
    std::vector<Vec2> c(corners(rng));
    for (Vec2& v : c) v = {u(rng), u(rng)};
    Points p = sample_polyline(c, rng() % 2, 40 + static_cast<int>(rng() % 120));
    add_noise(p, 0.05 + 0.3 * (rng() % 100) / 100.0, rng());
    return p;
  };
  auto clusters = [](std::mt19937_64& rng) {
    Points p;
    std::uniform_real_distribution<double> u(-20, 20);
    const int k = 1 + static_cast<int>(rng() % 5);
    for (int c = 0; c < k; ++c) {
      Points blob(10 + rng() % 30, WeightedPoint{u(rng), u(rng), 1.0, 0});
      add_noise(blob, 0.5, rng());
      p.insert(p.end(), blob.begin(), blob.end());
    }
    return p;
  };
  auto grid = [](std::mt19937_64& rng) {
    Points p;
    const int w = 3 + static_cast<int>(rng() % 10), h = 3 + static_cast<int>(rng() % 10);
    for (int i = 0; i < w; ++i)
      for (int j = 0; j < h; ++j) p.push_back({double(i), double(j), 1.0 + (rng() % 3), 0});
    return p;
  };
  auto collinear = [](std::mt19937_64& rng) {
    Points p;
    const int n = 2 + static_cast<int>(rng() % 80);
    const double dx = (rng() % 5) - 2.0, dy = (rng() % 5) - 2.0 + (dx == 0 ? 1 : 0);
    for (int i = 0; i < n; ++i) p.push_back({i * dx, i * dy, 1.0, 0});
    return p;
  };
  auto coincident = [](std::mt19937_64& rng) {
    return Points(1 + rng() % 40, WeightedPoint{3.25, -1.5, 0.5, 0});
  };
  auto tiny = [](std::mt19937_64& rng) {
    Points p;
    const int n = 1 + static_cast<int>(rng() % 3);
    for (int i = 0; i < n; ++i) p.push_back({double(rng() % 5), double(rng() % 5), 1.0, 0});
    return p;
  };
  auto scaled = [noisy_curve](double s) {
    return [noisy_curve, s](std::mt19937_64& rng) {
      Points p = noisy_curve(rng);
      for (WeightedPoint& q : p) { q.x = q.x * s + 7 * s; q.y = q.y * s - 3 * s; }
      return p;
    };
  };
  auto outliers = [noisy_curve](std::mt19937_64& rng) {
    Points p = noisy_curve(rng);
    add_outliers(p, static_cast<int>(p.size() * 3 / 2), -12, -12, 12, 12, rng());
    return p;
  };
  auto duplicates = [noisy_curve](std::mt19937_64& rng) {
    Points p = noisy_curve(rng);
    const size_t n = p.size();
    for (size_t i = 0; i < n; i += 2) p.push_back(p[i]);
    return p;
  };
  return {{"noisy curve", noisy_curve}, {"clusters", clusters},      {"grid", grid},
          {"collinear", collinear},     {"coincident", coincident},  {"one to three points", tiny},
          {"scale 1e-9", scaled(1e-9)}, {"scale 1e9", scaled(1e9)},  {"outliers > signal", outliers},
          {"duplicates", duplicates}};
}

} // namespace

// Every run ends with a valid triangulation (checked after every collapse), mass conserved to
// 1e-9, no crossing edges, finite costs, and its target or tolerance honoured.
TEST(Properties, InvariantsHoldOnThousandsOfInputs) {
  // 100 inputs a family; OTVEC_PROPERTY_INPUTS sets fewer for slow (sanitizer) builds.
  const char* env = std::getenv("OTVEC_PROPERTY_INPUTS");
  const int per_family = env && std::atoi(env) > 0 ? std::atoi(env) : 100;
  size_t runs = 0, inputs = 0;
  for (const Family& f : families()) {
    for (int i = 0; i < per_family; ++i) {
      std::mt19937_64 rng(1000 * inputs + 17);
      const Points pts = f.make(rng);
      ++inputs;
      double mass = 0, x0 = 1e300, x1 = -1e300, y0 = 1e300, y1 = -1e300;
      for (const WeightedPoint& p : pts) {
        mass += p.mass;
        x0 = std::min(x0, p.x); x1 = std::max(x1, p.x); y0 = std::min(y0, p.y); y1 = std::max(y1, p.y);
      }
      const double diag = std::hypot(x1 - x0, y1 - y0);
      for (uint64_t seed : {1u, 2u}) {
        for (int mode = 0; mode < 3; ++mode) {
          ReconstructOptions o;
          o.seed = seed;
          o.validate = true;
          if (mode == 0) o.target_vertices = 1 + rng() % 12;
          if (mode == 1) { o.target_vertices = 1 + rng() % 12; o.sample_size = 0; o.relocate_every_step = true; }
          if (mode == 2) o.tolerance = diag > 0 ? 0.02 * diag : 1;
          SCOPED_TRACE(std::string(f.name) + " #" + std::to_string(i) + " seed " + std::to_string(seed) + " mode " +
                       std::to_string(mode));
          ReconstructResult res;
          ASSERT_NO_THROW(res = reconstruct(pts, o));
          const Reconstruction& r = res.result;
          EXPECT_NEAR(result_mass(r), mass, 1e-9 * mass);
          EXPECT_TRUE(std::isfinite(r.cost) && std::isfinite(r.normal_cost) && std::isfinite(r.tangential_cost));
          EXPECT_FALSE(has_crossing_edges(r));
          if (o.target_vertices > 0) {
            EXPECT_EQ(r.vertices.size(), std::min(o.target_vertices, res.stats.distinct_points));
          } else {
            for (const ResultEdge& e : r.edges) EXPECT_LE(std::sqrt(e.normal / e.mass), o.tolerance * (1 + 1e-9));
          }
          ++runs;
        }
      }
    }
  }
  std::printf("[ properties ] %zu inputs x 2 seeds x 3 option sets = %zu runs, all invariants checked\n", inputs, runs);
  EXPECT_EQ(runs, inputs * 6);
}
