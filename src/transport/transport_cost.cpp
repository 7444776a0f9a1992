// Exact W2 transport costs (thesis Sec. 2.3-2.4 and 3.5), with the width-aware normal cost.
#include "otvec/transport_cost.h"

#include <algorithm>
#include <cmath>
#include <limits>

namespace otvec {

double vertex_cost(std::span<const WeightedPoint> points, Vec2 v) {
  double c = 0;
  for (const WeightedPoint& p : points) {
    const double dx = p.x - v.x, dy = p.y - v.y;
    c += p.mass * (dx * dx + dy * dy);
  }
  return c;
}

EdgeFrame::EdgeFrame(Vec2 a_, Vec2 b_) : a(a_), b(b_), ex(b_.x - a_.x), ey(b_.y - a_.y) {
  const double len2 = ex * ex + ey * ey;
  len = std::sqrt(len2);
  inv_len2 = len2 > 0 ? 1 / len2 : 0;
  inv_len = len2 > 0 ? 1 / len : 0;
}

EdgeSample EdgeFrame::project(const WeightedPoint& p) const {
  const double px = p.x - a.x, py = p.y - a.y;
  EdgeSample s;
  s.m = p.mass;
  if (!(len > 0)) {
    s.t = 0;
    s.d = std::sqrt(px * px + py * py);
    return s;
  }
  const double u = (px * ex + py * ey) * inv_len2;  // barycentric coordinate along a->b
  const double cross = (ex * py - ey * px) * inv_len;  // signed distance to the line
  if (u <= 0) {
    s.t = 0;
    s.d = std::copysign(std::sqrt(px * px + py * py), cross);
  } else if (u >= 1) {
    const double qx = p.x - b.x, qy = p.y - b.y;
    s.t = len;
    s.d = std::copysign(std::sqrt(qx * qx + qy * qy), cross);
  } else {
    s.t = u * len;
    s.d = cross;
  }
  return s;
}

EdgeSample project_onto_edge(Vec2 a, Vec2 b, const WeightedPoint& p) { return EdgeFrame(a, b).project(p); }

// With s_i = (mass before atom i + m_i / 2) / M the bin centre of atom i sits at
// W (s_i - 1/2) = W a_i, and its bin has length l_i = W m_i / M. So
//   C(W) = sum m_i (l_i^2 / 12 + (x_i - W a_i)^2)
//        = W^2 sum m_i (m_i^2 / (12 M^2) + a_i^2) - 2 W sum m_i x_i a_i + sum m_i x_i^2.
// The W^2 coefficient is the second moment of the uniform measure on [-1/2, 1/2] of mass M
// (the bins tile it), that is M / 12. Hence C(W) = M W^2 / 12 - 2 W S + sum m_i x_i^2 with
// S = sum m_i x_i a_i, minimal at W* = 12 S / M, and S >= 0 since the x_i are sorted.
double uniform_transport_1d(std::span<const Atom1d> sorted, double width) {
  double total = 0;
  for (const Atom1d& a : sorted) total += a.m;
  if (total <= 0) return 0;
  const double per_mass = width / total;
  double before = 0, c = 0;
  for (const Atom1d& a : sorted) {
    const double l = per_mass * a.m;
    const double centre = per_mass * (before + 0.5 * a.m) - 0.5 * width;
    const double off = a.x - centre;
    c += a.m * (l * l * (1.0 / 12) + off * off);
    before += a.m;
  }
  return c;
}

double optimal_width_1d(std::span<const Atom1d> sorted) {
  double total = 0;
  for (const Atom1d& a : sorted) total += a.m;
  if (total <= 0) return 0;
  double before = 0, s = 0;
  for (const Atom1d& a : sorted) {
    s += a.m * a.x * ((before + 0.5 * a.m) / total - 0.5);
    before += a.m;
  }
  return std::max(0.0, 12.0 * s / total);
}

// W2^2 between two measures of mass M is at least M (|m1 - m2|^2 + (s1 - s2)^2), m the means
// and s the standard deviations (Gelbrich 1990; in 1-D: the optimal plan is monotone, and
// E[(X - Y)^2] = (m1 - m2)^2 + s1^2 + s2^2 - 2 cov(X, Y) with cov <= s1 s2). The uniform
// measure on [-W/2, W/2] has mean 0 and deviation W / sqrt 12.
double uniform_transport_1d_bound(double mass, double moment1, double moment2, double width) {
  if (!(mass > 0)) return 0;
  const double mean = moment1 / mass;
  const double deviation = std::sqrt(std::max(0.0, moment2 / mass - mean * mean));
  const double gap = deviation - width * std::sqrt(1.0 / 12);
  return mass * (mean * mean + gap * gap);
}

namespace {
void sort_atoms(std::span<Atom1d> atoms) {
  std::sort(atoms.begin(), atoms.end(), [](const Atom1d& p, const Atom1d& q) { return p.x < q.x; });
}
} // namespace

EdgeCost edge_cost(std::span<EdgeSample> samples, double length, WidthRange widths, std::span<Atom1d> scratch) {
  EdgeCost cost;
  const size_t n = samples.size();
  if (n == 0) return cost;
  std::span<Atom1d> atoms = scratch.first(n);
  double normal_bare = 0;
  for (size_t i = 0; i < n; ++i) {
    const EdgeSample& s = samples[i];
    cost.mass += s.m;
    normal_bare += s.m * s.d * s.d;
    atoms[i] = {s.t - 0.5 * length, s.m};
  }
  sort_atoms(atoms);
  cost.tangential = uniform_transport_1d(atoms, length);
  cost.normal = normal_bare;
  if (widths.max > 0) {
    for (size_t i = 0; i < n; ++i) atoms[i] = {samples[i].d, samples[i].m};
    sort_atoms(atoms);
    // C(w) = M w^2 / 12 - 2 w S + sum m d^2 is a convex parabola in w, so the optimal width
    // clamped to the range is the best width within it.
    const double w = std::clamp(optimal_width_1d(atoms), widths.min, widths.max);
    if (w > 0) {
      cost.width = w;
      cost.normal = uniform_transport_1d(atoms, w);
    }
  }
  return cost;
}

EdgePlan choose_edge_or_endpoints(const EdgeCost& edge, double endpoint_cost) {
  EdgePlan plan;
  plan.edge = edge;
  plan.endpoint_cost = endpoint_cost;
  plan.solid = edge.mass > 0 && edge.total() < endpoint_cost;
  return plan;
}

double relevance(const EdgeCost& edge, double length) {
  const double c = edge.total();
  if (c <= 0) return std::numeric_limits<double>::infinity();
  return edge.mass * length * length / c;
}

} // namespace otvec
