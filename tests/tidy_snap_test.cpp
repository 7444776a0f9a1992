// Snapping: ends that stop short of a stroke join it (T and X junctions); lighter lines only where they go on.
#include "tidy_helpers.h"

using namespace otvec;
using namespace otvec::test;

TEST(Tidy, EndShortOfAStrokeMakesAT) {
  Builder b;
  const int h0 = b.vertex(0, 0), h1 = b.vertex(100, 0);
  b.edge(h0, h1, 4);
  const int v0 = b.vertex(50, 40), v1 = b.vertex(50, 3);  // stops 3 px short of the line
  b.edge(v0, v1, 2);
  const double mass = mass_of(b.r);
  TidyOptions o;
  o.straighten = 0;  // keep the end's old vertex, to see it
  const TidyStats s = tidy(b.r, o);
  EXPECT_EQ(s.snapped, 1u);
  const auto t = with_degree(b.r, 3);
  ASSERT_EQ(t.size(), 1u);
  EXPECT_NEAR(t[0].x, 50, 1e-9);
  EXPECT_NEAR(t[0].y, 0, 1e-9);
  EXPECT_EQ(with_degree(b.r, 1).size(), 3u);  // the three free ends
  EXPECT_NEAR(mass_of(b.r), mass, 1e-9 * mass);
  EXPECT_FALSE(has_crossing_edges(b.r));
  // The end's own edge kept its place: the vertex at (50, 3) is still there.
  bool kept = false;
  for (const Vec2& p : with_degree(b.r, 2)) kept |= std::abs(p.y - 3) < 1e-9;
  EXPECT_TRUE(kept);
}

TEST(Tidy, SplitCrossingBecomesOneXJunction) {
  Builder b;
  const int h0 = b.vertex(0, 0), h1 = b.vertex(100, 0);
  b.edge(h0, h1, 4);
  const int u0 = b.vertex(50, -40), u1 = b.vertex(50.5, -2.5);
  const int d0 = b.vertex(51, 40), d1 = b.vertex(49.5, 2.5);
  b.edge(u0, u1, 4);
  b.edge(d0, d1, 4);
  const double mass = mass_of(b.r);
  tidy(b.r, {});
  const auto x = with_degree(b.r, 4);
  ASSERT_EQ(x.size(), 1u) << "degree-3 vertices: " << with_degree(b.r, 3).size();
  EXPECT_NEAR(x[0].x, 50, 1.0);
  EXPECT_NEAR(x[0].y, 0, 1e-9);
  EXPECT_TRUE(with_degree(b.r, 3).empty());
  EXPECT_NEAR(mass_of(b.r), mass, 1e-9 * mass);
  EXPECT_FALSE(has_crossing_edges(b.r));
}

