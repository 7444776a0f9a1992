// Structure clean-up: ends that stop short of a stroke join it, split X-junctions become one
// vertex, spurs and specks go; never a crossing, and the mass stays.
#include "helpers.h"
#include "otvec/tidy.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <functional>

using namespace otvec;
using namespace otvec::test;

namespace {

// A result built by hand: edges with mass proportional to length (ink density `density`).
struct Builder {
  Reconstruction r;
  int vertex(double x, double y) {
    r.vertices.push_back({x, y});
    r.vertex_mass.push_back(0);
    return static_cast<int>(r.vertices.size()) - 1;
  }
  void edge(int a, int b, double width, double density = 1) {
    ResultEdge e;
    e.a = a;
    e.b = b;
    e.width = width;
    e.mass = density * std::hypot(r.vertices[a].x - r.vertices[b].x, r.vertices[a].y - r.vertices[b].y);
    e.normal = 0.01 * e.mass;
    e.tangential = 0.01 * e.mass;
    r.edges.push_back(e);
  }
  // A chain of edges through the points, in order; its vertices.
  std::vector<int> path(std::initializer_list<Vec2> points, double width, double density = 1) {
    std::vector<int> v;
    for (const Vec2& p : points) {
      v.push_back(vertex(p.x, p.y));
      if (v.size() > 1) edge(v[v.size() - 2], v.back(), width, density);
    }
    return v;
  }
};

// Isolated vertices are vertices with mass: result_mass counts them.
double mass_of(const Reconstruction& r) { return result_mass(r); }

// The vertices of degree d, by position.
std::vector<Vec2> with_degree(const Reconstruction& r, int d) {
  std::vector<Vec2> out;
  const auto deg = degrees(r);
  for (size_t v = 0; v < deg.size(); ++v)
    if (deg[v] == d) out.push_back(r.vertices[v]);
  return out;
}

// Exactly one vertex of degree d, within tol of (x, y).
void expect_one_of_degree(const Reconstruction& r, int d, double x, double y, double tol) {
  const auto v = with_degree(r, d);
  ASSERT_EQ(v.size(), 1u);
  EXPECT_NEAR(v[0].x, x, tol);
  EXPECT_NEAR(v[0].y, y, tol);
}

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

TEST(Tidy, NeverMakesACrossing) {
  // The end would reach the line only across another stroke in the way.
  Builder b;
  const int h0 = b.vertex(0, 0), h1 = b.vertex(100, 0);
  b.edge(h0, h1, 4);
  const int w0 = b.vertex(45, 2), w1 = b.vertex(55, 2);
  b.edge(w0, w1, 1);
  const int v0 = b.vertex(50, 40), v1 = b.vertex(50, 4);
  b.edge(v0, v1, 4);
  tidy(b.r, {});
  EXPECT_FALSE(has_crossing_edges(b.r));
}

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

TEST(Tidy, EndDrawnTwiceBecomesOneBranchesApartStay) {
  // From a junction, a stroke 5 wide ends twice: a lighter copy 2-3 px off the heavier one goes;
  // at another junction two branches at right angles, 30 px long, stay.
  Builder b;
  const int j = b.vertex(0, 0), in = b.vertex(-50, 0), end = b.vertex(40, 0), m = b.vertex(20, 2), copy = b.vertex(38, 3);
  b.edge(in, j, 5, 5);
  b.edge(j, end, 5, 5);
  b.edge(j, m, 5, 2);
  b.edge(m, copy, 5, 2);
  const int k = b.vertex(0, 100), kin = b.vertex(-50, 100), right = b.vertex(30, 100), up = b.vertex(0, 70);
  b.edge(kin, k, 5, 5);
  b.edge(k, right, 5, 5);
  b.edge(k, up, 5, 5);
  const double mass = mass_of(b.r);
  TidyOptions o;
  o.straighten = 0;
  const TidyStats st = tidy(b.r, o);
  EXPECT_EQ(st.undoubled, 1u);
  bool copied = false, kept_up = false;
  for (const Vec2& p : b.r.vertices) copied |= p.x == 38 && p.y == 3, kept_up |= p.x == 0 && p.y == 70;
  EXPECT_FALSE(copied);
  EXPECT_TRUE(kept_up);
  EXPECT_EQ(with_degree(b.r, 3).size(), 1u);
  EXPECT_NEAR(mass_of(b.r), mass, 1e-9 * mass);
}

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

TEST(Tidy, DoubledStrokesBecomeOneLoopsStay) {
  // Between two junctions, a stroke 5 wide split in two paths 3 px apart (the lighter goes); a
  // loop 30 px wide between two other junctions stays.
  Builder b;
  const int l = b.vertex(0, 0), r = b.vertex(40, 0), lt = b.vertex(-20, 0), rt = b.vertex(60, 0);
  const int up = b.vertex(-10, 20), dn = b.vertex(50, 20);
  b.edge(lt, l, 5, 5);
  b.edge(up, l, 5, 5);
  b.edge(r, rt, 5, 5);
  b.edge(r, dn, 5, 5);
  b.edge(l, r, 5, 5);                   // the heavier path
  const int mid = b.vertex(20, 3);
  b.edge(l, mid, 5, 2);            // the lighter one
  b.edge(mid, r, 5, 2);
  const int L = b.vertex(0, 100), R = b.vertex(40, 100), top = b.vertex(20, 85), bot = b.vertex(20, 115);
  for (int v : {L, R}) {
    const int t = b.vertex(v == L ? -20 : 60, 100), u = b.vertex(v == L ? -10 : 50, 120);
    b.edge(v, t, 5, 5);
    b.edge(v, u, 5, 5);
  }
  b.edge(L, top, 5, 5);
  b.edge(top, R, 5, 5);
  b.edge(L, bot, 5, 5);
  b.edge(bot, R, 5, 5);
  const double mass = mass_of(b.r);
  TidyOptions o;
  o.straighten = 0;
  o.merge = 0;
  const TidyStats st = tidy(b.r, o);
  EXPECT_EQ(st.undoubled, 1u);
  bool light = false, heavy = false, loop = false;
  for (const ResultEdge& e : b.r.edges) {
    const Vec2 p = b.r.vertices[e.a], q = b.r.vertices[e.b];
    light |= std::abs(p.y - 3) < 1e-9 || std::abs(q.y - 3) < 1e-9;
    heavy |= std::abs(p.x - q.x) == 40 && p.y == 0 && q.y == 0;
    loop |= std::abs(p.y - 85) < 1e-9 || std::abs(q.y - 85) < 1e-9;
  }
  EXPECT_FALSE(light);
  EXPECT_TRUE(heavy);
  EXPECT_TRUE(loop);
  EXPECT_NEAR(mass_of(b.r), mass, 1e-9 * mass);
}

TEST(Tidy, ChainAcrossThePageBesideAStrokeGoesInkedLoopsStay) {
  // Between two junctions on a stroke 5 wide (ink |y| <= 3), a chain strung through specks 14 px
  // below it (ink only at the specks) goes; the same loop drawn in ink stays, and so does the
  // chain when where the ink lies is not known.
  auto make = [](Builder& b) {
    const int l = b.vertex(0, 0), r = b.vertex(40, 0), lt = b.vertex(-20, 0), rt = b.vertex(60, 0);
    b.edge(lt, l, 5, 5);
    b.edge(l, r, 5, 5);
    b.edge(r, rt, 5, 5);
    const int s1 = b.vertex(10, 14), s2 = b.vertex(30, 14);
    b.edge(l, s1, 2, 0.5);
    b.edge(s1, s2, 2, 0.5);
    b.edge(s2, r, 2, 0.5);
  };
  auto specks = [](double x, double y) {
    return std::abs(y) <= 3 || std::hypot(x - 10, y - 14) <= 2 || std::hypot(x - 30, y - 14) <= 2;
  };
  auto drawn = [](double x, double y) {
    if (std::abs(y) <= 3) return true;
    // The chain's own three segments, 2 wide.
    const double d1 = std::abs(14 * x - 10 * y) / std::hypot(14.0, 10.0), d3 = std::abs(14 * (x - 40) + 10 * y) / std::hypot(14.0, 10.0);
    return (x >= 0 && x <= 10 && d1 <= 1.5) || (x >= 10 && x <= 30 && std::abs(y - 14) <= 1.5) || (x >= 30 && x <= 40 && d3 <= 1.5);
  };
  TidyOptions o;
  o.straighten = 0;
  o.merge = 0;
  o.snap = 0;
  o.speck = 0;
  o.curve_offset = 0;
  auto chain_left = [](const Reconstruction& r) {
    for (const ResultEdge& e : r.edges)
      if (r.vertices[e.a].y > 10 || r.vertices[e.b].y > 10) return true;
    return false;
  };
  Builder a;
  make(a);
  const double mass = mass_of(a.r);
  EXPECT_EQ(tidy(a.r, o, {}, specks).undoubled, 1u);
  EXPECT_FALSE(chain_left(a.r));
  EXPECT_NEAR(mass_of(a.r), mass, 1e-9 * mass);
  Builder b;
  make(b);
  EXPECT_EQ(tidy(b.r, o, {}, drawn).undoubled, 0u);
  EXPECT_TRUE(chain_left(b.r));
  Builder c;
  make(c);
  EXPECT_EQ(tidy(c.r, o).undoubled, 0u);
  EXPECT_TRUE(chain_left(c.r));
}

TEST(Tidy, StrayPathBesideAStrokeGoesParallelStrokesStay) {
  // A separate path 2-2.5 px beside a stroke 4 wide (an overdraw found apart from it) goes, its
  // ink to the stroke; a path 10 px away (a hatch line) and a stroke's continuation past a gap stay.
  Builder b;
  const int h0 = b.vertex(0, 0), h1 = b.vertex(50, 0), h2 = b.vertex(100, 0);
  b.edge(h0, h1, 4);
  b.edge(h1, h2, 4);
  const int s0 = b.vertex(30, 2), s1 = b.vertex(45, 2.2), s2 = b.vertex(60, 2.5);
  b.edge(s0, s1, 2);
  b.edge(s1, s2, 2);
  const int p0 = b.vertex(30, 10), p1 = b.vertex(60, 10);  // beside, but a stroke width apart
  b.edge(p0, p1, 2);
  const int c0 = b.vertex(108, 0), c1 = b.vertex(130, 0);   // on past a gap of 8 px
  b.edge(c0, c1, 4);
  const double mass = mass_of(b.r);
  TidyOptions o;
  o.snap = o.bridge = o.straighten = 0;  // only the step under test
  const TidyStats st = tidy(b.r, o);
  EXPECT_EQ(st.strays, 1u);
  bool stray = false, beside = false, past = false;
  for (const ResultEdge& e : b.r.edges) {
    const Vec2 p = b.r.vertices[e.a], q = b.r.vertices[e.b];
    stray |= p.y == 2 || q.y == 2 || p.y == 2.5 || q.y == 2.5;
    beside |= p.y == 10 && q.y == 10;
    past |= p.x >= 108 && q.x >= 108;
  }
  EXPECT_FALSE(stray);
  EXPECT_TRUE(beside);
  EXPECT_TRUE(past);
  EXPECT_EQ(b.r.edges.size(), 4u);
  EXPECT_TRUE(b.r.isolated.empty());
  EXPECT_NEAR(mass_of(b.r), mass, 1e-9 * mass);
}

TEST(Tidy, SmallLoopsGoLoopsWithAHoleStay) {
  // On a line 8 wide, a speck ringed by a triangle of edges 7 px across hangs from one vertex
  // (it goes, its ink to the vertex); on another, a ring 30 px across hangs the same way (stays).
  Builder b;
  const int a0 = b.vertex(0, 0), a = b.vertex(50, 0), a1 = b.vertex(100, 0);
  b.edge(a0, a, 8, 8);
  b.edge(a, a1, 8, 8);
  const int s1 = b.vertex(48, -7), s2 = b.vertex(52, -6);
  b.edge(a, s1, 3, 1);
  b.edge(s1, s2, 3, 1);
  b.edge(s2, a, 3, 1);
  const int c0 = b.vertex(0, 100), c = b.vertex(50, 100), c1 = b.vertex(100, 100);
  b.edge(c0, c, 8, 8);
  b.edge(c, c1, 8, 8);
  const int r1 = b.vertex(35, 75), r2 = b.vertex(50, 70), r3 = b.vertex(65, 75);
  b.edge(c, r1, 8, 8);
  b.edge(r1, r2, 8, 8);
  b.edge(r2, r3, 8, 8);
  b.edge(r3, c, 8, 8);
  const double mass = mass_of(b.r);
  TidyOptions o;
  o.straighten = 0;
  const TidyStats st = tidy(b.r, o);
  EXPECT_EQ(st.loops, 1u);
  bool speck = false, ring = false;
  for (const ResultEdge& e : b.r.edges)
    for (int v : {e.a, e.b}) {
      speck |= b.r.vertices[v].y < -1;
      ring |= std::abs(b.r.vertices[v].y - 70) < 1e-9;
    }
  EXPECT_FALSE(speck);
  EXPECT_TRUE(ring);
  EXPECT_NEAR(mass_of(b.r), mass, 1e-9 * mass);
  EXPECT_FALSE(has_crossing_edges(b.r));
}

TEST(Tidy, FaintRungsBetweenStrokesGoInkedRungsAndLadderRungsStay) {
  // Strokes 8 wide converge at an apex (a V on a stem). A faint chain (a speck in the notch,
  // joined to both arms) runs across between them near the apex: it goes, its ink to its ends.
  // The same V with a crossbar of full ink (an A) keeps it, and so does a ladder whose faint
  // rung closes no small cycle (its rails meet far away).
  Builder b;
  auto vee = [&](double x0, double rung_density) {
    const int l0 = b.vertex(x0 - 20, 0), l1 = b.vertex(x0 - 6, 28), apex = b.vertex(x0, 40);
    const int r0 = b.vertex(x0 + 20, 0), r1 = b.vertex(x0 + 6, 28), foot = b.vertex(x0, 80);
    b.edge(l0, l1, 8, 8);
    b.edge(l1, apex, 8, 8);
    b.edge(r0, r1, 8, 8);
    b.edge(r1, apex, 8, 8);
    b.edge(apex, foot, 8, 8);
    const int mid = b.vertex(x0, 27);  // a chain of two edges
    b.edge(l1, mid, 4, rung_density);
    b.edge(mid, r1, 4, rung_density);
  };
  vee(50, 1);
  vee(150, 8);
  const int t0 = b.vertex(200, 0), t1 = b.vertex(250, 0), t2 = b.vertex(300, 0);
  const int u0 = b.vertex(200, 12), u1 = b.vertex(250, 12), u2 = b.vertex(300, 12);
  b.edge(t0, t1, 8, 8);
  b.edge(t1, t2, 8, 8);
  b.edge(u0, u1, 8, 8);
  b.edge(u1, u2, 8, 8);
  b.edge(t0, u0, 8, 8);
  b.edge(t2, u2, 8, 8);
  b.edge(t1, u1, 3, 1);
  const double mass = mass_of(b.r);
  TidyOptions o;
  o.straighten = 0;
  const TidyStats st = tidy(b.r, o);
  EXPECT_EQ(st.rungs, 1u);
  auto has_edge_at = [&](Vec2 p, Vec2 q) {
    for (const ResultEdge& e : b.r.edges) {
      const Vec2 a = b.r.vertices[e.a], c = b.r.vertices[e.b];
      if ((a.x == p.x && a.y == p.y && c.x == q.x && c.y == q.y) || (a.x == q.x && a.y == q.y && c.x == p.x && c.y == p.y)) return true;
    }
    return false;
  };
  EXPECT_FALSE(has_edge_at({44, 28}, {50, 27}));
  EXPECT_FALSE(has_edge_at({50, 27}, {56, 28}));
  EXPECT_TRUE(has_edge_at({144, 28}, {150, 27}));
  EXPECT_TRUE(has_edge_at({250, 0}, {250, 12}));
  EXPECT_TRUE(has_edge_at({44, 28}, {50, 40}));  // the arms stay
  EXPECT_NEAR(mass_of(b.r), mass, 1e-9 * mass);
  EXPECT_FALSE(has_crossing_edges(b.r));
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

// Its ink: the wedge between the arms' courses above the meeting point, 4.5 px beyond them.
bool on_fork_ink(double hs, double hc, double x, double y) {
  return y >= 100 - 90 * hc && y <= 100 && std::abs(x - 100) <= (100 - y) * hs / hc + 4.5;
}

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

TEST(Tidy, EngineResultsStayEmbeddingsWithTheirMass) {
  // Noisy crossing lines and a star with outliers, through the engine, then tidied.
  size_t runs = 0, forks = 0;
  for (uint64_t seed = 1; seed <= 20; ++seed) {
    auto pts = sample_polyline({{0, 50}, {100, 50}}, false, 300);
    const auto v = sample_polyline({{50, 0}, {50, 100}}, false, 300);
    pts.insert(pts.end(), v.begin(), v.end());
    const auto star = sample_polyline(star_corners(5, 40, 18, {160, 50}), true, 600);
    pts.insert(pts.end(), star.begin(), star.end());
    // An acute fork: two strokes meeting at 37 degrees that go on as one.
    for (const auto& arm : {std::vector<Vec2>{{230, 0}, {250, 60}, {250, 100}}, std::vector<Vec2>{{270, 0}, {250, 60}}}) {
      const auto a = sample_polyline(arm, false, 200);
      pts.insert(pts.end(), a.begin(), a.end());
    }
    add_noise(pts, 0.8, seed);
    add_outliers(pts, 40, 0, 0, 210, 100, seed + 100);
    ReconstructOptions o;
    o.tolerance = 1.5;
    o.seed = seed;
    const ReconstructResult res = reconstruct(pts, o);
    const double mass = mass_of(res.result);
    TidyOptions to;
    to.min_width = 3;
    // Without the ink, and with ink everywhere (every join over ink allowed: the longest snaps,
    // joins of kissing paths and fork closings all apply).
    for (const bool ink : {false, true}) {
      Reconstruction r = res.result;
      const TidyStats st = ink ? tidy(r, to, {}, [](double, double) { return true; }) : tidy(r, to);
      EXPECT_FALSE(has_crossing_edges(r)) << "seed " << seed << " ink " << ink;
      EXPECT_NEAR(mass_of(r), mass, 1e-9 * mass) << "seed " << seed << " ink " << ink;
      forks += st.forks;
    }
    ++runs;
  }
  EXPECT_EQ(runs, 20u);
  EXPECT_GT(forks, 0u);  // the fork step did move junctions of the engine's output
}

// Points along a polyline, one every `step`, mass 1.
std::vector<WeightedPoint> ink_along(const std::vector<Vec2>& line, double step) {
  std::vector<WeightedPoint> pts;
  for (size_t i = 1; i < line.size(); ++i) {
    const double len = std::hypot(line[i].x - line[i - 1].x, line[i].y - line[i - 1].y);
    const int n = std::max(1, static_cast<int>(std::ceil(len / step)));
    for (int k = 0; k < n; ++k) {
      const double t = static_cast<double>(k) / n;
      pts.push_back({line[i - 1].x + t * (line[i].x - line[i - 1].x), line[i - 1].y + t * (line[i].y - line[i - 1].y), 1});
    }
  }
  return pts;
}

// The curve step alone (the other steps off), on the ink `ink`; returns the edges split.
size_t follow_curves(Reconstruction& r, const std::vector<WeightedPoint>& ink) {
  TidyOptions o;
  o.snap = o.merge = o.spur = o.speck = o.straighten = o.undouble = 0;  // only the split at curves
  return tidy(r, o, ink).curved;
}

// A polygon of `sides` edges, its vertices 40 degrees apart on the circle of radius `radius`
// (from angle 0), and the ink of that arc of the circle, a point every 0.25 unit.
std::vector<WeightedPoint> arc_polygon(Builder& b, double radius, int sides) {
  std::vector<Vec2> arc;
  for (int k = 0; k <= 120 * sides; ++k) {
    const double t = k / 3.0 * M_PI / 180;  // every third of a degree
    arc.push_back({radius * std::cos(t), radius * std::sin(t)});
  }
  for (int k = 0; k <= sides; ++k) {
    const double t = k * 40 * M_PI / 180;
    b.vertex(radius * std::cos(t), radius * std::sin(t));
    if (k > 0) b.edge(k - 1, k, 2);
  }
  return ink_along(arc, 0.25);
}

// A circular arc drawn as a polygon turning 40 degrees at each vertex: every edge is split at
// the ink, the new vertices land on the arc, and the mass stays. A corner between straight
// sides, turning as much, is left alone.
TEST(FollowCurves, SplitsEdgesThatCutAcrossACurveNotCorners) {
  const double radius = 30;
  Builder b;
  const std::vector<WeightedPoint> ink = arc_polygon(b, radius, 3);
  const double mass = mass_of(b.r);
  const size_t split = follow_curves(b.r, ink);
  EXPECT_EQ(split, 3u);
  EXPECT_EQ(b.r.edges.size(), 6u);
  EXPECT_NEAR(mass_of(b.r), mass, 1e-9);
  for (size_t v = 4; v < b.r.vertices.size(); ++v)
    EXPECT_NEAR(std::hypot(b.r.vertices[v].x, b.r.vertices[v].y), radius, 0.3);

  Builder c;
  c.vertex(0, 0);
  c.vertex(30, 0);
  c.vertex(30 + 30 * std::cos(M_PI / 4), 30 * std::sin(M_PI / 4));
  c.edge(0, 1, 2);
  c.edge(1, 2, 2);
  const std::vector<Vec2> sides = {c.r.vertices[0], c.r.vertices[1], c.r.vertices[2]};
  EXPECT_EQ(follow_curves(c.r, ink_along(sides, 0.25)), 0u);
  EXPECT_EQ(c.r.edges.size(), 2u);
}

// A bend turning `turn` radians: the legs' lines from `start` cross at `corner` and go on to
// `end`; `line` runs along them, rounded by an arc of `radius` about `centre` (drawn with
// `steps` chords) that touches them `tangent` from the corner.
struct Bend {
  double radius, turn, tangent;
  Vec2 start, corner, end, centre;
  std::vector<Vec2> line;
};

Bend rounded_bend(double radius, double turn, int steps) {
  Bend b{radius, turn, radius * std::tan(turn / 2), {0, 0}, {50, 0}, {}, {}, {}};
  b.end = {b.corner.x + 50 * std::cos(turn), b.corner.y + 50 * std::sin(turn)};
  b.centre = {b.corner.x - b.tangent, radius};
  b.line = {b.start, {b.corner.x - b.tangent, 0}};
  for (int k = 1; k <= steps; ++k) {
    const double a = -M_PI / 2 + turn * k / steps;
    b.line.push_back({b.centre.x + radius * std::cos(a), b.centre.y + radius * std::sin(a)});
  }
  b.line.push_back(b.end);
  return b;
}

TEST(FollowCurves, RoundedBendsBecomeTwoTurnsSharpCornersStay) {
  // Ink: two straight legs joined by an arc of radius 15 turning 60 degrees; the graph: the legs
  // meeting at the point where their lines cross (a polygon's vertex cutting the bend). The
  // vertex gives way to two at the tangent points (15 tan 30 degrees = 8.66 from it), each
  // turning 30 degrees. With a sharp corner in the ink, the same vertex stays.
  const Bend bend = rounded_bend(15, M_PI / 3, 30);
  const double radius = bend.radius, tangent = bend.tangent;
  const Vec2 start = bend.start, corner = bend.corner, end = bend.end, centre = bend.centre;
  const std::vector<Vec2>& rounded = bend.line;
  auto make = [&](Builder& b) {
    const int s0 = b.vertex(start.x, start.y), c0 = b.vertex(corner.x, corner.y), e0 = b.vertex(end.x, end.y);
    b.edge(s0, c0, 3);
    b.edge(c0, e0, 3);
  };
  TidyOptions o;
  o.snap = o.merge = o.spur = o.speck = o.straighten = 0;
  o.curve_offset = 0.25;
  Builder b;
  make(b);
  const double mass = mass_of(b.r);
  const TidyStats st = tidy(b.r, o, ink_along(rounded, 0.25));
  EXPECT_EQ(st.rounded, 1u);
  std::vector<Vec2> inner;
  for (const ResultEdge& e : b.r.edges)
    for (int v : {e.a, e.b}) {
      const Vec2 p = b.r.vertices[v];
      EXPECT_GT(std::hypot(p.x - corner.x, p.y - corner.y), 1.0);  // the old vertex is gone
      if (std::hypot(p.x - corner.x, p.y - corner.y) < 20) inner.push_back(p);
    }
  ASSERT_FALSE(inner.empty());
  for (const Vec2& p : inner)  // at a tangent point, or on the arc (where the chord was split)
    EXPECT_TRUE(std::abs(std::hypot(p.x - corner.x, p.y - corner.y) - tangent) < 0.5 ||
                std::abs(std::hypot(p.x - centre.x, p.y - centre.y) - radius) < 0.3)
        << p.x << " " << p.y;
  EXPECT_NEAR(mass_of(b.r), mass, 1e-9 * mass);
  EXPECT_FALSE(has_crossing_edges(b.r));

  Builder c;
  make(c);
  EXPECT_EQ(tidy(c.r, o, ink_along({start, corner, end}, 0.25)).rounded, 0u);
  EXPECT_EQ(c.r.edges.size(), 2u);
}

// A vertex a little outside the ink of a rounded bend (inside by under curve_offset, so not
// rounded into two) moves onto it: ink along two legs joined by an arc of radius 12 turning 60
// degrees, the graph's vertex 0.2 outside the arc's middle. A vertex on the arc, or inside it,
// stays where it is.
TEST(FollowCurves, AVertexJustOutsideABendMovesOntoItsInk) {
  const Bend bend = rounded_bend(12, M_PI / 3, 60);
  const Vec2 start = bend.start, end = bend.end;
  const std::vector<WeightedPoint> ink = ink_along(bend.line, 0.25);
  const Vec2 out{std::cos(-bend.turn), std::sin(-bend.turn)};  // outward at the arc's middle
  const Vec2 middle{bend.centre.x + bend.radius * out.x, bend.centre.y + bend.radius * out.y};
  TidyOptions o;
  o.snap = o.merge = o.spur = o.speck = o.straighten = 0;
  auto run = [&](double off, TidyStats& st) {
    Builder b;
    const int s0 = b.vertex(start.x, start.y), v = b.vertex(middle.x + off * out.x, middle.y + off * out.y);
    const int e0 = b.vertex(end.x, end.y);
    b.edge(s0, v, 3);
    b.edge(v, e0, 3);
    const double mass = mass_of(b.r);
    st = tidy(b.r, o, ink);  // (the curve step then splits the long edges at the ink)
    EXPECT_EQ(st.rounded, 0u);
    EXPECT_NEAR(mass_of(b.r), mass, 1e-9 * mass);
    EXPECT_FALSE(has_crossing_edges(b.r));
    return b.r.vertices[v];
  };
  TidyStats st;
  const Vec2 moved = run(0.2, st);
  EXPECT_EQ(st.settled, 1u);
  EXPECT_LT(std::hypot(moved.x - middle.x, moved.y - middle.y), 0.05) << moved.x << " " << moved.y;
  for (double off : {0.0, -0.2}) {
    const Vec2 p = run(off, st);
    EXPECT_EQ(st.settled, 0u) << off;
    EXPECT_EQ(p.x, middle.x + off * out.x);
    EXPECT_EQ(p.y, middle.y + off * out.y);
  }
}

// A split that would cross another edge is not made.
TEST(FollowCurves, NeverMakesACrossing) {
  Builder b;
  const std::vector<WeightedPoint> ink = arc_polygon(b, 30, 2);
  // A short radial edge between the first edge's middle and the arc, 1 unit from the middle.
  const double t = 20 * M_PI / 180;
  const Vec2 dir{std::cos(t), std::sin(t)}, back{std::sin(t), -std::cos(t)};
  const int p = b.vertex(28.6 * dir.x + back.x, 28.6 * dir.y + back.y);
  const int q = b.vertex(30.6 * dir.x + back.x, 30.6 * dir.y + back.y);
  b.edge(p, q, 2);
  ASSERT_FALSE(has_crossing_edges(b.r));
  follow_curves(b.r, ink);
  EXPECT_FALSE(has_crossing_edges(b.r));
  // The first edge stayed whole: its split would cross (p, q).
  bool whole = false;
  for (const ResultEdge& e : b.r.edges) whole |= (e.a == 0 && e.b == 1) || (e.a == 1 && e.b == 0);
  EXPECT_TRUE(whole);
}

} // namespace
