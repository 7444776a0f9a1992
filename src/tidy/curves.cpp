// Given the ink: rounded bends become two vertices, and edges that cut across a curve are split at it.
#include "tidy/tidy_graph.h"

namespace otvec::tidy_detail {

// Splits, at the ink, the edges next to a vertex of degree 2 turning moderately, where the ink
// beside the edge's middle lies off it (TidyOptions::curve_offset).
// Rounds the bends the ink rounds: a vertex of degree 2 turning by bend_min_turn to
// curve_max_turn degrees, whose ink crosses the bisector inside the turn, over curve_offset
// from the vertex (a polygon's vertex cutting across a rounded bend, not a sharp corner), gives
// way to the chord between the two points where a circle through that crossing touches its
// edges. One turn becomes two of half the angle, on the curve's own scale. Where the crossing
// is inside by less, the vertex moves there, onto the ink's centreline (the engine's vertex of
// chords around a bend sits outside it, and its turn reads sharper than the ink's).
size_t Graph::round_bends(std::span<const WeightedPoint> ink, const PointGrid& grid, size_t& settled) {
  const double cos_min = std::cos(o_.bend_min_turn * M_PI / 180), cos_max = std::cos(o_.curve_max_turn * M_PI / 180);
  size_t done = 0;
  const size_t nv = r_.vertices.size();
  for (size_t vi = 0; vi < nv; ++vi) {
    const int v = static_cast<int>(vi);
    if (degree(v) != 2) continue;
    const int ea = inc_[v][0], eb = inc_[v][1];
    const int ia = other(ea, v), ib = other(eb, v);
    const Vec2 p = pos(v), a = pos(ia), b = pos(ib);
    const double la = dist(a, p), lb = dist(p, b);
    if (la <= 0 || lb <= 0 || ia == ib) continue;
    const Vec2 ua{(a.x - p.x) / la, (a.y - p.y) / la}, ub{(b.x - p.x) / lb, (b.y - p.y) / lb};
    const double c = -(ua.x * ub.x + ua.y * ub.y);  // cosine of the turn
    if (!(c < cos_min && c > cos_max)) continue;
    // Inward along the bisector: where the ink's centreline crosses it.
    double nx = ua.x + ub.x, ny = ua.y + ub.y;
    const double nl = std::hypot(nx, ny);
    if (nl <= 0) continue;
    nx /= nl, ny /= nl;
    // The ink's points within `strip` of the bisector (a sharp corner's own two legs read
    // there as lying 0.5 strip tan(half the turn) inside on average).
    const double w = std::max(width(ea), width(eb)), reach = 0.5 * w + 2.0, strip = 0.5;
    double mass = 0, depth = 0;
    grid.around({p.x - reach, p.y - reach}, {p.x + reach, p.y + reach}, [&](int k) {
      const WeightedPoint& q = ink[k];
      const double dx = q.x - p.x, dy = q.y - p.y;
      const double along = dx * nx + dy * ny, across = -dx * ny + dy * nx;
      if (std::abs(across) > strip || along < -1.0 || along > reach) return;
      mass += q.mass;
      depth += q.mass * along;
    });
    if (mass <= 0) continue;
    depth /= mass;
    const double half = 0.5 * std::acos(std::clamp(c, -1.0, 1.0));  // half the turn
    if (depth <= 0.5 * strip * std::tan(half)) continue;  // no further in than a corner's legs
    if (depth < o_.curve_offset) {
      // Inside by a little: the vertex moves onto the ink.
      const Vec2 m{p.x + depth * nx, p.y + depth * ny};
      if (crosses(a, m, ia, v, {ea, eb}) || crosses(m, b, v, ib, {ea, eb})) continue;
      move_vertex(v, m);
      ++settled;
      continue;
    }
    // A circle tangent to both edges through that point: its radius and tangent length.
    const double radius = depth / (1 / std::cos(half) - 1);
    const double t = std::min({radius * std::tan(half), 0.45 * la, 0.45 * lb});
    if (t < 1.0) continue;
    const Vec2 p1{p.x + t * ua.x, p.y + t * ua.y}, p2{p.x + t * ub.x, p.y + t * ub.y};
    if (crosses(p1, p2, -1, -1, {ea, eb})) continue;
    // v's two edges are cut at the tangent points and v goes: the chord between them takes the
    // ink of the cut-off pieces.
    const int v1 = add_vertex(p1);
    split(ea, edge(ea).a == ia ? 1 - t / la : t / la, v1);
    const int v2 = add_vertex(p2);
    split(eb, edge(eb).a == v ? t / lb : 1 - t / lb, v2);
    remove_degree2(v);
    ++done;
  }
  return done;
}

size_t Graph::follow_curves(std::span<const WeightedPoint> ink, const PointGrid& grid) {
  // The edges to look at: both edges of every vertex of degree 2 that turns moderately.
  std::vector<char> look(r_.edges.size(), 0);
  const double cos_min = std::cos(o_.curve_min_turn * M_PI / 180), cos_max = std::cos(o_.curve_max_turn * M_PI / 180);
  for (size_t vi = 0; vi < r_.vertices.size(); ++vi) {
    const int v = static_cast<int>(vi);
    if (degree(v) != 2) continue;
    const Vec2 p = pos(v), a = pos(other(inc_[v][0], v)), b = pos(other(inc_[v][1], v));
    const double ux = p.x - a.x, uy = p.y - a.y, wx = b.x - p.x, wy = b.y - p.y;
    const double lu = std::hypot(ux, uy), lw = std::hypot(wx, wy);
    if (lu <= 0 || lw <= 0) continue;
    const double c = (ux * wx + uy * wy) / (lu * lw);  // cosine of the turn
    if (c < cos_min && c > cos_max) look[inc_[v][0]] = look[inc_[v][1]] = 1;
  }
  if (std::none_of(look.begin(), look.end(), [](char c) { return c; })) return 0;
  size_t done = 0;
  for (size_t ei = 0; ei < look.size(); ++ei) {
    const int e = static_cast<int>(ei);
    if (!look[ei] || !alive(e)) continue;
    const Vec2 a = pos(edge(e).a), b = pos(edge(e).b);
    const double len = length(e);
    if (len < o_.curve_min_length) continue;
    const double tx = (b.x - a.x) / len, ty = (b.y - a.y) / len, nx = -ty, ny = tx;
    // The ink beside the middle of the edge: along it t in [0.3, 0.7] of its length, across it
    // within half its stroke width and one more unit (at least 1.5).
    const double reach = std::max(1.5, 0.5 * edge(e).width + 1.0);
    const Vec2 mid{0.5 * (a.x + b.x), 0.5 * (a.y + b.y)};
    const double half = 0.2 * len + reach;
    double mass = 0, offset = 0;
    grid.around({mid.x - half, mid.y - half}, {mid.x + half, mid.y + half}, [&](int k) {
      const WeightedPoint& q = ink[k];
      const double qx = q.x - a.x, qy = q.y - a.y;
      const double t = (qx * tx + qy * ty) / len, d = qx * nx + qy * ny;
      if (t < 0.3 || t > 0.7 || std::abs(d) > reach) return;
      mass += q.mass;
      offset += q.mass * d;
    });
    if (mass <= 0) continue;
    offset /= mass;
    if (std::abs(offset) < o_.curve_offset || std::abs(offset) > 0.25 * len) continue;
    const Vec2 m{mid.x + offset * nx, mid.y + offset * ny};
    if (crosses(a, m, edge(e).a, -1, {e}) || crosses(m, b, -1, edge(e).b, {e})) continue;
    const int v = add_vertex(m);
    split(e, 0.5, v);
    ++done;
  }
  return done;
}

} // namespace otvec::tidy_detail
