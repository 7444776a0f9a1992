// Vertex relocation (Sec. 3.4): the closed-form optimum of a vertex, evaluated and committed.
#include "transport/engine_internal.h"

namespace otvec::detail {


// v* minimizing the normal cost of v's star under the current assignment (closed form of Sec. 3.4).
bool Engine::optimal_position(const Workspace& w, int v, Vec2& out) const {
  const Point pv = pos(v);
  double nx = 0, ny = 0, den = 0;
  for (size_t i = 0; i < w.star.faces.size(); ++i) {
    const int r = w.star.faces[i]->info()[Triangulation::cw(w.star.at[i])];  // spoke (v, ring[i])
    const EdgeRecord& rec = records_[r];
    const int b = w.star.ring[i]->info();
    const Point pb = pos(b);
    for (int s = rec.first; s < rec.first + rec.count; ++s) {
      const Sample& q = samples_[s];
      if (!rec.solid) {
        // Points sent to v: Eq. 2.3.
        if (is_pin(b) || distance2(q.x, q.y, pv) <= distance2(q.x, q.y, pb)) {
          nx += q.m * q.x; ny += q.m * q.y; den += q.m;
        }
        continue;
      }
      // q's projection is (1 - lambda) v + lambda b.
      const double ex = pb.x() - pv.x(), ey = pb.y() - pv.y();
      const double len2 = ex * ex + ey * ey;
      double lambda = len2 > 0 ? ((q.x - pv.x()) * ex + (q.y - pv.y()) * ey) / len2 : 0;
      lambda = std::clamp(lambda, 0.0, 1.0);
      const double w = q.m * (1 - lambda);
      nx += w * (q.x - lambda * pb.x());
      ny += w * (q.y - lambda * pb.y());
      den += w * (1 - lambda);
    }
  }
  if (!(den > 0)) return false;
  out = {nx / den, ny / den};
  return std::isfinite(out.x) && std::isfinite(out.y);
}

// Whether moving v to v* (or part of the way) lowers its star's cost, v* in the kernel of its
// ring (Sec. 3.4): then w holds the evaluated star, w.moved = v and w.moved_to where it goes.
// Leaves the triangulation as it is: callable from any thread.
bool Engine::evaluate_relocation(Workspace& w, int v) {
  if (is_pin(v) || !alive_[v]) return false;
  collect_star(vh_[v], w.star);
  Vec2 target;
  if (!optimal_position(w, v, target)) return false;
  const Point old = pos(v);
  const int k = static_cast<int>(w.star.ring.size());
  w.region.clear();
  w.star_records.clear();
  for (int i = 0; i < k; ++i) {
    FaceHandle f = w.star.faces[i];
    const int c = w.star.at[i];
    const int spoke = f->info()[Triangulation::cw(c)], ring = f->info()[c];
    w.star_records.push_back(spoke);
    w.star_records.push_back(ring);
    w.region.push_back({v, w.star.ring[i]->info(), spoke});
    w.region.push_back({w.star.ring[i]->info(), w.star.ring[(i + 1) % k]->info(), ring});
  }
  w.moved = -1;
  const double old_cost = collect_points(w, -1);
  // v*, then closer to v when the normal-cost optimum does not lower the whole cost (the
  // tangential part and the reassignment are not in the closed form).
  for (double step : {1.0, 0.5, 0.25}) {
    const Point moved(old.x() + step * (target.x - old.x()), old.y() + step * (target.y - old.y()));
    if (moved == old) return false;
    bool in_kernel = true;
    for (int i = 0; i < k && in_kernel; ++i)
      in_kernel = is_ccw(moved, w.star.ring[i]->point(), w.star.ring[(i + 1) % k]->point());
    if (!in_kernel) continue;
    w.moved = v;
    w.moved_to = moved;
    bool ok = true;
    const double new_cost = evaluate_region(w, ok);
    if (ok && new_cost < old_cost) return true;
  }
  w.moved = -1;
  return false;
}

// Moves w.moved where evaluate_relocation found it should go; w must be ws_[0].
void Engine::commit_relocation(Workspace& w) {
  const int v = w.moved;
  vh_[v]->set_point(w.moved_to);
  w.moved = -1;
  commit_region(w);
  collect_affected(v);
  ++stats_.relocations;
}

// Relocates the vertices of `order` one after another (those whose last attempt failed with
// their neighbourhood the same since left out when `skip_unchanged`; the exhaustive queue
// touched around each move when `touch_queue`). With `in_blocks`, blocks of them are evaluated
// at once on all threads against the triangulation as it stands, then taken in order: one whose
// neighbourhood a move of its block changed (or after a compaction of the pool) is evaluated
// again, so the moves are those of one vertex at a time. (Not for a ring: its vertices are each
// other's neighbours, so a move voids the next one's evaluation.) Returns how many moved.
size_t Engine::relocate_in_order(const std::vector<int>& order, bool skip_unchanged, bool touch_queue, bool in_blocks) {
  const size_t T = static_cast<size_t>(parallel_.threads());
  const size_t block = T > 1 && in_blocks ? kRelocationBlock : 1;
  const size_t used = std::min(block, order.size());  // work areas grow to the stars they see
  if (relocation_ws_.size() < used) relocation_ws_.resize(used);
  relocation_ok_.resize(used);
  auto stays = [&](int v) { return skip_unchanged && relocation_failed_at_[v] > changed_at_[v]; };
  size_t moved = 0;
  for (size_t b0 = 0; b0 < order.size(); b0 += block) {
    const size_t n = std::min(block, order.size() - b0);
    const uint64_t epoch = epoch_;
    const size_t compactions = compactions_;
    if (n > 1) {
      parallel_.run(static_cast<int>(n), [&](int i, int) {
        const int v = order[b0 + i];
        relocation_ok_[i] = !stays(v) && evaluate_relocation(relocation_ws_[i], v);
      });
    }
    for (size_t i = 0; i < n; ++i) {
      const int v = order[b0 + i];
      if (stays(v)) continue;
      bool ok;
      if (n > 1 && changed_at_[v] <= epoch && compactions_ == compactions) {
        ok = relocation_ok_[i];
        if (ok) std::swap(ws_[0], relocation_ws_[i]);
      } else {
        ok = evaluate_relocation(ws_[0], v);
      }
      if (!ok) {
        if (skip_unchanged) relocation_failed_at_[v] = epoch_ + 1;
        continue;
      }
      commit_relocation(ws_[0]);
      ++moved;
      if (touch_queue)
        for (int u : affected_) touch(u);  // collected by commit_relocation
    }
  }
  return moved;
}

} // namespace otvec::detail
