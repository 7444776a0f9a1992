// Hooks at ends go; corners stay.
#include "tidy_helpers.h"

using namespace otvec;
using namespace otvec::test;

TEST(Tidy, HooksAtEndsGoCornersStay) {
  // A stroke 6 wide ending in a 5 px hook that turns back, and an L whose short leg is 30 px.
  Builder b;
  const int a = b.vertex(0, 0), m = b.vertex(50, 0), h = b.vertex(46, 3);
  b.edge(a, m, 6, 6);
  b.edge(m, h, 2);
  const int l0 = b.vertex(0, 50), l1 = b.vertex(50, 50), l2 = b.vertex(20, 70);
  b.edge(l0, l1, 6, 6);
  b.edge(l1, l2, 6, 6);
  const double mass = mass_of(b.r);
  const TidyStats st = tidy(b.r, {});
  EXPECT_EQ(st.hooks, 1u);
  EXPECT_EQ(b.r.edges.size(), 3u);
  EXPECT_NEAR(mass_of(b.r), mass, 1e-9 * mass);
}

TEST(Tidy, AHookTowardAnotherEndIsACornerCutByAGap) {
  // A stroke 6-7 wide that turns by 90 degrees into a last edge of 10 px (a hook by its length
  // and turn), whose tip stops 3.6 px short of another stroke's end: the corner of a battlement
  // with a gap at it (sc_sandcastle's, at 510,256). The hook stays and the two ends close through
  // the corner.
  Builder b;
  const int a0 = b.vertex(0, 60), a1 = b.vertex(0, 15), a2 = b.vertex(0, 0), a3 = b.vertex(10, 0);
  b.edge(a0, a1, 7, 7);
  b.edge(a1, a2, 6, 6);
  b.edge(a2, a3, 6, 6);
  b.path({{13, 60}, {13, 2}}, 6, 6);
  const double mass = mass_of(b.r);
  const TidyStats st = tidy(b.r, {});
  EXPECT_EQ(st.hooks, 0u);
  EXPECT_EQ(st.bridged, 1u);
  EXPECT_EQ(with_degree(b.r, 1).size(), 2u);  // the two bottom ends only
  for (const Vec2& p : with_degree(b.r, 1)) EXPECT_EQ(p.y, 60);
  EXPECT_NEAR(mass_of(b.r), mass, 1e-9 * mass);
}
