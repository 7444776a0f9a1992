// Spurs shorter than a stroke width go; strong branches stay.
#include "tidy_helpers.h"

using namespace otvec;
using namespace otvec::test;

TEST(Tidy, ShortAndFaintSpursGoStrongBranchesStay) {
  Builder b;
  const int a = b.vertex(0, 0), j = b.vertex(50, 0), c = b.vertex(100, 0);
  b.edge(a, j, 4);
  b.edge(j, c, 4);
  const int s = b.vertex(52, 3);     // 3.6 px: shorter than the stroke is wide
  b.edge(j, s, 4);
  const int j2 = b.vertex(80, 0);    // split j-c at 80 for a second junction
  b.r.edges[1].b = j2;
  b.edge(j2, c, 4);
  const int f = b.vertex(80, 10);    // 10 px, almost no ink: a speck pulled onto the line
  b.edge(j2, f, 4, 0.05);
  const int k = b.vertex(20, 0);     // split a-j at 20 for a third junction
  b.r.edges[0].b = k;
  b.edge(k, j, 4);
  const int g = b.vertex(20, 10);    // 10 px of full ink: a real branch
  b.edge(k, g, 4);
  for (int e : {0, 1}) {             // the split edges keep the line's ink per length
    const Vec2 p = b.r.vertices[b.r.edges[e].a], q = b.r.vertices[b.r.edges[e].b];
    b.r.edges[e].mass = std::hypot(p.x - q.x, p.y - q.y);
  }
  const double mass = mass_of(b.r);
  const TidyStats st = tidy(b.r, {});
  EXPECT_EQ(st.pruned, 2u);
  const auto ends = with_degree(b.r, 1);
  ASSERT_EQ(ends.size(), 3u);  // the line's two ends and the real branch
  bool branch = false;
  for (const Vec2& p : ends) branch |= p.x == 20 && p.y == 10;
  EXPECT_TRUE(branch);
  EXPECT_NEAR(mass_of(b.r), mass, 1e-9 * mass);
}

TEST(Tidy, SpursDoNotReachAcrossPaper) {
  // A speck pulled onto a line as a faint branch 8 long, ending 5 px from a second line (2 px of
  // paper to its ink): pruned, not snapped into a rung between the two lines. A strong branch
  // does snap.
  auto make = [](Builder& b, double density) {
    const int h0 = b.vertex(0, 0), s0 = b.vertex(50, 0), h1 = b.vertex(100, 0);
    b.edge(h0, s0, 6, 6);
    b.edge(s0, h1, 6, 6);
    const int g0 = b.vertex(0, 13), g1 = b.vertex(100, 13);
    b.edge(g0, g1, 6, 6);
    b.edge(s0, b.vertex(50, 8), 6, density);
  };
  auto on_lines = [](double, double y) { return std::abs(y) <= 3 || std::abs(y - 13) <= 3; };
  for (const double density : {1.0, 6.0}) {
    Builder b;
    make(b, density);
    const double mass = mass_of(b.r);
    TidyOptions o;
    o.spur = 0.5;  // the branch is longer than a spur by length alone
    const TidyStats st = tidy(b.r, o, {}, on_lines);
    EXPECT_EQ(st.snapped, density < 6 ? 0u : 1u) << density;
    EXPECT_EQ(st.pruned, density < 6 ? 1u : 0u) << density;
    EXPECT_NEAR(mass_of(b.r), mass, 1e-9 * mass);
    EXPECT_FALSE(has_crossing_edges(b.r));
  }
}
