// Merging: junctions closer than a stroke width become one.
#include "tidy_helpers.h"

using namespace otvec;
using namespace otvec::test;

TEST(Tidy, JunctionsMergedOntoOneNeighbourMakeOneEdge) {
  // Two strands of a stroke 4 wide, 2 px apart, cross-linked at x = 0 and both ending at the
  // junction n: merging the link's ends leaves one edge to n with both strands' ink.
  Builder b;
  const int a = b.vertex(0, 0), c = b.vertex(0, 2), n = b.vertex(30, 1);
  const int left = b.vertex(-40, 0), low = b.vertex(-40, 2), right = b.vertex(60, 1), up = b.vertex(30, 40);
  b.edge(left, a, 4, 4);
  b.edge(low, c, 4, 4);
  b.edge(a, c, 4, 4);
  b.edge(a, n, 4, 4);
  b.edge(c, n, 4, 2);
  b.edge(n, right, 4, 4);
  b.edge(n, up, 4, 4);
  const double mass = mass_of(b.r), strands = b.r.edges[3].mass + b.r.edges[4].mass;
  TidyOptions o;
  o.straighten = o.undouble = o.spur = 0;
  const TidyStats st = tidy(b.r, o);
  EXPECT_EQ(st.merged, 1u);
  int to_n = 0;
  double ink = 0;
  for (const ResultEdge& e : b.r.edges) {
    const Vec2 p = b.r.vertices[e.a], q = b.r.vertices[e.b];
    if ((p.x == 30 && p.y == 1) != (q.x == 30 && q.y == 1) && std::min(p.x, q.x) < 30 && std::max(p.y, q.y) < 10) ++to_n, ink = e.mass;
  }
  EXPECT_EQ(to_n, 1);
  EXPECT_NEAR(ink, strands, 1e-9 * strands);
  EXPECT_NEAR(mass_of(b.r), mass, 1e-9 * mass);
  EXPECT_FALSE(has_crossing_edges(b.r));
}