TEST(Tidy, LightLinesStopAtADarkerStrokeAndCrossItOnlyWhereTheyGoOn) {
  // Hatching: light lines (2 wide, darkness 0.5) between two dark strokes (6 wide, darkness 1):
  // a shaft at x = 0 and an outline at x = 20. At y = 0 a line crosses the shaft (a piece on
  // each side, both stopping 4 px short of it) and stops 6 px short of the outline (a chain short and faint enough to be a spur once the X is made); at y = 20 a
  // line comes from the left only and stops short of the shaft; at y = -20 a dark line (a
  // stroke like the others) runs from the shaft to short of the outline.
  auto make = [](Builder& b) {
    b.edge(b.vertex(0, -40), b.vertex(0, 40), 6, 6);
    b.edge(b.vertex(20, -40), b.vertex(20, 40), 6, 6);
    b.edge(b.vertex(-30, 0), b.vertex(-4, 0), 2, 0.8);
    b.edge(b.vertex(14, 0.5), b.vertex(4, 0.5), 2, 0.8);
    b.edge(b.vertex(-30, 20), b.vertex(-4, 20), 2, 0.8);
    b.edge(b.vertex(4, -20), b.vertex(14, -20), 6, 6);
  };
  auto darkness = [](double x, double y) {
    if (std::abs(x) <= 3 || std::abs(x - 20) <= 3) return std::abs(y) <= 40 ? 1.0 : 0.0;
    if (x > 3 && x < 17 && std::abs(y + 20) <= 3) return 1.0;
    if (x >= -31 && x < 17 && (std::abs(y - 0.25) <= 1.25 || std::abs(y - 20) <= 1)) return 0.5;
    return 0.0;
  };
  auto ink = [&](double x, double y) { return darkness(x, y) > 0; };
  auto near = [](const std::vector<Vec2>& pts, double x, double y, double r) {
    return std::any_of(pts.begin(), pts.end(), [&](const Vec2& p) { return std::hypot(p.x - x, p.y - y) <= r; });
  };
  TidyOptions o;
  o.straighten = 0;
  o.curve_offset = 0;
  Builder b;
  make(b);
  const double mass = mass_of(b.r);
  tidy(b.r, o, {}, ink, darkness);
  EXPECT_TRUE(near(with_degree(b.r, 4), 0, 0.25, 1.5));  // the line crossing the shaft: an X
  const auto ends = with_degree(b.r, 1);
  EXPECT_TRUE(near(ends, 17, 0.5, 0.5));   // its right piece (no spur, though faint) ends at the outline's edge
  EXPECT_TRUE(near(ends, -3, 20, 0.5));    // the line from one side ends at the shaft's edge
  EXPECT_TRUE(near(with_degree(b.r, 3), 20, -20, 1e-6));  // the dark line joins the outline (a T)
  EXPECT_NEAR(mass_of(b.r), mass, 1e-9 * mass);
  EXPECT_FALSE(has_crossing_edges(b.r));
  // Not knowing the darkness, the light lines join the strokes they stop at, as any line does.
  Builder c;
  make(c);
  tidy(c.r, o, {}, ink);
  const auto ends_c = with_degree(c.r, 1);
  EXPECT_FALSE(near(ends_c, 17, 0.5, 4));
  EXPECT_FALSE(near(ends_c, -4, 20, 2));
}

TEST(Tidy, EndsShortOfAStrokeAcrossInkJoinAcrossPaperStay) {
  // Two strokes 6 wide end 15 px (2.5 widths) short of a line: farther than an end reaches across
  // paper (1.5 widths), but one of the gaps is ink (a junction's blob), the other is paper.
  auto make = [](Builder& b) {
    const int h0 = b.vertex(0, 0), h1 = b.vertex(200, 0);
    b.edge(h0, h1, 6, 6);
    const int u0 = b.vertex(50, 60), u1 = b.vertex(50, 15);
    b.edge(u0, u1, 6, 6);
    const int p0 = b.vertex(150, 60), p1 = b.vertex(150, 15);
    b.edge(p0, p1, 6, 6);
  };
  // Ink: the line's band and the strokes, and the gap under the first stroke only.
  auto on_ink = [](double x, double y) {
    if (std::abs(y) <= 3 && x >= 0 && x <= 200) return true;
    if ((std::abs(x - 50) <= 3 || std::abs(x - 150) <= 3) && y >= 15 && y <= 60) return true;
    return std::abs(x - 50) <= 3 && y >= 0 && y <= 15;
  };
  Builder b;
  make(b);
  const double mass = mass_of(b.r);
  const TidyStats st = tidy(b.r, {}, {}, on_ink);
  EXPECT_EQ(st.snapped, 1u);
  const auto t = with_degree(b.r, 3);
  ASSERT_EQ(t.size(), 1u);
  EXPECT_NEAR(t[0].x, 50, 1e-9);
  EXPECT_NEAR(t[0].y, 0, 1e-9);
  EXPECT_NEAR(mass_of(b.r), mass, 1e-9 * mass);
  EXPECT_FALSE(has_crossing_edges(b.r));
  // Not knowing where the ink lies, neither joins.
  Builder c;
  make(c);
  EXPECT_EQ(tidy(c.r, {}).snapped, 0u);
}

