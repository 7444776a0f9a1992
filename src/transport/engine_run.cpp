// The run (Sec. 3.6.4) and the extraction of results (Sec. 3.5).
#include "transport/engine_internal.h"

namespace otvec::detail {


ReconstructResult Engine::run() {
  ReconstructResult out;
  by_tolerance_ = opt_.tolerance > 0 || opt_.tangential_tolerance > 0;
  auto t0 = Clock::now();
  build_initial_triangulation();
  stats_.seconds_triangulate = seconds_since(t0);

  // Levels, coarsest last; the target is the smallest count asked for.
  std::vector<size_t> levels = opt_.levels;
  if (opt_.target_vertices > 0) levels.push_back(opt_.target_vertices);
  target_ = levels.empty() ? 0 : *std::min_element(levels.begin(), levels.end());
  std::vector<size_t> pending(opt_.levels.begin(), opt_.levels.end());
  std::sort(pending.begin(), pending.end(), std::greater<>());
  pending.erase(std::unique(pending.begin(), pending.end()), pending.end());
  std::vector<std::pair<size_t, Reconstruction>> snapshots;
  const size_t stop_at = opt_.target_vertices;  // 0: until no collapse is within tolerance

  auto t1 = Clock::now();
  const size_t initial = dense_.size();
  const size_t expected = initial > stop_at ? initial - stop_at : 0;
  auto take_levels = [&]() {
    while (!pending.empty() && dense_.size() <= pending.front()) {
      auto te = Clock::now();
      snapshots.push_back({pending.front(), extract(pending.front())});
      stats_.seconds_extract += seconds_since(te);
      pending.erase(pending.begin());
    }
  };
  take_levels();
  if (opt_.sample_size == 0 || (target_ > 0 && dense_.size() <= kExhaustivePerTarget * target_)) switch_to_exhaustive();
  // The share of multiple-choice rounds that find a collapse, as a moving average: once it is
  // low, random picks waste their simulations and the exhaustive queue takes over.
  double success_rate = 1;
  size_t next_report = 0;
  std::vector<int> ring_ids;
  // Multiple choice by tolerance goes by batches of rounds (simulate_batch); to a vertex target,
  // a round at a time, its candidates bounded first.
  if (opt_.batch_rounds == 0) opt_.batch_rounds = distinct_ > kBatchMinPoints ? kBatchRounds : 1;
  const bool batched = opt_.batch_rounds > 1 && opt_.sample_size > 0 && by_tolerance_;
  while (dense_.size() > stop_at) {
    int src = -1, dst = -1;
    if (!exhaustive_) {
      if (batched) {
        if (batch_candidates_.empty() || batch_next_ == opt_.batch_rounds) simulate_batch();
        best_of_batch_round(src, dst);
      } else {
        candidates_.clear();
        for (size_t s = 0; s < opt_.sample_size; ++s) {
          int u, w, i;
          if (pick_random(u, w, i)) candidates_.push_back({u, w, i, 0, false});
        }
        simulate_candidates();
        double best = kInf;
        for (const Candidate& c : candidates_)
          if (c.ok && c.delta < best) { best = c.delta; src = c.src; dst = c.dst; }
      }
      if (src < 0) {
        success_rate *= 1 - kRateWindow;
        if (success_rate < kMinSuccessRate) switch_to_exhaustive();
        continue;
      }
      success_rate = (1 - kRateWindow) * success_rate + kRateWindow;
    } else {
      // Lazy updates: a vertex whose neighbourhood changed is evaluated again only when it
      // reaches the top (its old key standing in meanwhile).
      if (!fresh_.empty()) update_fresh();
      while (!heap_.empty() && dirty_[heap_.top()]) update_vertex(heap_.top());
      if (heap_.empty()) break;
      src = heap_.top();
      dst = best_target_[src];
    }
    if (!apply_collapse(src, dst)) {
      // A stale choice (only the exhaustive queue can hold one): evaluate it again.
      if (exhaustive_) update_vertex(src);
      continue;
    }
    // The vertices of the old ring are N_{i,1}; their neighbourhoods make the update stencil.
    ring_ids.clear();
    for (VertexHandle u : ws_[0].star.ring) ring_ids.push_back(u->info());
    if (exhaustive_) {
      for (int v : affected_) touch(v);  // (touch never collects)
    }
    if (relocation_active()) relocate_in_order(ring_ids, false, exhaustive_, false);
    if (opt_.validate) check_validity();
    if (!exhaustive_ && target_ > 0 && dense_.size() <= kExhaustivePerTarget * target_) switch_to_exhaustive();
    take_levels();
    if (opt_.progress && stats_.collapses >= next_report) {
      opt_.progress(stats_.collapses, expected);
      next_report = stats_.collapses + std::max<size_t>(1, expected / 200);
    }
  }
  // A few rounds of relocation of every vertex at the end (each move lowers the cost).
  if (opt_.relocation_steps > 0 || opt_.relocate_every_step) {
    for (size_t round = 0; round < opt_.final_relocation_rounds; ++round)
      if (relocate_in_order(dense_, true, false, true) == 0) break;
  }
  if (opt_.progress) opt_.progress(stats_.collapses, expected);
  auto count = [&](const Workspace& w) {
    stats_.simulations += w.simulations;
    stats_.blocked += w.blocked;
    stats_.tolerance_rejections += w.tolerance_rejections;
    stats_.pruned += w.pruned;
    stats_.known_failures += w.known_failures;
  };
  for (const Workspace& w : ws_) count(w);
  count(winner_ws_);  // the work areas trade places with it and with those of batches
  for (const Workspace& w : batch_best_ws_) count(w);
  for (const Workspace& w : relocation_ws_) count(w);
  stats_.seconds_simplify = seconds_since(t1);
  if (exhaustive_) stats_.seconds_exhaustive = seconds_since(exhaustive_since_);

  auto te = Clock::now();
  out.result = extract(opt_.target_vertices);
  out.result.complete = dense_.size() <= opt_.target_vertices || opt_.target_vertices == 0;
  for (size_t level : opt_.levels) {
    auto it = std::find_if(snapshots.begin(), snapshots.end(), [&](const auto& s) { return s.first == level; });
    if (it != snapshots.end()) {
      out.levels.push_back(it->second);
    } else {
      Reconstruction r = extract(level);
      r.complete = false;
      out.levels.push_back(std::move(r));
    }
  }
  stats_.seconds_extract += seconds_since(te);
  out.stats = stats_;
  return out;
}

// --- Results (Sec. 3.5) ------------------------------------------------------------------------

Reconstruction Engine::extract(size_t target) {
  Reconstruction res;
  res.target = target;
  res.total_mass = total_mass_;
  std::vector<int> index(vh_.size(), -1);
  for (int v : dense_) {
    index[v] = static_cast<int>(res.vertices.size());
    res.vertices.push_back({pos(v).x(), pos(v).y()});
  }
  res.vertex_mass.assign(res.vertices.size(), 0);
  double normal = 0, tangential = 0;
  std::vector<int> degree(res.vertices.size(), 0);
  for (const EdgeRecord& rec : records_) {
    if (!rec.used) continue;
    if (rec.solid) {
      const EdgeCost c = plan_record(ws_[0], rec).edge;
      normal += c.normal;
      tangential += c.tangential;
      ResultEdge e;
      e.a = index[rec.a];
      e.b = index[rec.b];
      e.mass = c.mass;
      e.normal = c.normal;
      e.tangential = c.tangential;
      e.width = c.width > 0 ? c.width : c.ink_width;
      const double len = std::sqrt(CGAL::to_double(CGAL::squared_distance(pos(rec.a), pos(rec.b))));
      e.relevance = relevance(c, len);
      if (e.relevance < opt_.relevance) {
        res.filtered_edges.push_back(e);
      } else {
        res.edges.push_back(e);
        degree[e.a]++;
        degree[e.b]++;
      }
      continue;
    }
    normal += rec.squared_cost;
    if (rec.count == 0) continue;
    const Point pa = pos(rec.a), pb = pos(rec.b);
    for (int s = rec.first; s < rec.first + rec.count; ++s) {
      const Sample& q = samples_[s];
      const double da = is_pin(rec.a) ? kInf : distance2(q.x, q.y, pa);
      const double db = is_pin(rec.b) ? kInf : distance2(q.x, q.y, pb);
      res.vertex_mass[index[da <= db ? rec.a : rec.b]] += q.m;
    }
  }
  if (opt_.component_relevance > 0) drop_weak_components(res, degree);
  for (size_t v = 0; v < res.vertices.size(); ++v)
    if (res.vertex_mass[v] > 0 && degree[v] == 0) res.isolated.push_back({res.vertices[v], res.vertex_mass[v]});
  res.normal_cost = std::sqrt(normal);
  res.tangential_cost = std::sqrt(tangential);
  res.cost = std::sqrt(normal + tangential);
  res.complete = dense_.size() <= target || target == 0;
  if (opt_.keep_triangulation) {
    // Every finite edge carries a record: in record order (not CGAL's address-dependent one).
    for (const EdgeRecord& rec : records_) {
      if (!rec.used || rec.solid) continue;
      const Point a = pos(rec.a), b = pos(rec.b);
      res.ghost_edges.push_back({{a.x(), a.y()}, {b.x(), b.y()}});
    }
  }
  return res;
}

// Outliers chained by short edges (specks): a connected component of kept edges none of whose
// edges reaches the relevance threshold carries no line; its edges move to the filtered ones,
// unless it holds kComponentShare of the edges' mass (a short stroke of a small drawing, an icon:
// relevance grows with a stroke's length over its width, whatever its share of the ink), or the
// caller's keep_component keeps it (a faint line lying on ink all along).
void Engine::drop_weak_components(Reconstruction& res, std::vector<int>& degree) const {
  const int nv = static_cast<int>(res.vertices.size());
  std::vector<int> parent(nv);
  std::iota(parent.begin(), parent.end(), 0);
  auto find = [&](int v) {
    while (parent[v] != v) v = parent[v] = parent[parent[v]];
    return v;
  };
  for (const ResultEdge& e : res.edges) parent[find(e.a)] = find(e.b);
  std::vector<double> best(nv, 0), mass(nv, 0);
  double total = 0;
  for (const ResultEdge& e : res.edges) {
    best[find(e.a)] = std::max(best[find(e.a)], e.relevance);
    mass[find(e.a)] += e.mass;
    total += e.mass;
  }
  std::vector<char> keep(nv, 0);
  for (int v = 0; v < nv; ++v)
    keep[v] = find(v) == v && (best[v] >= opt_.component_relevance || mass[v] >= kComponentShare * total);
  if (opt_.keep_component) {
    std::vector<std::vector<std::pair<Vec2, Vec2>>> weak(nv);
    for (const ResultEdge& e : res.edges)
      if (!keep[find(e.a)]) weak[find(e.a)].push_back({res.vertices[e.a], res.vertices[e.b]});
    for (int v = 0; v < nv; ++v)
      if (!weak[v].empty()) keep[v] = opt_.keep_component(weak[v]);
  }
  std::vector<ResultEdge> kept;
  for (const ResultEdge& e : res.edges) {
    if (keep[find(e.a)]) {
      kept.push_back(e);
    } else {
      res.filtered_edges.push_back(e);
      degree[e.a]--;
      degree[e.b]--;
    }
  }
  res.edges.swap(kept);
}

void Engine::check_validity() const {
  const Triangulation& t = dt_;
  if (!t.is_valid()) throw std::logic_error("otvec: the triangulation is no longer valid");
  for (auto f = dt_.finite_faces_begin(); f != dt_.finite_faces_end(); ++f)
    if (!is_ccw(f->vertex(0)->point(), f->vertex(1)->point(), f->vertex(2)->point()))
      throw std::logic_error("otvec: a face is not counterclockwise");
}

} // namespace otvec::detail
