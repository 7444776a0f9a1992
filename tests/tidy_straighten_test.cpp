// Straightening: kinks and switchbacks go; real bends stay.
#include "tidy_helpers.h"

using namespace otvec;
using namespace otvec::test;

TEST(Tidy, SmallKinksAreStraightenedRealBendsStay) {
  Builder b;
  const int a = b.vertex(0, 0), k = b.vertex(10, 0.3), c = b.vertex(20, 0), bend = b.vertex(30, 5);
  b.edge(a, k, 4);
  b.edge(k, c, 4);
  b.edge(c, bend, 4);
  const double mass = mass_of(b.r);
  const TidyStats st = tidy(b.r, {});
  EXPECT_EQ(st.straightened, 1u);
  ASSERT_EQ(b.r.edges.size(), 2u);
  EXPECT_EQ(b.r.vertices.size(), 3u);  // the kink's vertex is gone, the bend's stays
  EXPECT_NEAR(mass_of(b.r), mass, 1e-9 * mass);
}

TEST(Tidy, KinksInsideAJunctionsInkAreStraightened) {
  // A vertical stroke 8 wide through a junction of degree 4 jogs 2 px aside 4 px before it: more
  // than a kink's 0.75 px, but inside the junction's blob of ink. The same jog 30 px away stays.
  for (const double from : {4.0, 30.0}) {
    Builder b;
    const int j = b.vertex(0, 0);
    b.edge(j, b.vertex(-60, 0), 8, 8);
    b.edge(j, b.vertex(60, 0), 8, 8);
    const int below = b.vertex(0, 60);
    b.edge(j, below, 8, 8);
    const int jog = b.vertex(2, -from), top = b.vertex(0, -from - 40);
    b.edge(j, jog, 8, 8);
    b.edge(jog, top, 8, 8);
    const double mass = mass_of(b.r);
    TidyOptions o;
    o.curve_offset = 0;
    const TidyStats st = tidy(b.r, o);
    EXPECT_EQ(st.straightened, from < 8 ? 1u : 0u) << from;
    EXPECT_EQ(with_degree(b.r, 4).size(), 1u) << from;
    EXPECT_EQ(with_degree(b.r, 2).size(), from < 8 ? 0u : 1u) << from;
    EXPECT_NEAR(mass_of(b.r), mass, 1e-9 * mass);
    EXPECT_FALSE(has_crossing_edges(b.r));
  }
}

TEST(Tidy, JogsTiedToAJunctionByJoinsAreStraightenedWhenTheirNeighbourMoves) {
  // An X of strokes 8 wide whose vertical was joined to the junction by two links (ends that
  // snapped onto it), each end 2 px aside, 4 px from it; the vertices above and below them sit on
  // the chords and go first, which keeps the ends in place in that pass. A second look at the
  // vertices tied to a junction by a link straightens them: one vertex of degree 4, none of 2.
  Builder b;
  const int j = b.vertex(0, 0);
  b.edge(j, b.vertex(-60, 0), 8, 8);
  b.edge(j, b.vertex(60, 0), 8, 8);
  for (const double side : {-1.0, 1.0}) {
    const int end = b.vertex(-2, 4 * side), mid = b.vertex(-1.5, 18 * side), far = b.vertex(0, 60 * side);
    b.edge(far, mid, 8, 8);
    b.edge(mid, end, 8, 8);
    b.edge(end, j, 8, 0);  // the link: no ink
  }
  const double mass = mass_of(b.r);
  TidyOptions o;
  o.curve_offset = 0;
  const TidyStats st = tidy(b.r, o);
  EXPECT_EQ(st.straightened, 4u);
  EXPECT_EQ(with_degree(b.r, 4).size(), 1u);
  EXPECT_EQ(with_degree(b.r, 2).size(), 0u);
  EXPECT_NEAR(mass_of(b.r), mass, 1e-9 * mass);
  EXPECT_FALSE(has_crossing_edges(b.r));
}

TEST(Tidy, NoiseOnShortStretchesIsStraightenedByStrokeWidth) {
  // A stroke 6 wide: a vertex 1.5 px off the chord of neighbours 8 px apart is noise and goes;
  // the same offset between neighbours 40 px apart is a bend and stays.
  Builder b;
  const int a = b.vertex(0, 0), k = b.vertex(4, 1.5), c = b.vertex(8, 0), d = b.vertex(28, 1.5), e = b.vertex(48, 0);
  b.edge(a, k, 6, 6);
  b.edge(k, c, 6, 6);
  b.edge(c, d, 6, 6);
  b.edge(d, e, 6, 6);
  const double mass = mass_of(b.r);
  const TidyStats st = tidy(b.r, {});
  EXPECT_EQ(st.straightened, 1u);
  ASSERT_EQ(b.r.vertices.size(), 4u);
  bool bend = false, kink = false;
  for (const Vec2& p : b.r.vertices) bend |= p.x == 28, kink |= p.x == 4;
  EXPECT_TRUE(bend);
  EXPECT_FALSE(kink);
  EXPECT_NEAR(mass_of(b.r), mass, 1e-9 * mass);
  // A brush stroke 30 wide: a turn 8 px deep between neighbours 50 px apart is its shape, not
  // noise (the allowance is 2.5 px at most, whatever the width).
  Builder brush;
  const int p0 = brush.vertex(0, 0), p1 = brush.vertex(25, 8), p2 = brush.vertex(50, 0);
  brush.edge(p0, p1, 30, 30);
  brush.edge(p1, p2, 30, 30);
  EXPECT_EQ(tidy(brush.r, {}).straightened, 0u);
}

TEST(Tidy, SwitchbacksGoSpireTipsStay) {
  // A stroke 6 wide folded into a Z by noise: right to (46, 0), back to (41, -2), on to the
  // right. Elsewhere a spire: up to a tip and down again, 30 px legs.
  Builder b;
  const int p = b.vertex(0, 0), a = b.vertex(46, 0), z = b.vertex(41, -2), q = b.vertex(90, -6);
  b.edge(p, a, 6, 6);
  b.edge(a, z, 6, 6);
  b.edge(z, q, 6, 6);
  const int l = b.vertex(0, 100), tip = b.vertex(5, 70), r = b.vertex(10, 100);
  b.edge(l, tip, 6, 6);
  b.edge(tip, r, 6, 6);
  const double mass = mass_of(b.r);
  TidyOptions o;
  o.straighten = 0;
  const TidyStats st = tidy(b.r, o);
  EXPECT_EQ(st.unfolded, 1u);
  int folds = 0;
  bool spire = false;
  for (const Vec2& v : b.r.vertices) folds += (v.x == 46 && v.y == 0) || (v.x == 41 && v.y == -2), spire |= v.x == 5 && v.y == 70;
  EXPECT_EQ(folds, 1);               // one of the Z's two turning vertices is left
  EXPECT_EQ(b.r.edges.size(), 4u);  // the Z's three edges became two; the spire's two stay
  EXPECT_TRUE(spire);
  EXPECT_NEAR(mass_of(b.r), mass, 1e-9 * mass);
  EXPECT_FALSE(has_crossing_edges(b.r));
}