TEST(Tidy, EndsStoppingShortInAJunctionsWideBlobJoin) {
  // Two strokes 8 wide converge onto a line; the wedge of ink between them is a blob the engine
  // left as isolated vertices, so both ends stop 22-25 px (about 3 widths) short of the line, over
  // ink all the way (as on ho_antenna at x 85, y 822).
  auto make = [](Builder& b) {
    b.edge(b.vertex(0, 0), b.vertex(200, 0), 8, 8);
    b.edge(b.vertex(70, 80), b.vertex(95, 25), 8, 8);
    b.edge(b.vertex(130, 80), b.vertex(104, 22), 8, 8);
  };
  auto on_ink = [](double x, double y) { return y >= -4 && y <= 80 && x >= 60 && x <= 140; };
  Builder b;
  make(b);
  const double mass = mass_of(b.r);
  const TidyStats st = tidy(b.r, {}, {}, on_ink);
  EXPECT_EQ(st.snapped, 2u);
  EXPECT_EQ(with_degree(b.r, 1).size(), 4u);  // the line's ends and the strokes' far ends
  EXPECT_NEAR(mass_of(b.r), mass, 1e-9 * mass);
  EXPECT_FALSE(has_crossing_edges(b.r));
  // Across paper, or given less reach over ink, they stay where they are.
  Builder c;
  make(c);
  EXPECT_EQ(tidy(c.r, {}).snapped, 0u);
  TidyOptions near;
  near.snap_ink_max = 20;
  Builder d;
  make(d);
  EXPECT_EQ(tidy(d.r, near, {}, on_ink).snapped, 0u);
}

TEST(Tidy, AnEndInsideAStrokesInkTouchesItAtAnyAngle) {
  // sc_sandcastle at 770,352 (shifted): a battlement's bar ends at a shoulder (70.3, 52.3), a
  // vertical stopping 4 px above it; the arch going on down from the shoulder stopped 2.5 px
  // short of it, heading 31 degrees off it. Both ends join the shoulder: one T there, not one
  // there and the other 4 px along the bar.
  Builder b;
  b.path({{54.4, 50.6}, {66.5, 52.0}, {70.3, 52.3}}, 7, 7);
  b.path({{71.3, -78.2}, {71.0, 46.5}, {70.6, 48.0}}, 7, 7);
  b.path({{77.6, 66.5}, {75.3, 56.8}, {71.5, 54.5}}, 7, 7);
  const double mass = mass_of(b.r);
  TidyOptions o;
  o.straighten = 0;
  const TidyStats st = tidy(b.r, o);
  EXPECT_EQ(st.snapped, 2u);
  expect_one_of_degree(b.r, 3, 70.3, 52.3, 1e-9);
  EXPECT_NEAR(mass_of(b.r), mass, 1e-9 * mass);
  EXPECT_FALSE(has_crossing_edges(b.r));
}

TEST(Tidy, HatchLinesCrossingAPoleSideBySideStayCrossings) {
  // A pole 9 wide and three hatch lines 3 wide crossing it 6 px apart (sc_sandcastle's flag): the
  // crossings are closer than the pole is wide, but merging them would make one vertex of degree
  // 8; they stay three X's.
  Builder b;
  int below = b.vertex(0, 0);
  for (double y : {40.0, 46.0, 52.0}) {
    const int x = b.vertex(0, y);
    b.edge(below, x, 9, 9);
    b.edge(x, b.vertex(-40, y - 20), 3, 1);
    b.edge(x, b.vertex(40, y + 20), 3, 1);
    below = x;
  }
  b.edge(below, b.vertex(0, 100), 9, 9);
  const double mass = mass_of(b.r);
  TidyOptions o;
  o.straighten = 0;
  const TidyStats st = tidy(b.r, o);
  EXPECT_EQ(st.merged, 0u);
  EXPECT_EQ(with_degree(b.r, 4).size(), 3u);
  EXPECT_NEAR(mass_of(b.r), mass, 1e-9 * mass);
  EXPECT_FALSE(has_crossing_edges(b.r));
}

