// The closed-form transport costs against brute force (thesis Sec. 2.3).
#include "otvec/transport_cost.h"
#include "transport/nearest_segment.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <random>
#include <vector>

using namespace otvec;

namespace {

// Exact 1-D optimal transport (quantile coupling) of `atoms` onto the uniform measure of the
// same mass on [lo, hi], the uniform measure discretized into k equal atoms. The coupling cost of
// each uniform atom spread over its cell adds (cell^2 / 12) per unit of mass, which we add back.
double brute_force_1d(std::vector<Atom1d> atoms, double lo, double hi, int k) {
  std::sort(atoms.begin(), atoms.end(), [](const Atom1d& a, const Atom1d& b) { return a.x < b.x; });
  double total = 0;
  for (const Atom1d& a : atoms) total += a.m;
  const double cell = (hi - lo) / k, cell_mass = total / k;
  double cost = 0;
  size_t i = 0;
  double rem = atoms[0].m;  // mass of atom i not yet coupled
  for (int c = 0; c < k && i < atoms.size(); ++c) {
    const double y = lo + (c + 0.5) * cell;
    double need = cell_mass;
    while (need > 0 && i < atoms.size()) {
      const double f = std::min(need, rem);
      cost += f * (atoms[i].x - y) * (atoms[i].x - y);
      need -= f;
      rem -= f;
      if (rem <= 0) {
        if (++i < atoms.size()) rem = atoms[i].m;
      }
    }
  }
  return cost + total * cell * cell / 12.0;
}

struct Case {
  Vec2 a, b;
  std::vector<WeightedPoint> points;
};

Case random_case(std::mt19937_64& rng) {
  std::uniform_real_distribution<double> u(-5, 5), m(0.1, 3);
  Case c;
  c.a = {u(rng), u(rng)};
  c.b = {u(rng), u(rng)};
  const int n = 1 + static_cast<int>(rng() % 30);
  for (int i = 0; i < n; ++i) {
    const double s = std::uniform_real_distribution<double>(-0.2, 1.2)(rng);
    const double off = u(rng) * 0.2;
    const double ex = c.b.x - c.a.x, ey = c.b.y - c.a.y;
    const double len = std::hypot(ex, ey);
    c.points.push_back({c.a.x + s * ex - off * ey / len, c.a.y + s * ey + off * ex / len, m(rng)});
  }
  return c;
}

std::vector<EdgeSample> project(const Case& c) {
  std::vector<EdgeSample> s;
  for (const WeightedPoint& p : c.points) s.push_back(project_onto_edge(c.a, c.b, p));
  return s;
}

double length(const Case& c) { return std::hypot(c.b.x - c.a.x, c.b.y - c.a.y); }

EdgeCost cost_of(std::vector<EdgeSample> s, double len, double max_width = 0, double min_width = 0) {
  std::vector<Atom1d> scratch(s.size());
  return edge_cost(s, len, {min_width, max_width}, scratch);
}

double segment_distance2(Vec2 a, Vec2 b, const WeightedPoint& p) {
  const double ex = b.x - a.x, ey = b.y - a.y;
  double u = ((p.x - a.x) * ex + (p.y - a.y) * ey) / (ex * ex + ey * ey);
  u = std::clamp(u, 0.0, 1.0);
  const double dx = p.x - a.x - u * ex, dy = p.y - a.y - u * ey;
  return dx * dx + dy * dy;
}

} // namespace

// The tangential cost (Eq. 2.5) is the exact 1-D transport of the projections onto the edge.
TEST(TransportCost, TangentialCostIsTheOptimal1dTransport) {
  std::mt19937_64 rng(7);
  for (int trial = 0; trial < 200; ++trial) {
    const Case c = random_case(rng);
    const std::vector<EdgeSample> s = project(c);
    const double len = length(c);
    std::vector<Atom1d> atoms;
    for (const EdgeSample& e : s) atoms.push_back({e.t, e.m});
    const double brute = brute_force_1d(atoms, 0, len, 200000);
    const EdgeCost cost = cost_of(s, len);
    EXPECT_NEAR(cost.tangential, brute, 1e-6 * brute) << "trial " << trial;
  }
}

