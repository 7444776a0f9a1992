// Forks: an acute fork closes where its arms meet.
#include "tidy_helpers.h"

using namespace otvec;
using namespace otvec::test;

namespace {

// The arms of a fork whose strokes (8 wide) meet at (100, 100), each half_angle off the
// vertical (its sine and cosine), as the engine draws them: from a junction j 20 px up the
// stem, bending 30 px along into their courses.
void add_fork_arms(Builder& b, int j, double hs, double hc) {
  for (double side : {-1.0, 1.0}) {
    const int bend = b.vertex(100 + side * 30 * hs, 100 - 30 * hc);
    b.edge(j, bend, 8, 8);
    b.edge(bend, b.vertex(100 + side * 90 * hs, 100 - 90 * hc), 8, 8);
  }
}

} // namespace

namespace {

// Its ink: the wedge between the arms' courses above the meeting point, 4.5 px beyond them.
bool on_fork_ink(double hs, double hc, double x, double y) {
  return y >= 100 - 90 * hc && y <= 100 && std::abs(x - 100) <= (100 - y) * hs / hc + 4.5;
}

} // namespace

TEST(Tidy, AcuteForkClosesWhereItsArmsMeetWideForksStay) {
  // Two strokes 8 wide meet at 40 degrees at (100, 100) and go on down as one; the wedge between
  // them is ink, so the engine's fork sits 20 px up the stem, its arms bending into it.
  const double s = std::sin(20 * M_PI / 180), c = std::cos(20 * M_PI / 180);
  auto make = [&](Builder& b, double half_angle_sine, double half_angle_cosine) {
    const int j = b.vertex(100, 80), end = b.vertex(100, 150);
    b.edge(j, end, 8, 8);
    add_fork_arms(b, j, half_angle_sine, half_angle_cosine);
  };
  // Ink: 4 px around the true courses, and the wedge between the arms above the meeting point.
  auto ink_of = [](double hs, double hc) {
    return [hs, hc](double x, double y) {
      return on_fork_ink(hs, hc, x, y) || (std::abs(x - 100) <= 4 && y >= 100 && y <= 150);
    };
  };
  Builder b;
  make(b, s, c);
  const double mass = mass_of(b.r);
  const TidyStats st = tidy(b.r, {}, {}, ink_of(s, c));
  EXPECT_EQ(st.forks, 1u);
  const auto y = with_degree(b.r, 3);
  ASSERT_EQ(y.size(), 1u);
  EXPECT_NEAR(y[0].x, 100, 1e-6);
  EXPECT_NEAR(y[0].y, 100, 4);  // where the courses meet, not 20 px short of it
  EXPECT_NEAR(mass_of(b.r), mass, 1e-9 * mass);
  EXPECT_FALSE(has_crossing_edges(b.r));
  // Not knowing the ink, or with the arms 90 degrees apart (a fork that is seen), it stays.
  Builder n;
  make(n, s, c);
  EXPECT_EQ(tidy(n.r, {}).forks, 0u);
  const double r = std::sqrt(0.5);
  Builder w;
  make(w, r, r);
  EXPECT_EQ(tidy(w.r, {}, {}, ink_of(r, r)).forks, 0u);
  ASSERT_EQ(with_degree(w.r, 3).size(), 1u);
  EXPECT_NEAR(with_degree(w.r, 3)[0].y, 80, 1e-9);
}

TEST(Tidy, AForkClosedNearAnotherJunctionMergesWithIt) {
  // The acute fork above (two strokes 8 wide meeting at 40 degrees at (100, 100), the engine's
  // fork 20 px up the stem), and a bar from the right ending on the stem at (100, 104): the two
  // junctions are 24 px apart until the fork closes, then 4 (sc_sandcastle's, at 931,680). They
  // become one vertex of degree 4.
  const double s = std::sin(20 * M_PI / 180), c = std::cos(20 * M_PI / 180);
  Builder b;
  const int j = b.vertex(100, 80), t = b.vertex(100, 104), end = b.vertex(100, 150), bar = b.vertex(150, 104);
  b.edge(j, t, 8, 8);
  b.edge(t, end, 8, 8);
  b.edge(t, bar, 8, 8);
  add_fork_arms(b, j, s, c);
  auto on_ink = [s, c](double x, double y) {
    if (on_fork_ink(s, c, x, y) || (std::abs(y - 104) <= 4 && x >= 100 && x <= 150)) return true;
    return std::abs(x - 100) <= 4 && y >= 100 && y <= 150;
  };
  const double mass = mass_of(b.r);
  const TidyStats st = tidy(b.r, {}, {}, on_ink);
  EXPECT_EQ(st.forks, 1u);
  EXPECT_TRUE(with_degree(b.r, 3).empty());
  const auto x = with_degree(b.r, 4);
  ASSERT_EQ(x.size(), 1u);
  EXPECT_NEAR(x[0].x, 100, 1e-6);
  EXPECT_NEAR(x[0].y, 102, 3);
  EXPECT_NEAR(mass_of(b.r), mass, 1e-9 * mass);
  EXPECT_FALSE(has_crossing_edges(b.r));
}