TEST(Tidy, LightLinesCrossingAPoleAtASlantMakeAnX) {
  // A hatch line (2 wide, darkness 0.5) crossing a pole (9 wide, darkness 1) at 40 degrees off
  // its normal, a piece on each side stopping 6.5 px from its centreline (sc_sandcastle's flag):
  // the pole's nearest points lie 40 degrees off each piece's course, but their courses meet it
  // 8.5 px ahead, at one point. The two pieces join there: an X. A dark stroke as slanted stops
  // short of the pole still (dark lines are joined only within 30 degrees of their course).
  const double c = std::cos(40 * M_PI / 180), s = std::sin(40 * M_PI / 180);
  auto make = [&](Builder& b, double width, double density) {
    b.edge(b.vertex(0, -60), b.vertex(0, 60), 9, 9);
    b.edge(b.vertex(6.5 + 40 * c, -40 * s), b.vertex(6.5, 0), width, density);
    b.edge(b.vertex(-6.5 - 40 * c, 2 * 6.5 * s / c + 40 * s), b.vertex(-6.5, 2 * 6.5 * s / c), width, density);
  };
  auto darkness_of = [&](double line) {
    return [&, line](double x, double y) {
      if (std::abs(x) <= 4.5) return std::abs(y) <= 60 ? 1.0 : 0.0;
      // Within 1 px of the line through (6.5, 0) heading (-cos, sin).
      const double across = std::abs((x - 6.5) * s + y * c);
      return across <= 1.5 && std::abs(x) <= 6.5 + 40 * c ? line : 0.0;
    };
  };
  TidyOptions o;
  o.straighten = 0;
  o.curve_offset = 0;
  Builder b;
  make(b, 2, 0.8);
  const double mass = mass_of(b.r);
  const auto light = darkness_of(0.5);
  tidy(b.r, o, {}, {}, light);
  expect_one_of_degree(b.r, 4, 0, 6.5 * s / c, 0.5);
  EXPECT_NEAR(mass_of(b.r), mass, 1e-9 * mass);
  EXPECT_FALSE(has_crossing_edges(b.r));
  Builder d;
  make(d, 6, 6);
  const auto dark = darkness_of(1.0);
  tidy(d.r, o, {}, {}, dark);
  EXPECT_TRUE(with_degree(d.r, 4).empty());
  EXPECT_EQ(with_degree(d.r, 1).size(), 6u);  // the pole's two ends and the pieces' four
}

TEST(Tidy, NearerJoinsComeFirst) {
  // Four strokes stop short of the blob where they meet (ho_antenna, x 230 y 670, shifted): a bar
  // from the right whose end reaches 16 px over ink to the diagonal, and a vertical from above 8
  // px from the diagonal's end. Made first (the bar's end comes first in vertex order), the bar's
  // long join would cross the vertical's and leave it dangling; nearer joins first, every end joins.
  Builder b;
  auto path = [&](std::vector<Vec2> pts, double width) {
    int prev = b.vertex(pts[0].x, pts[0].y);
    for (size_t k = 1; k < pts.size(); ++k) {
      const int v = b.vertex(pts[k].x, pts[k].y);
      b.edge(prev, v, width);
      prev = v;
    }
  };
  path({{63.5, 8.5}, {52.5, 8.5}, {7.1, 8.8}}, 7.5);           // the bar, its end first in order
  path({{-17.0, 29.1}, {-7.1, 16.8}, {1.5, 12.6}}, 7.2);       // the diagonal from lower left
  path({{1.8, 29.4}, {1.9, 17.4}}, 8.9);                       // the vertical below
  path({{13.3, -50.5}, {11.0, -34.7}, {7.5, -10.5}, {5.3, 5.5}}, 7.5);  // the vertical above
  const double mass = mass_of(b.r);
  TidyOptions o;
  o.bridge = o.cross = o.merge = o.undouble = o.spur = o.speck = o.straighten = o.fold = 0;  // the joins alone
  const auto all_ink = [](double, double) { return true; };
  tidy(b.r, o, {}, all_ink);
  for (const Vec2& p : with_degree(b.r, 1))
    EXPECT_GT(std::hypot(p.x - 4, p.y - 10), 15) << "an end left in the blob at " << p.x << " " << p.y;
  EXPECT_FALSE(has_crossing_edges(b.r));
  EXPECT_NEAR(mass_of(b.r), mass, 1e-9 * mass);
}

TEST(Tidy, EndTouchingAStrokeJoinsItWhateverItsDirection) {
  // An end 0.5 px from a line 8 wide, running along it at 40 degrees: not ahead, but touching.
  Builder b;
  const int h0 = b.vertex(0, 0), h1 = b.vertex(100, 0);
  b.edge(h0, h1, 8, 8);
  const int e0 = b.vertex(50 - 30 * std::cos(0.7), 0.5 + 30 * std::sin(0.7)), e1 = b.vertex(50, 0.5);
  b.edge(e0, e1, 8, 8);
  TidyOptions o;
  o.straighten = 0;
  const TidyStats st = tidy(b.r, o);
  EXPECT_EQ(st.snapped, 1u);
  EXPECT_EQ(with_degree(b.r, 3).size(), 1u);
  EXPECT_FALSE(has_crossing_edges(b.r));
}
