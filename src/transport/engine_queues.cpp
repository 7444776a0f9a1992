// The priority queues (Sec. 3.6.2): multiple choice, its batches, and the exhaustive queue.
#include "transport/engine_internal.h"

namespace otvec::detail {


// A random number below n from a splitmix64 stream (state advanced).
static size_t random_below(uint64_t& state, size_t n) {
  uint64_t z = (state += 0x9e3779b97f4a7c15ull);
  z = (z ^ (z >> 30)) * 0xbf58476d1ce4e5b9ull;
  z = (z ^ (z >> 27)) * 0x94d049bb133111ebull;
  z ^= z >> 31;
  return static_cast<size_t>((static_cast<unsigned __int128>(z) * n) >> 64);
}

// A random half-edge from an alive vertex to a neighbour that is not a pin, its star left in w;
// below(n) draws a number in [0, n).
template <class Below>

bool Engine::pick_with(Workspace& w, Below&& below, int& src, int& dst, int& ring_index) const {
  if (dense_.empty()) return false;
  for (int tries = 0; tries < 8; ++tries) {
    src = dense_[below(dense_.size())];
    collect_star(vh_[src], w.star);
    ring_index = static_cast<int>(below(w.star.ring.size()));
    dst = w.star.ring[ring_index]->info();
    if (!is_pin(dst)) return true;
  }
  return false;
}

// Picks and simulates the candidates of the next batch_rounds multiple-choice rounds at once, on
// all threads, against the triangulation as it stands: each candidate has its own random stream
// (drawn from rng_ in order), so the picks do not depend on the thread count.
void Engine::simulate_batch() {
  const size_t k = opt_.sample_size;
  batch_next_ = 0;
  batch_epoch_ = epoch_;
  const size_t n = opt_.batch_rounds * k;
  batch_candidates_.assign(n, Candidate{-1, -1, -1, 0, false});
  batch_seeds_.resize(n);
  for (uint64_t& s : batch_seeds_) s = rng_();
  const size_t T = static_cast<size_t>(parallel_.threads());
  batch_best_ws_.resize(opt_.batch_rounds * T);
  batch_best_.assign(opt_.batch_rounds * T, -1);
  batch_compactions_ = compactions_;
  parallel_.run(static_cast<int>(n), [&](int i, int t) {
    Candidate& c = batch_candidates_[i];
    uint64_t state = batch_seeds_[i];
    auto below = [&state](size_t m) { return random_below(state, m); };
    if (!pick_with(ws_[t], below, c.src, c.dst, c.ring_index)) {
      c.src = -1;
      return;
    }
    if (known_to_fail(c.src, c.ring_index)) {
      c.pruned = true;  // (here: known to fail)
      return;
    }
    c.ok = simulate_in_star(ws_[t], c.src, c.dst, c.delta);  // (pick_with left src's star there)
    // A thread takes its candidates in increasing order: it keeps the first of its lowest.
    const size_t slot = (i / k) * T + t;
    if (!c.ok || !opt_.reuse_simulations) return;
    if (batch_best_[slot] >= 0 && !(c.delta < batch_candidates_[batch_best_[slot]].delta)) return;
    std::swap(ws_[t], batch_best_ws_[slot]);
    batch_best_[slot] = i;
  });
  for (const Candidate& c : batch_candidates_) {
    if (c.src < 0) continue;
    if (c.pruned) ++stats_.known_failures;
    else if (!c.ok) remember_failure(c.src, c.ring_index);
  }
}

// The best candidate of the batch's next round (src -1: none): those whose star changed since
// the batch was simulated are simulated again first, so the choice is the one their own round
// would make.
void Engine::best_of_batch_round(int& src, int& dst) {
  const size_t k = opt_.sample_size;
  double best = kInf;
  src = dst = -1;
  int best_i = -1;
  bool best_again = false;  // the best was simulated again here, its work area in winner_ws_
  for (size_t i = batch_next_ * k; i < (batch_next_ + 1) * k; ++i) {
    Candidate& c = batch_candidates_[i];
    if (c.src < 0 || !alive_[c.src] || !alive_[c.dst]) continue;
    const bool again = changed_at_[c.src] > batch_epoch_;
    if (again) c.ok = simulate_collapse(ws_[0], c.src, c.dst, c.delta);
    if (!c.ok || !(c.delta < best)) continue;
    best = c.delta;
    src = c.src;
    dst = c.dst;
    best_i = static_cast<int>(i);
    best_again = again;
    if (again && opt_.reuse_simulations) std::swap(ws_[0], winner_ws_);
  }
  // apply_collapse takes the winner's work area when it still stands: simulated again here, or
  // in the batch with its star unchanged since and the pool not compacted (its samples' places).
  winner_ready_ = false;
  if (best_i >= 0 && opt_.reuse_simulations) {
    if (best_again) {
      winner_ready_ = true;
    } else if (compactions_ == batch_compactions_) {
      const size_t T = static_cast<size_t>(parallel_.threads());
      for (size_t t = 0; t < T && !winner_ready_; ++t) {
        const size_t slot = batch_next_ * T + t;
        if (batch_best_[slot] != best_i) continue;
        std::swap(winner_ws_, batch_best_ws_[slot]);
        batch_best_[slot] = -1;
        winner_ready_ = true;
      }
    }
    winner_src_ = src;
    winner_dst_ = dst;
  }
  ++batch_next_;
}

// A random pick of the run's generator, into ws_[0].
bool Engine::pick_random(int& src, int& dst, int& ring_index) {
  auto below = [this](size_t n) { return std::uniform_int_distribution<size_t>(0, n - 1)(rng_); };
  return pick_with(ws_[0], below, src, dst, ring_index);
}

// Re-evaluates the best collapse out of v for the exhaustive queue.
// Marks v for evaluation again: now, or lazily when it reaches the top of the queue.
// A vertex that had no possible collapse goes in at the top, so that it is evaluated before the
// next collapse but once however often it was touched meanwhile.
void Engine::touch(int v) {
  if (!opt_.lazy_updates) return update_vertex(v);
  if (is_pin(v) || !alive_[v]) return;
  if (!heap_.contains(v)) {
    heap_.set(v, -kInf);
    if (by_tolerance_) fresh_.push_back(v);
  }
  dirty_[v] = 1;
}

// The best collapse out of v (its target, -1 when none is possible) and its delta, simulated
// on w alone: callable from any thread, each vertex on one (its failures are its own).
int Engine::best_collapse(Workspace& w, int v, double& delta) {
  collect_star(vh_[v], w.star);
  w.ring_ids.clear();
  for (VertexHandle u : w.star.ring) w.ring_ids.push_back(u->info());
  delta = kInf;
  int best = -1;
  for (int i = 0; i < static_cast<int>(w.ring_ids.size()); ++i) {
    const int u = w.ring_ids[i];
    if (is_pin(u)) continue;
    if (known_to_fail(v, i)) {
      ++w.known_failures;
      continue;
    }
    double d;
    if (!simulate_in_star(w, v, u, d)) remember_failure(v, i);  // (w.star stays v's)
    else if (d < delta) { delta = d; best = u; }
  }
  return best;
}

// Evaluates the vertices of fresh_ at once, on all threads, as update_vertex would one by one
// when each reached the top of the queue (they all would before the next collapse; the queue's
// order of equal keys is by id, so the order of evaluation does not matter).
void Engine::update_fresh() {
  fresh_best_.resize(fresh_.size());
  parallel_.run(static_cast<int>(fresh_.size()), [&](int i, int t) {
    const int v = fresh_[i];
    fresh_best_[i].target = is_pin(v) || !alive_[v] || !dirty_[v] ? -2 : best_collapse(ws_[t], v, fresh_best_[i].delta);
  });
  for (size_t i = 0; i < fresh_.size(); ++i) {
    const int v = fresh_[i];
    const Evaluation& e = fresh_best_[i];
    if (e.target == -2) continue;
    dirty_[v] = 0;
    if (e.target < 0) {
      heap_.remove(v);
    } else {
      best_target_[v] = e.target;
      heap_.set(v, e.delta);
    }
  }
  fresh_.clear();
}

void Engine::update_vertex(int v) {
  dirty_[v] = 0;
  if (is_pin(v) || !alive_[v]) return;
  Star& star = ws_[0].star;
  collect_star(vh_[v], star);
  candidates_.clear();
  for (int i = 0; i < static_cast<int>(star.ring.size()); ++i)
    if (!is_pin(star.ring[i]->info())) candidates_.push_back({v, star.ring[i]->info(), i, 0, false});
  simulate_candidates();
  double best = kInf;
  int best_w = -1;
  for (const Candidate& c : candidates_)
    if (c.ok && c.delta < best) { best = c.delta; best_w = c.dst; }
  if (best_w < 0) {
    heap_.remove(v);
    return;
  }
  best_target_[v] = best_w;
  heap_.set(v, best);
}

// Collects into affected_ the vertices whose best collapse may change with the star of
// `center` (which must be in w.star, its change in w.region): center, its ring and the vertices
// beyond its ring edges; called when that star changes, it also voids their remembered
// failures. A vertex beyond a ring edge that keeps its points (RegionEdge::kept) is left out:
// its own star, faces, positions and records, is all as it was.
void Engine::collect_affected(int center) {
  const Workspace& w = ws_[0];
  auto kept = [&](int record) {
    for (const RegionEdge& e : w.region)
      if (e.record == record) return e.kept;
    return false;
  };
  affected_.clear();
  if (++stamp_now_ == 0) { std::fill(stamp_.begin(), stamp_.end(), 0); stamp_now_ = 1; }
  auto add = [&](VertexHandle u) {
    const int id = u->info();
    if (id < 4 || !alive_[id] || stamp_[id] == stamp_now_) return;
    stamp_[id] = stamp_now_;
    affected_.push_back(id);
  };
  if (alive_[center] && stamp_[center] != stamp_now_ && center >= 4) {
    stamp_[center] = stamp_now_;
    affected_.push_back(center);
  }
  for (size_t i = 0; i < w.star.faces.size(); ++i) {
    add(w.star.ring[i]);
    if (opt_.trim_stencil && kept(w.star.faces[i]->info()[w.star.at[i]])) continue;
    FaceHandle o = w.star.faces[i]->neighbor(w.star.at[i]);
    add(o->vertex(o->index(w.star.faces[i])));
  }
  // Their neighbourhoods change: their remembered failures are void.
  ++epoch_;
  for (int v : affected_) changed_at_[v] = epoch_;
}

void Engine::switch_to_exhaustive() {
  exhaustive_ = true;
  exhaustive_since_ = Clock::now();
  stats_.exhaustive_from = dense_.size();
  heap_.resize(vh_.size());
  if (!by_tolerance_) {
    for (int v : std::vector<int>(dense_)) update_vertex(v);
    return;
  }
  fresh_.assign(dense_.begin(), dense_.end());
  for (int v : fresh_) dirty_[v] = 1;
  update_fresh();
}

bool Engine::relocation_active() const {
  if (opt_.relocate_every_step) return true;
  if (opt_.relocation_steps == 0) return false;
  if (target_ > 0) return dense_.size() <= target_ + opt_.relocation_steps;
  return exhaustive_;
}

} // namespace otvec::detail
