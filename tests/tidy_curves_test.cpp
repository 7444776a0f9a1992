// Curves: edges that cut across a curve of the ink are split at it; rounded bends become two turns.
#include "tidy_helpers.h"

using namespace otvec;
using namespace otvec::test;

namespace {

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

} // namespace

namespace {

// The curve step alone (the other steps off), on the ink `ink`; returns the edges split.
size_t follow_curves(Reconstruction& r, const std::vector<WeightedPoint>& ink) {
  TidyOptions o;
  o.snap = o.merge = o.spur = o.speck = o.straighten = o.undouble = 0;  // only the split at curves
  return tidy(r, o, ink).curved;
}

} // namespace

namespace {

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

} // namespace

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

namespace {

// A bend turning `turn` radians: the legs' lines from `start` cross at `corner` and go on to
// `end`; `line` runs along them, rounded by an arc of `radius` about `centre` (drawn with
// `steps` chords) that touches them `tangent` from the corner.
struct Bend {
  double radius, turn, tangent;
  Vec2 start, corner, end, centre;
  std::vector<Vec2> line;
};

} // namespace

namespace {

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

} // namespace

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
