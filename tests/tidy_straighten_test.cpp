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

TEST(Tidy, OnlyKinksWithinTheDeviationGoWhateverTheStroke) {
  // A stroke 6 wide: a vertex 0.5 px off the chord of neighbours 8 px apart goes; one 1.5 px off
  // stays, between near neighbours as between far ones. A brush stroke 30 wide keeps a turn
  // 8 px deep: the allowance is the same 0.75 px whatever the width.
  Builder b;
  const int a = b.vertex(0, 0), k = b.vertex(4, 0.5), c = b.vertex(8, 0), n = b.vertex(12, 1.5), m = b.vertex(16, 0);
  const int d = b.vertex(36, 1.5), e = b.vertex(56, 0);
  b.edge(a, k, 6, 6);
  b.edge(k, c, 6, 6);
  b.edge(c, n, 6, 6);
  b.edge(n, m, 6, 6);
  b.edge(m, d, 6, 6);
  b.edge(d, e, 6, 6);
  const double mass = mass_of(b.r);
  TidyOptions o;
  o.curve_offset = 0;
  const TidyStats st = tidy(b.r, o);
  EXPECT_EQ(st.straightened, 1u);
  bool kink = false, near = false, far = false;
  for (const Vec2& p : b.r.vertices) kink |= p.x == 4, near |= p.x == 12, far |= p.x == 36;
  EXPECT_FALSE(kink);
  EXPECT_TRUE(near);
  EXPECT_TRUE(far);
  EXPECT_NEAR(mass_of(b.r), mass, 1e-9 * mass);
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
