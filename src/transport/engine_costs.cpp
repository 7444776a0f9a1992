// Costs (Sec. 2.4): an edge's plan, and a region's points assigned to their nearest edges, planned and committed.
#include "transport/engine_internal.h"

namespace otvec::detail {


EdgePlan Engine::plan_edge(Workspace& w, int a, int b, const int* list, int n) {
  const Point pa = pos(w, a), pb = pos(w, b);
  const bool a_ok = !is_pin(a), b_ok = !is_pin(b);
  if (static_cast<int>(w.edge_samples.size()) < n) {
    w.edge_samples.resize(2 * n);
    w.atoms.resize(2 * n);
  }
  const EdgeFrame frame({pa.x(), pa.y()}, {pb.x(), pb.y()});
  double endpoint = 0, mass = 0, wm = 0;
  for (int k = 0; k < n; ++k) {
    const Sample& s = samples_[list[k]];
    mass += s.m;
    wm += s.wm;
    const double da = a_ok ? distance2(s.x, s.y, pa) : kInf;
    const double db = b_ok ? distance2(s.x, s.y, pb) : kInf;
    endpoint += s.m * std::min(da, db);
    if (a_ok && b_ok) w.edge_samples[k] = frame.project(WeightedPoint{s.x, s.y, s.m});
  }
  if (!(a_ok && b_ok)) {
    EdgePlan plan;
    for (int k = 0; k < n; ++k) plan.edge.mass += samples_[list[k]].m;
    plan.endpoint_cost = endpoint;
    plan.solid = false;
    return plan;
  }
  const double len = frame.len;
  // Width-aware transport: the stroke width of the edge's points (with some slack), or the free
  // range [0, max_width] for points without one.
  const double ink_width = mass > 0 ? wm / mass : 0;
  WidthRange widths;
  if (opt_.width_model == WidthModel::Free) widths = {0, opt_.max_width};
  if (opt_.width_model == WidthModel::Prior && ink_width > 0)
    widths = {(1 - opt_.width_slack) * ink_width, (1 + opt_.width_slack) * ink_width};
  EdgeCost cost = edge_cost(std::span<EdgeSample>(w.edge_samples.data(), n), len, widths,
                            std::span<Atom1d>(w.atoms.data(), n));
  cost.ink_width = ink_width;
  return choose_edge_or_endpoints(cost, endpoint);
}

// The plan of a record's edge for the points it holds.
EdgePlan Engine::plan_record(Workspace& w, const EdgeRecord& rec) {
  w.edge_points.clear();
  for (int s = rec.first; s < rec.first + rec.count; ++s) w.edge_points.push_back(s);
  return plan_edge(w, rec.a, rec.b, w.edge_points.data(), static_cast<int>(w.edge_points.size()));
}

void Engine::refresh_record(Workspace& w, int r) {
  EdgeRecord& rec = records_[r];
  if (!rec.used) return;
  const EdgePlan plan = plan_record(w, rec);
  rec.squared_cost = plan.cost();
  rec.solid = plan.solid;
  rec.tolerable = tolerable(plan);
}

// Assigns every collected sample to its nearest edge of w.region (Sec. 2.4, first step), then
// chooses each edge's plan (second step). Returns the squared cost of the region.
double Engine::evaluate_region(Workspace& w, bool& within_tolerance) {
  if (!assign_region(w)) {
    within_tolerance = false;
    return kInf;
  }
  return plan_region(w, w.region, w.assign, w.collected, within_tolerance);
}

// The first step of evaluate_region: each collected sample to its nearest edge of w.region,
// giving each region edge its count, mass and sum of squared distances. Returns false when the
// region already breaks the normal tolerance (or has points and no edge to take them).
bool Engine::assign_region(Workspace& w) {
  const int ne = static_cast<int>(w.region.size());
  const int ns = static_cast<int>(w.collected.size());
  w.assign.resize(ns);
  // The candidate segments, precomputed; edges between two pins take no points, and edges with
  // a pin come after the others so that ties (a point on a vertex) go to an edge carrying mass.
  w.segments.clear();
  for (int pass = 0; pass < 2; ++pass) {
    for (int e = 0; e < ne; ++e) {
      RegionEdge& re = w.region[e];
      const bool pa = is_pin(re.a), pb = is_pin(re.b);
      if ((pa && pb) || (pass == 0) == (pa || pb)) continue;
      const Point a = pos(w, re.a), b = pos(w, re.b);
      const double ex = b.x() - a.x(), ey = b.y() - a.y(), len2 = ex * ex + ey * ey;
      w.segments.push_back({a.x(), a.y(), ex, ey, len2 > 0 ? 1 / len2 : 0, e});
    }
  }
  if (w.segments.empty() && ns > 0) return false;  // points, and only edges between pins to take them
  for (RegionEdge& e : w.region) {
    e.count = 0; e.mass = 0; e.bound = 0;
    e.kept = e.record >= 0 && e.a != w.moved && e.b != w.moved;
  }
  w.best_d.resize(ns);
  w.best_segment.resize(ns);
  double* __restrict bd = w.best_d.data();
  int64_t* __restrict bi = w.best_segment.data();
  const double* __restrict xs = w.collected_x.data();
  const double* __restrict ys = w.collected_y.data();
  nearest_segments(w.segments.data(), static_cast<int>(w.segments.size()), xs, ys, ns, bd, bi);
  for (int k = 0; k < ns; ++k) {
    const int best = w.segments[bi[k]].edge;
    w.assign[k] = best;
    RegionEdge& e = w.region[best];
    const double m = samples_[w.collected[k]].m;
    // An edge that keeps its endpoints and exactly its points keeps its plan (and its
    // tolerance test): here, every point it gets must come from its record.
    if (e.record != w.collected_record[k]) e.kept = false;
    e.count++;
    e.mass += m;
    e.bound += m * bd[k];
  }
  const double tn2 = opt_.tolerance * opt_.tolerance;
  // Without bands, an edge's normal cost is its points' squared distances to the segment, and
  // sending them to the endpoints costs no less: a region that breaks the normal tolerance is
  // known before any edge is planned.
  if (tn2 > 0 && opt_.width_model == WidthModel::None) {
    for (const RegionEdge& e : w.region)
      if (e.count > 0 && e.bound > tn2 * e.mass) return false;
  }
  int first = 0;
  for (RegionEdge& e : w.region) {
    if (e.kept && e.count != records_[e.record].count) e.kept = false;  // and all of them
    e.first = first; first += e.count; e.count = 0;
  }
  return true;
}

// After assign_region, without bands: a lower bound of the squared cost plan_region would give,
// without sorting. A kept edge costs what its record says. Another edge costs at least the
// cheaper of its two plans' bounds: the endpoints' plan exactly (each point to the nearer end);
// the solid plan its points' squared distances to the segment (the normal part) plus a lower
// bound of the tangential part, the 1-D transport of their projections onto the uniform measure
// on the segment: for two measures of means m1, m2 and deviations s1, s2, W2^2 >= M ((m1 - m2)^2
// + (s1 - s2)^2) (Gelbrich's bound), here with m2 = |e| / 2, s2 = |e| / sqrt(12).
double Engine::region_bound(Workspace& w) {
  const int ns = static_cast<int>(w.collected.size());
  const int64_t* bi = w.best_segment.data();
  const double* xs = w.collected_x.data();
  const double* ys = w.collected_y.data();
  for (RegionEdge& e : w.region) { e.su = 0; e.suu = 0; e.ends = 0; }
  for (int k = 0; k < ns; ++k) {
    const Segment& g = w.segments[bi[k]];
    RegionEdge& e = w.region[g.edge];
    const double m = samples_[w.collected[k]].m;
    const double qx = xs[k] - g.ax, qy = ys[k] - g.ay;
    const double u = std::clamp((qx * g.ex + qy * g.ey) * g.inv_len2, 0.0, 1.0);
    const double rx = qx - g.ex, ry = qy - g.ey;
    e.su += m * u;
    e.suu += m * u * u;
    e.ends += m * std::min(qx * qx + qy * qy, rx * rx + ry * ry);
  }
  double bound = 0;
  for (const RegionEdge& e : w.region) {
    if (e.kept) { bound += records_[e.record].cost(); continue; }
    if (!(e.mass > 0) || is_pin(e.a) || is_pin(e.b)) { bound += e.bound; continue; }
    // In units of the edge's length, about its middle: sum m (u - 1/2) and sum m (u - 1/2)^2.
    const double len2 = CGAL::squared_distance(pos(e.a), pos(e.b));
    const double m1 = e.su - 0.5 * e.mass, m2 = e.suu - e.su + 0.25 * e.mass;
    const double tangential = len2 * uniform_transport_1d_bound(e.mass, m1, m2, 1.0);
    bound += std::min(e.bound + tangential, e.ends);
  }
  return bound;
}

// The second step of evaluate_region, after assign_region: each region edge's plan for its
// samples (w's own region, or one a bounded simulation kept). Returns the squared cost of the
// region, or infinity (and within_tolerance false) once an edge breaks a tolerance.
double Engine::plan_region(Workspace& w, std::vector<RegionEdge>& region, const std::vector<int>& assign,
                           const std::vector<int>& collected, bool& within_tolerance) {
  const int ns = static_cast<int>(collected.size());
  w.bucket.resize(ns);
  for (int k = 0; k < ns; ++k) {
    RegionEdge& e = region[assign[k]];
    w.bucket[e.first + e.count++] = collected[k];
  }
  // The first edge that breaks a tolerance decides: the others are not planned.
  double total = 0;
  within_tolerance = true;
  for (RegionEdge& e : region) {
    if (e.kept) {
      const EdgeRecord& rec = records_[e.record];
      total += rec.cost();
      within_tolerance = rec.tolerable;
    } else {
      e.plan = plan_edge(w, e.a, e.b, w.bucket.data() + e.first, e.count);
      e.tolerable = tolerable(e.plan);
      total += e.plan.cost();
      within_tolerance = e.tolerable;
    }
    if (!within_tolerance) return kInf;
  }
  return total;
}

// Whether an edge's plan keeps the tolerances: the RMS normal (and, for a solid edge, tangential)
// distance of its points within the tolerance beyond the ink's own half-width (0 but for a band).
bool Engine::tolerable(const EdgePlan& plan) const {
  const double m = plan.edge.mass;
  if (!(m > 0)) return true;
  if (opt_.tolerance > 0) {
    const double allowed = opt_.tolerance + 0.5 * plan.edge.width;
    const double normal = plan.solid ? plan.edge.normal : plan.endpoint_cost;
    if (normal > allowed * allowed * m) return false;
  }
  if (opt_.tangential_tolerance > 0 && plan.solid) {
    const double allowed = opt_.tangential_tolerance + 0.5 * plan.edge.width;
    if (plan.edge.tangential > allowed * allowed * m) return false;
  }
  return true;
}

// Writes the evaluated region into the records (each region edge must have one by now).
void Engine::commit_region(Workspace& w) {
  ++version_;
  winner_ready_ = false;  // the plan changes: a kept simulation is stale
  for (RegionEdge& e : w.region) {
    if (e.kept) continue;
    EdgeRecord& rec = records_[e.record];
    // A new run at the end of the pool, in the bucket's order reversed.
    rec.first = static_cast<int>(samples_.size());
    rec.count = e.count;
    for (int k = e.count; k-- > 0;) {
      const Sample q = samples_[w.bucket[e.first + k]];
      samples_.push_back(q);
    }
    rec.squared_cost = e.plan.cost();
    rec.solid = e.plan.solid;
    rec.tolerable = e.tolerable;
  }
  if (samples_.size() > 2 * distinct_ + 1024) compact_samples();
}

} // namespace otvec::detail
