// Half-edge collapses (Sec. 3.3): the flips that make one possible (3.3.1), its simulation, and its application.
#include "transport/engine_internal.h"

namespace otvec::detail {


// The flip procedure of Sec. 3.3.1 on the ring polygon of src (in w.poly): while some ring edge
// blocks dst, remove the blocking edge farthest from dst (distance D) by flipping one of the
// two spokes at its ends, the one whose new ring edge has the smaller D. Records the triangles
// the flips leave outside the star in w.flips. Returns false when no flip can unblock it.
bool Engine::make_collapsible(Workspace& w, int src, int dst) {
  const Point ps = pos(src), pd = pos(dst);
  for (;;) {
    const int k = static_cast<int>(w.poly.size());
    w.blocking.clear();
    for (int i = 0; i < k; ++i) {
      const int a = w.poly[i], b = w.poly[(i + 1) % k];
      if (a == dst || b == dst) continue;
      if (!is_ccw(pd, pos(a), pos(b))) w.blocking.push_back({i, blocking_distance(ps, pd, pos(a), pos(b))});
    }
    if (w.blocking.empty()) return true;
    if (k <= 3) return false;
    std::sort(w.blocking.begin(), w.blocking.end(), [](const Workspace::Blocking& x, const Workspace::Blocking& y) { return x.d > y.d; });
    // Can the spoke (src, w.poly[i]) be flipped? Its quadrilateral must be strictly convex.
    auto flippable = [&](int i) {
      const int c = w.poly[i];
      if (c == dst) return false;
      const Point& p = pos(w.poly[(i + k - 1) % k]);
      const Point& n = pos(w.poly[(i + 1) % k]);
      return is_ccw(p, pos(c), n) && is_ccw(ps, p, n);
    };
    // D of the ring edge (p, n) a flip would create (0 when it does not block).
    auto chord_d = [&](int p, int n) {
      if (p == dst || n == dst || is_ccw(pd, pos(p), pos(n))) return 0.0;
      return blocking_distance(ps, pd, pos(p), pos(n));
    };
    int flip_at = -1;
    for (const Workspace::Blocking& bl : w.blocking) {
      const int i = bl.index, j = (bl.index + 1) % k;
      double best = kInf;
      if (flippable(i)) {
        const double d = chord_d(w.poly[(i + k - 1) % k], w.poly[j]);
        if (d < best) { best = d; flip_at = i; }
      }
      if (flippable(j)) {
        const double d = chord_d(w.poly[i], w.poly[(j + 1) % k]);
        if (d < best) { best = d; flip_at = j; }
      }
      if (flip_at >= 0) break;
    }
    if (flip_at < 0) return false;
    w.flips.push_back({w.poly[(flip_at + k - 1) % k], w.poly[flip_at], w.poly[(flip_at + 1) % k]});
    w.poly.erase(w.poly.begin() + flip_at);
  }
}

// Collects into w.collected the points of the edges in w.star_records, those of the star of
// `src`, and returns those edges' cost. The points of the last call stand when it was for the
// same src and the plan has not changed since (the half-edges of one vertex share its star);
// src -1: collected afresh.
double Engine::collect_points(Workspace& w, int src) {
  if (src >= 0 && w.collected_src == src && w.collected_version == version_) return w.collected_cost;
  size_t total = 0;
  for (int r : w.star_records) total += records_[r].count;
  w.collected.resize(total);
  w.collected_record.resize(total);
  w.collected_x.resize(total);
  w.collected_y.resize(total);
  w.collected_cost = 0;
  size_t k = 0;
  for (int r : w.star_records) {
    const EdgeRecord& rec = records_[r];
    w.collected_cost += rec.cost();
    const Sample* run = samples_.data() + rec.first;
    for (int j = 0; j < rec.count; ++j, ++k) {
      w.collected[k] = rec.first + j;
      w.collected_record[k] = r;
      w.collected_x[k] = run[j].x;
      w.collected_y[k] = run[j].y;
    }
  }
  w.collected_src = src;
  w.collected_version = version_;
  return w.collected_cost;
}

// Simulates the collapse of src onto dst: fills the work area and gives delta, the change of
// the squared total cost. Returns false when the collapse is not possible or not within tolerance.
// With `pending` (no bands): delta is only a lower bound of it, found before the edges are
// planned and lowered by a margin for rounding, and `pending` keeps what complete_collapse needs.
bool Engine::simulate_collapse(Workspace& w, int src, int dst, double& delta, PendingCollapse* pending) {
  collect_star(vh_[src], w.star);
  return simulate_in_star(w, src, dst, delta, pending);
}

// simulate_collapse with src's star already in w.star (and the triangulation unchanged since).
bool Engine::simulate_in_star(Workspace& w, int src, int dst, double& delta, PendingCollapse* pending) {
  if (!pending) ++w.simulations;
  const int k = static_cast<int>(w.star.ring.size());
  w.poly.resize(k);
  int j = -1;
  for (int i = 0; i < k; ++i) {
    w.poly[i] = w.star.ring[i]->info();
    if (w.poly[i] == dst) j = i;
  }
  if (j < 0) return false;
  // The edges of the star: spokes and ring edges (the ring edges stay in the region).
  w.region.clear();
  w.star_records.clear();
  for (int i = 0; i < k; ++i) {
    FaceHandle f = w.star.faces[i];
    const int c = w.star.at[i];
    for (int r : {f->info()[Triangulation::cw(c)], f->info()[c]}) w.star_records.push_back(r);
    w.region.push_back({w.poly[i], w.poly[(i + 1) % k], f->info()[c]});
  }
  w.flips.clear();
  if (!make_collapsible(w, src, dst)) {
    ++w.blocked;
    return false;
  }
  w.moved = -1;
  const double old_cost = collect_points(w, src);
  // The new triangles: those the flips left outside, then the fan from dst.
  w.triangles.clear();
  for (const auto& t : w.flips) {
    w.triangles.push_back({{vh_[t[0]], vh_[t[1]], vh_[t[2]]}});
    w.region.push_back({t[0], t[2], -1});  // the chord the flip created
  }
  const int m = static_cast<int>(w.poly.size());
  int jd = static_cast<int>(std::find(w.poly.begin(), w.poly.end(), dst) - w.poly.begin());
  for (int i = 0; i < m; ++i) {
    const int a = w.poly[i], b = w.poly[(i + 1) % m];
    if (a != dst && b != dst) w.triangles.push_back({{vh_[dst], vh_[a], vh_[b]}});
    if (i != jd && i != (jd + 1) % m && i != (jd + m - 1) % m) w.region.push_back({dst, a, -1});
  }
  if (pending) {
    if (!assign_region(w)) {
      ++w.tolerance_rejections;
      return false;
    }
    const double bound = region_bound(w);
    delta = bound - old_cost - 1e-6 * (std::abs(bound) + std::abs(old_cost));
    pending->region = w.region;
    pending->assign = w.assign;
    pending->collected = w.collected;
    pending->old_cost = old_cost;
    return true;
  }
  bool ok = true;
  const double new_cost = evaluate_region(w, ok);
  if (!ok) {
    ++w.tolerance_rejections;
    return false;
  }
  delta = new_cost - old_cost;
  return true;
}

// Completes a simulation that simulate_collapse bounded: plans the edges, gives the delta.
bool Engine::complete_collapse(Workspace& w, PendingCollapse& pending, double& delta) {
  ++w.simulations;
  bool ok = true;
  const double new_cost = plan_region(w, pending.region, pending.assign, pending.collected, ok);
  if (!ok) {
    ++w.tolerance_rejections;
    return false;
  }
  delta = new_cost - pending.old_cost;
  return true;
}

// Simulates every collapse of candidates_, on several threads when stars hold enough points to
// pay for it. The results do not depend on the thread count. Without bands, a cheap lower bound
// of every candidate's delta comes first; then the candidates are simulated in full in the order
// of their bounds, until the next bound exceeds the best delta found: those left cannot be the
// best (nor tie with it), so the choice is the same as if all had been simulated.
void Engine::simulate_candidates() {
  // Those that failed before with nothing changed near them fail again: not simulated.
  todo_.clear();
  for (int i = 0; i < static_cast<int>(candidates_.size()); ++i) {
    Candidate& c = candidates_[i];
    c.ok = false;
    c.pruned = false;
    if (known_to_fail(c.src, c.ring_index)) ++stats_.known_failures;
    else todo_.push_back(i);
  }
  const int n = static_cast<int>(todo_.size());
  // About four edges' points are reassigned per simulation.
  const double star_points = 4.0 * static_cast<double>(distinct_) / static_cast<double>(std::max<size_t>(1, dense_.size()));
  const bool by_target = !by_tolerance_;
  // Multiple-choice rounds by tolerance stay on one thread: most of their simulations stop at the
  // first edge that breaks the tolerance, the wake-ups cost more than that work, and one thread
  // keeps the winner's simulation for apply_collapse.
  const bool parallel = parallel_.threads() > 1 && distinct_ >= kParallelMinPoints &&
                        star_points >= kParallelStarPoints && (exhaustive_ || by_target);
  // What a pass over candidates does: simulations in full, bounded ones, or their completions.
  enum class Pass { Full, Bounded, Completion };
  auto each = [&](const std::vector<int>& which, Pass mode) {
    auto one = [&](int i, int t) {
      Candidate& c = candidates_[which[i]];
      if (mode == Pass::Full) c.ok = simulate_collapse(ws_[t], c.src, c.dst, c.delta);
      else if (mode == Pass::Bounded) c.ok = simulate_collapse(ws_[t], c.src, c.dst, c.bound, &pending_[which[i]]);
      else c.ok = complete_collapse(ws_[t], pending_[which[i]], c.delta);
    };
    const int k = static_cast<int>(which.size());
    if (parallel && k > 1) {
      parallel_.run(k, one);
      return;
    }
    // One thread, in full: the work area of the best so far (the first of the lowest delta, as
    // the callers choose) is set aside for apply_collapse.
    double best = kInf;
    for (int i = 0; i < k; ++i) {
      one(i, 0);
      const Candidate& c = candidates_[which[i]];
      if (mode != Pass::Full || !opt_.reuse_simulations || !c.ok || !(c.delta < best)) continue;
      best = c.delta;
      std::swap(ws_[0], winner_ws_);
      winner_ready_ = true;
      winner_src_ = c.src;
      winner_dst_ = c.dst;
    }
  };
  winner_ready_ = false;
  // Bounds first only to a vertex target, without tolerances: with them the candidates of
  // lowest bound often break the tolerance once planned, and the bounds cost more than the
  // planning they save.
  if (!opt_.prune_by_bounds || opt_.width_model != WidthModel::None || n < 3 || !by_target) {
    each(todo_, Pass::Full);
  } else {
    if (pending_.size() < candidates_.size()) pending_.resize(candidates_.size());
    each(todo_, Pass::Bounded);
    by_bound_.clear();
    for (int i : todo_)
      if (candidates_[i].ok) by_bound_.push_back(i);
    std::sort(by_bound_.begin(), by_bound_.end(), [&](int a, int b) {
      return candidates_[a].bound < candidates_[b].bound || (candidates_[a].bound == candidates_[b].bound && a < b);
    });
    double best = kInf;
    size_t next = 0;
    // Two at a time whatever the thread count, so that the counters do not depend on it.
    constexpr size_t batch = 2;
    for (;;) {
      batch_.clear();
      while (next < by_bound_.size() && batch_.size() < batch && !(candidates_[by_bound_[next]].bound > best))
        batch_.push_back(by_bound_[next++]);
      if (batch_.empty()) break;
      each(batch_, Pass::Completion);
      for (int i : batch_)
        if (candidates_[i].ok) best = std::min(best, candidates_[i].delta);
    }
    for (size_t k = next; k < by_bound_.size(); ++k) {
      Candidate& c = candidates_[by_bound_[k]];
      c.ok = false;
      c.pruned = true;
    }
    ws_[0].pruned += by_bound_.size() - next;
  }
  for (int i : todo_)
    if (!candidates_[i].ok && !candidates_[i].pruned) remember_failure(candidates_[i].src, candidates_[i].ring_index);
}

bool Engine::known_to_fail(int src, int ring_index) const {
  return ring_index < 64 && failed_at_[src] >= changed_at_[src] && ((failed_mask_[src] >> ring_index) & 1);
}

void Engine::remember_failure(int src, int ring_index) {
  if (ring_index >= 64) return;
  if (failed_at_[src] < changed_at_[src]) failed_mask_[src] = 0;
  failed_at_[src] = epoch_;
  failed_mask_[src] |= uint64_t{1} << ring_index;
}

bool Engine::apply_collapse(int src, int dst) {
  double delta;
  Workspace& w = ws_[0];
  if (winner_ready_ && src == winner_src_ && dst == winner_dst_) {
    // Simulated in the last round, with nothing committed since: its work area is the one.
    std::swap(w, winner_ws_);
    ++w.simulations;  // counted as before, when it was simulated again here
  } else if (!simulate_collapse(w, src, dst, delta)) {
    return false;
  }
  winner_ready_ = false;
  // Before the star goes: the vertices whose best collapse this may change (Fig. 3.4, right),
  // that is dst, the ring, and the vertices beyond the ring edges; and the old spokes' records.
  collect_affected(src);
  dead_records_.clear();
  for (size_t i = 0; i < w.star.faces.size(); ++i)
    dead_records_.push_back(w.star.faces[i]->info()[Triangulation::cw(w.star.at[i])]);
  auto record_for = [&](VertexHandle a, VertexHandle b) {
    const int ia = a->info(), ib = b->info();
    for (RegionEdge& e : w.region)
      if ((e.a == ia && e.b == ib) || (e.a == ib && e.b == ia)) {
        if (e.record < 0) e.record = new_record(e.a, e.b);
        return e.record;
      }
    throw std::logic_error("otvec: apply_collapse: a new edge is missing from the region");
  };
  replace_star(dt_.tds(), vh_[src], w.star, w.triangles, record_for, replace_scratch_);
  for (int r : dead_records_) free_record(r);
  for (RegionEdge& e : w.region)
    if (e.record < 0) throw std::logic_error("otvec: apply_collapse: a region edge is in no triangle");
  commit_region(w);
  stats_.flips += w.flips.size();
  ++stats_.collapses;
  alive_[src] = 0;
  vh_[src] = VertexHandle();
  const int p = dense_pos_[src];
  dense_[p] = dense_.back();
  dense_pos_[dense_[p]] = p;
  dense_.pop_back();
  dense_pos_[src] = -1;
  if (exhaustive_) heap_.remove(src);
  return true;
}

} // namespace otvec::detail
