// Acute forks: the junction moves to where the arms' courses meet.
#include "tidy/tidy_graph.h"

namespace otvec::tidy_detail {

constexpr double kForkReach = 4;    // ... whose junction moves at most this many stroke widths down its stem
constexpr double kForkNear = 1.5;   // an arm's course runs through its points this many stroke widths along it
constexpr double kForkFar = 5;      // ... and this many

// Closes acute forks where they meet: where two arms of a junction of degree 3 meet at under 60
// degrees, the ink between them is a blob whose centreline forks late, so the junction sits up
// to a few stroke widths short of where the arms' straight courses meet, on the third branch
// (the stem). The junction moves down its stem to that meeting point when the point is on the
// stem (within half its width), the arms' new last edges run over ink all the way and nothing
// would cross. Needs the ink mask.
size_t Graph::close_forks() {
  if (!on_ink_) return 0;
  size_t done = 0;
  for (size_t ji = 0; ji < r_.vertices.size(); ++ji) {
    const int j = static_cast<int>(ji);
    if (degree(j) != 3) continue;
    for (int si = 0; si < 3; ++si) {
      const int stem = inc_[j][si];
      const int s1 = other(stem, j);
      const double ws = width(stem);
      // Each arm's straight course: the line through its points 1.5 and 5 stroke widths from the
      // junction along it (or its end, if nearer); its vertices nearer than the first point bend
      // into the junction's blob and go, if they lie within half a width of the new last edge.
      struct Arm {
        int start = -1;          // the first vertex kept, 1.5 widths along or more
        std::vector<int> bent;   // the vertices between the junction and `start`
        std::vector<int> edges;  // the edges from the junction to `start`
        Vec2 near, dir;          // the course: its point nearer the junction, and towards it
      } arm[2];
      bool ok = true;
      for (int k = 0, a = 0; k < 3 && ok; ++k) {
        if (k == si) continue;
        const Walk w = walk_from_edge(j, inc_[j][k], 2 * kForkFar * max_width_);
        Arm& m = arm[a++];
        std::vector<int> chain{j};
        for (int v : w.inner) chain.push_back(v);
        chain.push_back(w.end);
        double wa = 0;
        for (int e : w.edges) wa = std::max(wa, std::min(width(e), ws));
        const double l1 = kForkNear * wa, l2 = kForkFar * wa;
        // The points at arc lengths l1 and l2 (l2 clamped to the chain's end).
        double arc = 0;
        Vec2 p1{}, p2{};
        bool have1 = false, have2 = false;
        for (size_t i = 0; i + 1 < chain.size() && !have2; ++i) {
          const Vec2 q0 = pos(chain[i]), q1 = pos(chain[i + 1]);
          const double len = dist(q0, q1);
          auto at = [&](double l) { const double t = len > 0 ? (l - arc) / len : 0; return Vec2{q0.x + t * (q1.x - q0.x), q0.y + t * (q1.y - q0.y)}; };
          if (!have1 && arc + len >= l1) { p1 = at(l1); have1 = true; }
          if (have1 && arc + len >= l2) { p2 = at(l2); have2 = true; }
          if (!have1) {
            m.edges.push_back(w.edges[i]);
            if (i + 1 < chain.size() - 1) m.bent.push_back(chain[i + 1]);
          } else if (m.start < 0) {
            m.edges.push_back(w.edges[i]);
            m.start = chain[i + 1];
          }
          arc += len;
        }
        if (!have2 && have1) p2 = pos(chain.back()), have2 = dist(p1, p2) >= wa;
        const double len = dist(p1, p2);
        if (!have1 || !have2 || m.start < 0 || !(len > 0)) { ok = false; break; }
        m.near = p1;
        m.dir = {(p1.x - p2.x) / len, (p1.y - p2.y) / len};
      }
      if (!ok) continue;
      // Three separate chains (no triangle through the junction), so that the moves make no
      // doubled edge.
      for (const Arm& m : arm) {
        ok = ok && m.start != s1 && std::find(m.bent.begin(), m.bent.end(), s1) == m.bent.end();
        for (int f : inc_[m.start])
          ok = ok && (other(f, m.start) != j || std::find(m.edges.begin(), m.edges.end(), f) != m.edges.end());
      }
      // (and no loop: neither arm comes back to the junction or meets the other)
      for (const Arm& m : arm) ok = ok && m.start != j;
      for (int v : arm[0].bent) ok = ok && v != arm[1].start && std::find(arm[1].bent.begin(), arm[1].bent.end(), v) == arm[1].bent.end();
      for (int v : arm[1].bent) ok = ok && v != arm[0].start;
      if (!ok || arm[0].start == arm[1].start) continue;
      // Acute: the arms' courses within 60 degrees of each other.
      if (arm[0].dir.x * arm[1].dir.x + arm[0].dir.y * arm[1].dir.y < kForkCos) continue;
      // Where the two courses meet, ahead of both.
      const Vec2 n0 = arm[0].near, n1 = arm[1].near, d0 = arm[0].dir, d1 = arm[1].dir;
      // (Nearly parallel courses, under 15 degrees apart, are strands of one stroke, not a fork.)
      double t0 = 0, t1 = 0;
      if (!lines_meet(n0, d0, n1, d1, kCornerSine, t0, t1)) continue;
      if (t0 < 0 || t1 < 0) continue;
      const Vec2 x{n0.x + t0 * d0.x, n0.y + t0 * d0.y};
      // On the stem, beyond the junction by half a width to a few widths: the stem's vertices
      // passed (or within a quarter width of the new place) go, if they lie within half a width of
      // the stem's course from the junction.
      const Walk sw = walk_from_edge(j, stem, kForkReach * ws);
      std::vector<int> schain{j};
      for (int v : sw.inner) schain.push_back(v);
      schain.push_back(sw.end);
      size_t seg = 0;
      Vec2 p{};
      double best = std::numeric_limits<double>::infinity();
      for (size_t i = 0; i + 1 < schain.size(); ++i) {
        const Vec2 q = closest_on_segment(pos(schain[i]), pos(schain[i + 1]), x).first;
        if (dist(q, x) < best) best = dist(q, x), p = q, seg = i;
      }
      if (best > 0.5 * ws || dist(p, pos(j)) < 0.5 * ws || dist(p, pos(j)) > kForkReach * ws) continue;
      if (dist(p, pos(schain[seg + 1])) < 0.25 * ws) ++seg;  // that vertex goes too
      if (seg + 1 >= schain.size() || dist(p, pos(schain[seg + 1])) < 0.25 * ws) continue;
      std::vector<int> passed(schain.begin() + 1, schain.begin() + 1 + seg);
      const int s_next = schain[seg + 1];
      bool straight = s_next != j;
      for (int v : passed) straight = straight && dist_to_segment(pos(j), p, pos(v)) <= 0.5 * ws;
      for (const Arm& m : arm)
        for (size_t i = 1; i <= seg + 1; ++i)
          straight = straight && schain[i] != m.start && std::find(m.bent.begin(), m.bent.end(), schain[i]) == m.bent.end();
      if (!straight) continue;
      // The arms' new last edges, from where their courses start, over ink and crossing nothing.
      std::vector<int> mine(sw.edges.begin(), sw.edges.begin() + seg + 1);
      for (const Arm& m : arm) mine.insert(mine.end(), m.edges.begin(), m.edges.end());
      bool clear = !crosses(p, pos(s_next), j, s_next, mine);
      for (const Arm& m : arm) {
        clear = clear && over_ink(m.near, p) && !crosses(pos(m.start), p, m.start, j, mine);
        for (int v : m.bent) clear = clear && dist_to_segment(pos(m.start), p, pos(v)) <= 0.5 * ws;
      }
      if (!clear) continue;
      for (const Arm& m : arm)
        for (int v : m.bent) remove_degree2(v);
      for (int v : passed) remove_degree2(v);
      move_vertex(j, p);
      ++done;
      break;
    }
  }
  return done;
}

} // namespace otvec::tidy_detail
