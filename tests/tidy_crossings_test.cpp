// Crossings: paths passing over each other's ink join there.
#include "tidy_helpers.h"

using namespace otvec;
using namespace otvec::test;

TEST(Tidy, PathsKissingOverInkBecomeOneXJunctionAcrossPaperStay) {
  // An X of two strokes 8 wide drawn as two bends that pass 4 px apart at its middle: "<" and ">"
  // facing each other, with no vertex in common.
  auto make = [](Builder& b) {
    const int a0 = b.vertex(0, 0), a1 = b.vertex(48, 40), a2 = b.vertex(0, 80);
    const int c0 = b.vertex(100, 0), c1 = b.vertex(52, 40), c2 = b.vertex(100, 80);
    b.edge(a0, a1, 8, 8);
    b.edge(a1, a2, 8, 8);
    b.edge(c0, c1, 8, 8);
    b.edge(c1, c2, 8, 8);
  };
  // The ink of the X: two bands 8 wide along its diagonals.
  auto on_x = [](double x, double y) {
    return std::abs(x * 0.8 - y * 1.0) / std::hypot(0.8, 1.0) <= 4 ||
           std::abs((100 - x) * 0.8 - y * 1.0) / std::hypot(0.8, 1.0) <= 4;
  };
  Builder b;
  make(b);
  const double mass = mass_of(b.r);
  const TidyStats st = tidy(b.r, {}, {}, on_x);
  EXPECT_EQ(st.crossed, 1u);
  const auto x = with_degree(b.r, 4);
  ASSERT_EQ(x.size(), 1u);
  EXPECT_NEAR(x[0].x, 50, 1e-9);
  EXPECT_NEAR(x[0].y, 40, 1e-9);
  EXPECT_EQ(with_degree(b.r, 1).size(), 4u);
  EXPECT_NEAR(mass_of(b.r), mass, 1e-9 * mass);
  EXPECT_FALSE(has_crossing_edges(b.r));
  // Two bends with paper between them (a "<" and a ">" that do not touch) stay apart, and so do
  // they when where the ink lies is not known.
  Builder c;
  make(c);
  auto off_middle = [&](double x, double y) { return on_x(x, y) && std::abs(x - 50) > 1; };
  EXPECT_EQ(tidy(c.r, {}, {}, off_middle).crossed, 0u);
  EXPECT_EQ(with_degree(c.r, 4).size(), 0u);
  Builder d;
  make(d);
  EXPECT_EQ(tidy(d.r, {}).crossed, 0u);
}