// The moment bound of the 1-D transport never exceeds it (against brute force), is reached by
// one atom at the centre, and is not trivial: atoms all at one end are most of the way there.
TEST(TransportCost, MomentBoundIsBelowThe1dTransport) {
  std::mt19937_64 rng(11);
  std::uniform_real_distribution<double> u(-1, 1), mass(0.1, 3);
  for (int trial = 0; trial < 300; ++trial) {
    const double width = trial % 10 == 0 ? 0 : 2 * std::abs(u(rng));
    const int n = 1 + trial % 17;
    std::vector<Atom1d> atoms;
    double m0 = 0, m1 = 0, m2 = 0;
    for (int i = 0; i < n; ++i) {
      // Spread over the support, or clumped in a corner of it (the bound's hard case).
      const double x = trial % 3 == 0 ? 0.3 + 1e-4 * u(rng) : 1.5 * u(rng);
      atoms.push_back({x, mass(rng)});
      m0 += atoms.back().m; m1 += atoms.back().m * x; m2 += atoms.back().m * x * x;
    }
    const double exact = brute_force_1d(atoms, -width / 2, width / 2, 100000);
    const double bound = uniform_transport_1d_bound(m0, m1, m2, width);
    EXPECT_GE(bound, 0);
    EXPECT_LE(bound, exact * (1 + 1e-6) + 1e-12) << "trial " << trial;
  }
  EXPECT_NEAR(uniform_transport_1d_bound(2, 0, 0, 3), 2 * 9.0 / 12, 1e-12);  // one atom at the centre
  const std::vector<Atom1d> end = {{0.5, 1}, {0.5, 1}, {0.5, 1}};
  std::vector<Atom1d> sorted = end;
  EXPECT_NEAR(uniform_transport_1d_bound(3, 1.5, 0.75, 1), uniform_transport_1d(sorted, 1), 1e-12);
}

// The normal cost (Eq. 2.4) is the sum of m_i times the squared distance to the segment.
TEST(TransportCost, NormalCostIsTheSquaredDistanceToTheSegment) {
  std::mt19937_64 rng(8);
  for (int trial = 0; trial < 200; ++trial) {
    const Case c = random_case(rng);
    double expected = 0;
    for (const WeightedPoint& p : c.points) expected += p.mass * segment_distance2(c.a, c.b, p);
    const EdgeCost cost = cost_of(project(c), length(c));
    EXPECT_NEAR(cost.normal, expected, 1e-9 * (1 + expected));
  }
}

// Eq. 2.3 by hand.
TEST(TransportCost, VertexCostIsTheWeightedSquaredDistance) {
  std::vector<WeightedPoint> pts{{1, 0, 2}, {0, 3, 1}, {-1, -1, 0.5}};
  EXPECT_DOUBLE_EQ(vertex_cost(pts, {0, 0}), 2 * 1 + 1 * 9 + 0.5 * 2);
}

// Splitting a point into coincident points of the same total mass changes no cost (Eq. 2.5).
TEST(TransportCost, RefinementStable) {
  std::mt19937_64 rng(9);
  for (int trial = 0; trial < 100; ++trial) {
    const Case c = random_case(rng);
    Case split = c;
    split.points.clear();
    for (const WeightedPoint& p : c.points) {
      const int parts = 1 + static_cast<int>(rng() % 4);
      double left = p.mass;
      for (int k = 0; k < parts; ++k) {
        const double m = k + 1 == parts ? left : left * std::uniform_real_distribution<double>(0.1, 0.9)(rng);
        split.points.push_back({p.x, p.y, m});
        left -= m;
      }
    }
    std::shuffle(split.points.begin(), split.points.end(), rng);
    const EdgeCost a = cost_of(project(c), length(c)), b = cost_of(project(split), length(split));
    EXPECT_NEAR(a.tangential, b.tangential, 1e-9 * (1 + a.tangential));
    EXPECT_NEAR(a.normal, b.normal, 1e-9 * (1 + a.normal));
    for (double w : {0.5, 2.0}) {
      const EdgeCost aw = cost_of(project(c), length(c), w), bw = cost_of(project(split), length(split), w);
      EXPECT_NEAR(aw.normal, bw.normal, 1e-9 * (1 + aw.normal));
    }
  }
}

