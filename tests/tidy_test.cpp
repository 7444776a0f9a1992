// The whole clean-up: never a crossing, and the mass stays, on engine results too.
#include "tidy_helpers.h"

using namespace otvec;
using namespace otvec::test;

TEST(Tidy, NeverMakesACrossing) {
  // The end would reach the line only across another stroke in the way.
  Builder b;
  const int h0 = b.vertex(0, 0), h1 = b.vertex(100, 0);
  b.edge(h0, h1, 4);
  const int w0 = b.vertex(45, 2), w1 = b.vertex(55, 2);
  b.edge(w0, w1, 1);
  const int v0 = b.vertex(50, 40), v1 = b.vertex(50, 4);
  b.edge(v0, v1, 4);
  tidy(b.r, {});
  EXPECT_FALSE(has_crossing_edges(b.r));
}

TEST(Tidy, EngineResultsStayEmbeddingsWithTheirMass) {
  // Noisy crossing lines and a star with outliers, through the engine, then tidied.
  size_t runs = 0, forks = 0;
  for (uint64_t seed = 1; seed <= 20; ++seed) {
    auto pts = sample_polyline({{0, 50}, {100, 50}}, false, 300);
    const auto v = sample_polyline({{50, 0}, {50, 100}}, false, 300);
    pts.insert(pts.end(), v.begin(), v.end());
    const auto star = sample_polyline(star_corners(5, 40, 18, {160, 50}), true, 600);
    pts.insert(pts.end(), star.begin(), star.end());
    // An acute fork: two strokes meeting at 37 degrees that go on as one.
    for (const auto& arm : {std::vector<Vec2>{{230, 0}, {250, 60}, {250, 100}}, std::vector<Vec2>{{270, 0}, {250, 60}}}) {
      const auto a = sample_polyline(arm, false, 200);
      pts.insert(pts.end(), a.begin(), a.end());
    }
    add_noise(pts, 0.8, seed);
    add_outliers(pts, 40, 0, 0, 210, 100, seed + 100);
    ReconstructOptions o;
    o.tolerance = 1.5;
    o.seed = seed;
    const ReconstructResult res = reconstruct(pts, o);
    const double mass = mass_of(res.result);
    TidyOptions to;
    to.min_width = 3;
    // Without the ink, and with ink everywhere (every join over ink allowed: the longest snaps,
    // joins of kissing paths and fork closings all apply).
    for (const bool ink : {false, true}) {
      Reconstruction r = res.result;
      const TidyStats st = ink ? tidy(r, to, {}, [](double, double) { return true; }) : tidy(r, to);
      EXPECT_FALSE(has_crossing_edges(r)) << "seed " << seed << " ink " << ink;
      EXPECT_NEAR(mass_of(r), mass, 1e-9 * mass) << "seed " << seed << " ink " << ink;
      forks += st.forks;
    }
    ++runs;
  }
  EXPECT_EQ(runs, 20u);
  EXPECT_GT(forks, 0u);  // the fork step did move junctions of the engine's output
}

// Edges without a width (a point set's, tidied with --tidy on) are gridded by their length: cells
// of the stroke width's scale would put each edge in billions of them.
TEST(Tidy, EdgesWithoutAWidthFinish) {
  Builder b;
  for (int i = 0; i < 200; ++i) b.vertex(10.0 * std::cos(i * 0.0314), 10.0 * std::sin(i * 0.0314) + 0.5 * i);
  for (int i = 0; i + 1 < 200; ++i) b.edge(i, i + 1, 0);
  const double mass = mass_of(b.r);
  TidyOptions to;
  to.min_width = 0;
  tidy(b.r, to);
  EXPECT_FALSE(has_crossing_edges(b.r));
  EXPECT_NEAR(mass_of(b.r), mass, 1e-9 * mass);
}
