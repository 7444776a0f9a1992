// Specks: groups of edges with little ink become isolated vertices.
#include "tidy_helpers.h"

using namespace otvec;
using namespace otvec::test;

TEST(Tidy, ChainsOfSpecksGoWhateverTheirLength) {
  // A 30 px branch whose ink covers a tenth of its 3 px stroke: specks chained onto the line.
  Builder b;
  const int a = b.vertex(0, 0), j = b.vertex(50, 0), c = b.vertex(100, 0);
  b.edge(a, j, 3, 2.4);
  b.edge(j, c, 3, 2.4);
  const int m = b.vertex(60, 15), e = b.vertex(70, 28);
  b.edge(j, m, 3, 0.3);
  b.edge(m, e, 3, 0.3);
  // A group of such edges on its own becomes an isolated vertex.
  const int s0 = b.vertex(0, 60), s1 = b.vertex(30, 60), s2 = b.vertex(60, 62);
  b.edge(s0, s1, 3, 0.3);
  b.edge(s1, s2, 3, 0.3);
  const double mass = mass_of(b.r);
  const TidyStats st = tidy(b.r, {});
  EXPECT_EQ(st.pruned, 1u);
  EXPECT_EQ(st.specks, 1u);
  EXPECT_EQ(b.r.edges.size(), 1u);  // a-j-c, straightened into one edge
  EXPECT_NEAR(mass_of(b.r), mass, 1e-9 * mass);
}

TEST(Tidy, SpecksBecomeIsolatedVertices) {
  Builder b;
  const int a = b.vertex(0, 0), c = b.vertex(100, 0);
  b.edge(a, c, 4);
  const int s0 = b.vertex(50, 30), s1 = b.vertex(51, 31);  // a speck: ink of 1.4 px, stroke 4 wide
  b.edge(s0, s1, 4);
  const double mass = mass_of(b.r);
  const TidyStats st = tidy(b.r, {});
  EXPECT_EQ(st.specks, 1u);
  EXPECT_EQ(b.r.edges.size(), 1u);
  ASSERT_EQ(b.r.isolated.size(), 1u);
  EXPECT_NEAR(b.r.isolated[0].position.x, 50.5, 1e-9);
  EXPECT_NEAR(mass_of(b.r), mass, 1e-9 * mass);
}