// n equal masses m evenly spaced on a segment of length L sit at their bins' centres, so
// T^2 = n m (L/n)^2 / 12 = m L^2 / (12 n) and N = 0; a longer segment pays for its extra length.
TEST(TransportCost, EvenlySpacedPointsHaveTheClosedFormCost) {
  const int n = 10;
  const double L = 4, m = 0.7;
  std::vector<WeightedPoint> pts;
  for (int i = 0; i < n; ++i) pts.push_back({(i + 0.5) * L / n, 0, m});
  Case c{{0, 0}, {L, 0}, pts};
  const EdgeCost cost = cost_of(project(c), L);
  EXPECT_NEAR(cost.tangential, m * L * L / (12 * n), 1e-12);
  EXPECT_NEAR(cost.normal, 0, 1e-15);
  // The same points on a segment extended by 1 at each end: bins of length (L + 2) / n, centred
  // at -1 + (i + 0.5)(L + 2)/n; worked out, c_i = (i + 0.5)(L/n - (L + 2)/n) + 1.
  Case longer{{-1, 0}, {L + 1, 0}, pts};
  const EdgeCost lc = cost_of(project(longer), L + 2);
  double expected = 0;
  for (int i = 0; i < n; ++i) {
    const double ci = (i + 0.5) * (L / n - (L + 2) / n) + 1;
    expected += m * ((L + 2) * (L + 2) / (n * n * 12.0) + ci * ci);
  }
  EXPECT_NEAR(lc.tangential, expected, 1e-12);
  EXPECT_GT(lc.tangential, cost.tangential);
}

// The width-aware normal cost is the 1-D transport of the normal offsets onto [-w/2, w/2]
// (brute force), its closed-form optimal width beats its neighbours, and w = 0 is the thesis.
TEST(TransportCost, WidthAwareNormalCostMatchesBruteForce) {
  std::mt19937_64 rng(10);
  for (int trial = 0; trial < 100; ++trial) {
    const Case c = random_case(rng);
    const std::vector<EdgeSample> s = project(c);
    std::vector<Atom1d> atoms;
    for (const EdgeSample& e : s) atoms.push_back({e.d, e.m});
    std::sort(atoms.begin(), atoms.end(), [](const Atom1d& a, const Atom1d& b) { return a.x < b.x; });
    for (double w : {0.3, 1.0}) {
      const double brute = brute_force_1d(atoms, -w / 2, w / 2, 200000);
      EXPECT_NEAR(uniform_transport_1d(atoms, w), brute, 1e-6 * brute);
    }
    const double w_star = optimal_width_1d(atoms);
    const double c_star = uniform_transport_1d(atoms, w_star);
    for (double dw : {-1e-3, 1e-3, 0.1}) {
      if (w_star + dw < 0) continue;
      EXPECT_LE(c_star, uniform_transport_1d(atoms, w_star + dw) + 1e-12);
    }
    EXPECT_NEAR(uniform_transport_1d(atoms, 0), cost_of(s, length(c)).normal, 1e-9);
    const EdgeCost wide = cost_of(s, length(c), 100.0);
    EXPECT_NEAR(wide.width, w_star, 1e-12);
    EXPECT_NEAR(wide.normal, c_star, 1e-9 * (1 + c_star));
    const EdgeCost capped = cost_of(s, length(c), w_star / 2);
    if (w_star > 0) {
      EXPECT_NEAR(capped.width, w_star / 2, 1e-12);
    }
    // A forced width above the optimum: the cost at that width (more than at the optimum).
    const EdgeCost forced = cost_of(s, length(c), 2 * w_star + 1, 2 * w_star + 1);
    EXPECT_NEAR(forced.width, 2 * w_star + 1, 1e-12);
    EXPECT_NEAR(forced.normal, uniform_transport_1d(atoms, 2 * w_star + 1), 1e-9 * (1 + forced.normal));
    EXPECT_GE(forced.normal, c_star - 1e-12);
  }
}

// A band of uniformly spread offsets of width 20 has optimal width 20 and nearly no normal cost.
TEST(TransportCost, UniformBandGetsItsWidth) {
  std::vector<Atom1d> atoms;
  const int n = 2000;
  for (int i = 0; i < n; ++i) atoms.push_back({-10 + 20.0 * (i + 0.5) / n, 1.0});
  EXPECT_NEAR(optimal_width_1d(atoms), 20 * (1 - 1.0 / (n * double(n))), 1e-9);  // n atoms: (1 - 1/n^2) w
  EXPECT_LT(uniform_transport_1d(atoms, 20), 1e-3 * uniform_transport_1d(atoms, 0));
}

// Sec. 2.4: points spread along an edge stay on it; a point on an endpoint goes there.
TEST(TransportCost, EdgeOrEndpointsPicksTheCheaper) {
  std::vector<WeightedPoint> along;
  for (int i = 0; i < 20; ++i) along.push_back({(i + 0.5) / 20.0, 0.01, 1});
  Case c{{0, 0}, {1, 0}, along};
  double endpoint = 0;
  for (const WeightedPoint& p : along) endpoint += vertex_cost({&p, 1}, p.x < 0.5 ? Vec2{0, 0} : Vec2{1, 0});
  EdgePlan plan = choose_edge_or_endpoints(cost_of(project(c), 1), endpoint);
  EXPECT_TRUE(plan.solid);
  EXPECT_DOUBLE_EQ(plan.cost(), plan.edge.total());
  Case lone{{0, 0}, {1, 0}, {{0, 0, 1}}};
  EdgePlan p2 = choose_edge_or_endpoints(cost_of(project(lone), 1), 0.0);
  EXPECT_FALSE(p2.solid);
  EXPECT_DOUBLE_EQ(p2.cost(), 0);
}

