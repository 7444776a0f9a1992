// Bridging: ends across a gap join each other; gaps far or behind stay open.
#include "tidy_helpers.h"

using namespace otvec;
using namespace otvec::test;

TEST(Tidy, GapsFarOrBehindStayOpen) {
  Builder b;
  const int h0 = b.vertex(0, 0), h1 = b.vertex(100, 0);
  b.edge(h0, h1, 4);
  const int far0 = b.vertex(20, 40), far1 = b.vertex(20, 15);   // 15 px away: a real gap
  b.edge(far0, far1, 2);
  const int side0 = b.vertex(60, 3), side1 = b.vertex(80, 3);   // runs beside the line
  b.edge(side0, side1, 2);
  const int slant0 = b.vertex(30, 2), slant1 = b.vertex(40, 6);  // leaves it at a slant: no end points at it
  b.edge(slant0, slant1, 2);
  const TidyStats s = tidy(b.r, {});
  EXPECT_EQ(s.snapped, 0u);
  EXPECT_TRUE(with_degree(b.r, 3).empty());
}

TEST(Tidy, FacingEndsAcrossAGapAreBridged) {
  // A stroke 5 px wide broken by an 8 px gap (faint ink), and beside it two pieces whose ends
  // are as close but offset sideways (7 px) and parallel: only the first pair is one stroke.
  Builder b;
  const int a0 = b.vertex(0, 0), a1 = b.vertex(40, 0), c0 = b.vertex(48, 0.5), c1 = b.vertex(88, 0.5);
  b.edge(a0, a1, 5, 5);
  b.edge(c0, c1, 5, 5);
  const int p0 = b.vertex(0, 60), p1 = b.vertex(40, 60), q0 = b.vertex(44, 67), q1 = b.vertex(84, 67);
  b.edge(p0, p1, 5, 5);
  b.edge(q0, q1, 5, 5);
  const double mass = mass_of(b.r);
  TidyOptions o;
  o.straighten = 0;
  const TidyStats st = tidy(b.r, o);
  EXPECT_EQ(st.bridged, 1u);
  EXPECT_EQ(with_degree(b.r, 1).size(), 6u);  // the bridged stroke's two ends, the other pair's four
  EXPECT_EQ(with_degree(b.r, 2).size(), 2u);  // (40, 0) and (48, 0.5), joined
  EXPECT_NEAR(mass_of(b.r), mass, 1e-9 * mass);
  EXPECT_FALSE(has_crossing_edges(b.r));
}

TEST(Tidy, ThinShapesOpenAtATipCloseOverInkOpenStrokesStay) {
  // A thin closed shape drawn 3 wide (a petal, 36 long and 10 across) whose outline the engine
  // left open at one tip: its two ends 4 px apart, both running right, the tip's ink between them.
  // Over ink the tip closes; not knowing the ink, or across paper, it stays open.
  auto make = [](Builder& b) {
    const double xs[] = {4, 10, 20, 30, 36}, ys[] = {4, 5, 5, 3.5, 2};
    std::vector<int> top, bottom;
    for (int i = 0; i < 5; ++i) top.push_back(b.vertex(xs[i], -ys[i]));
    for (int i = 0; i < 5; ++i) bottom.push_back(b.vertex(xs[i], ys[i]));
    const int left = b.vertex(0, 0);
    b.edge(left, top[0], 3, 3);
    b.edge(left, bottom[0], 3, 3);
    for (size_t i = 0; i + 1 < top.size(); ++i) {
      b.edge(top[i], top[i + 1], 3, 3);
      b.edge(bottom[i], bottom[i + 1], 3, 3);
    }
  };
  auto ink = [](double x, double y) { return x >= -2 && x <= 40 && std::abs(y) <= 6.5; };
  auto paper_at_tip = [&](double x, double y) { return ink(x, y) && !(x > 35 && std::abs(y) < 1); };
  Builder b;
  make(b);
  const double mass = mass_of(b.r);
  TidyOptions o;
  o.straighten = 0;
  o.curve_offset = 0;
  EXPECT_EQ(tidy(b.r, o, {}, ink).bridged, 1u);
  EXPECT_TRUE(with_degree(b.r, 1).empty());  // closed
  EXPECT_NEAR(mass_of(b.r), mass, 1e-9 * mass);
  EXPECT_FALSE(has_crossing_edges(b.r));
  for (const auto& on_ink : {std::function<bool(double, double)>{}, std::function<bool(double, double)>(paper_at_tip)}) {
    Builder c;
    make(c);
    EXPECT_EQ(tidy(c.r, o, {}, on_ink).bridged, 0u);
    EXPECT_EQ(with_degree(c.r, 1).size(), 2u);
  }
}

TEST(Tidy, CornerLostInAGapIsRebuilt) {
  // An L whose corner is missing: the legs stop 8 and 6 px short of where they meet at (0, 0).
  Builder b;
  const int v0 = b.vertex(0, -50), v1 = b.vertex(0, -8), h0 = b.vertex(6, 0), h1 = b.vertex(60, 0);
  b.edge(v0, v1, 5, 5);
  b.edge(h0, h1, 5, 5);
  const double mass = mass_of(b.r);
  TidyOptions o;
  o.straighten = 0;
  const TidyStats st = tidy(b.r, o);
  EXPECT_EQ(st.bridged, 1u);
  EXPECT_EQ(with_degree(b.r, 1).size(), 2u);
  bool corner = false;
  for (const Vec2& p : with_degree(b.r, 2)) corner |= std::hypot(p.x, p.y) < 1e-9;
  EXPECT_TRUE(corner);
  EXPECT_NEAR(mass_of(b.r), mass, 1e-9 * mass);
  // Legs farther apart than three stroke widths stay open.
  Builder far;
  const int f0 = far.vertex(0, -50), f1 = far.vertex(0, -16), g0 = far.vertex(16, 0), g1 = far.vertex(60, 0);
  far.edge(f0, f1, 5, 5);
  far.edge(g0, g1, 5, 5);
  EXPECT_EQ(tidy(far.r, o).bridged, 0u);
}

TEST(Tidy, EndsSideBySideBecomeOne) {
  // A stroke broken with its two ends passing each other 3 px apart (stroke 5 wide).
  Builder b;
  const int a0 = b.vertex(0, 0), a1 = b.vertex(42, 0), c0 = b.vertex(40, 3), c1 = b.vertex(80, 3);
  b.edge(a0, a1, 5, 5);
  b.edge(c0, c1, 5, 5);
  const double mass = mass_of(b.r);
  TidyOptions o;
  o.straighten = 0;
  const TidyStats st = tidy(b.r, o);
  EXPECT_EQ(st.bridged, 1u);
  EXPECT_EQ(with_degree(b.r, 1).size(), 2u);
  const auto joined = with_degree(b.r, 2);
  ASSERT_EQ(joined.size(), 1u);
  EXPECT_NEAR(joined[0].x, 41, 1e-9);  // between the two ends
  EXPECT_NEAR(joined[0].y, 1.5, 1e-9);
  EXPECT_NEAR(mass_of(b.r), mass, 1e-9 * mass);
}
