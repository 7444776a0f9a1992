// Undoubling: doubled strokes, strays and small loops go.
#include "tidy_helpers.h"

using namespace otvec;
using namespace otvec::test;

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