// r_e = M |e|^2 / (N^2 + T^2).
TEST(TransportCost, RelevanceByDefinition) {
  EdgeCost c{2.0, 0.5, 0.25, 0};
  EXPECT_DOUBLE_EQ(relevance(c, 3.0), 2.0 * 9.0 / 0.75);
  EXPECT_TRUE(std::isinf(relevance(EdgeCost{1, 0, 0, 0}, 1)));
}

// The assignment's first step: every version of nearest_segments this processor runs gives the
// plain version's bits, and the plain one the nearest segment (the first of equals).
TEST(TransportCost, NearestSegmentsAgreeOnEveryProcessorPath) {
  using namespace otvec::detail;
  std::mt19937_64 rng(7);
  std::uniform_real_distribution<double> coord(-20, 20);
  const std::vector<NearestSegmentsVersion> versions = nearest_segments_versions();
  int checked = 0;
  for (int trial = 0; trial < 400; ++trial) {
    const int count = trial % 13, n = (trial * 7) % 41;
    std::vector<Segment> segs;
    for (int i = 0; i < count; ++i) {
      const double ax = coord(rng), ay = coord(rng);
      // A point (zero length) now and then, and copies of earlier segments (exact ties).
      const bool point = i % 5 == 4, copy = i % 4 == 3;
      if (copy) { segs.push_back(segs[i - 2]); segs.back().edge = i; continue; }
      const double ex = point ? 0 : coord(rng), ey = point ? 0 : coord(rng);
      const double len2 = ex * ex + ey * ey;
      segs.push_back({ax, ay, ex, ey, len2 > 0 ? 1 / len2 : 0, i});
    }
    std::vector<double> xs(n), ys(n);
    for (int k = 0; k < n; ++k) {
      // Some points on a segment's end (distance 0 to it, and maybe to another).
      if (k % 6 == 5 && count > 0) { xs[k] = segs[k % count].ax; ys[k] = segs[k % count].ay; continue; }
      xs[k] = coord(rng);
      ys[k] = coord(rng);
    }
    std::vector<double> d0(n, -1);
    std::vector<int64_t> s0(n, -1);
    nearest_segments_scalar(segs.data(), count, xs.data(), ys.data(), n, d0.data(), s0.data());
    for (int k = 0; k < n; ++k) {
      if (count == 0) { EXPECT_TRUE(std::isinf(d0[k])); EXPECT_EQ(s0[k], 0); continue; }
      double best = INFINITY;
      for (const Segment& g : segs) {
        // The distance by the foot of the perpendicular, another way round.
        const double px = xs[k] - g.ax, py = ys[k] - g.ay, len2 = g.ex * g.ex + g.ey * g.ey;
        const double t = len2 > 0 ? std::clamp((px * g.ex + py * g.ey) / len2, 0.0, 1.0) : 0;
        best = std::min(best, std::hypot(px - t * g.ex, py - t * g.ey));
      }
      ASSERT_GE(s0[k], 0);
      ASSERT_LT(s0[k], count);
      EXPECT_NEAR(std::sqrt(d0[k]), best, 1e-9 * (1 + best));
      // A copy never wins over the segment it copies.
      EXPECT_FALSE(s0[k] % 4 == 3) << "trial " << trial << " point " << k;
      ++checked;
    }
    for (const NearestSegmentsVersion& v : versions) {
      std::vector<double> d(n, -1);
      std::vector<int64_t> s(n, -1);
      v.run(segs.data(), count, xs.data(), ys.data(), n, d.data(), s.data());
      for (int k = 0; k < n; ++k) {
        EXPECT_EQ(std::memcmp(&d[k], &d0[k], sizeof(double)), 0) << v.name << " trial " << trial << " point " << k;
        EXPECT_EQ(s[k], s0[k]) << v.name << " trial " << trial << " point " << k;
      }
    }
  }
  EXPECT_GT(checked, 5000);
  std::printf("versions tested:");
  for (const NearestSegmentsVersion& v : versions) std::printf(" %s", v.name);
  std::printf("\n");
}
