// The curve stage: polylines -> cubic Bezier pieces and straight segments. Each polyline is cut
// at its corners; a run between corners that stays within the tolerance of its chord is one
// straight segment, any other is cut into as few cubics as fit the ink: each reaching as far as
// one can (Schneider's least-squares fit with chord-length parameters and Newton
// reparameterization), then each meeting moved to where its two pieces fit best; the pieces
// share the ink's direction where they meet, so they meet with tangent continuity.
#include "otvec/curves.h"

#include "curves/curve_crossings.h"
#include "curves/ink_along.h"
#include "otvec/polylines.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <optional>

namespace otvec {
namespace {

Vec2 operator+(Vec2 a, Vec2 b) { return {a.x + b.x, a.y + b.y}; }
Vec2 operator-(Vec2 a, Vec2 b) { return {a.x - b.x, a.y - b.y}; }
Vec2 operator*(double s, Vec2 a) { return {s * a.x, s * a.y}; }
double dot(Vec2 a, Vec2 b) { return a.x * b.x + a.y * b.y; }
double norm(Vec2 a) { return std::hypot(a.x, a.y); }
Vec2 unit(Vec2 a) {
  const double n = norm(a);
  return n > 0 ? (1 / n) * a : Vec2{1, 0};
}

constexpr double kPi = 3.14159265358979323846;
// The fit passes near the polyline's vertices (where the engine put them, on the ink); the
// middles of its edges (which cut inside a bend) are only held to this many tolerances.
constexpr double kMiddleSlack = 2;
// Newton reparameterizations tried on a piece whose error is within this many tolerances
// (Schneider's "iteration error").
constexpr int kNewtonRounds = 4;
constexpr double kIterationFactor = 4;
// A piece fits when its samples lie within the tolerance on average (RMS) and within this many
// tolerances each.
constexpr double kPeakPerTolerance = 1.25;
// A piece stops reaching farther after this many ends in a row that no cubic fits.
constexpr int kFarthestMisses = 8;
// Then each meeting of two pieces moves by up to this many samples, this many times round.
constexpr size_t kBalanceShift = 3;
constexpr int kBalanceRounds = 2;
// Where too few samples lie near for a parabola, the tangent where pieces meet is the chord
// between the samples this far on either side, input units.
constexpr double kTangentReach = 2;
// Where two pieces meet, their tangent is the ink's direction over this arc length either side.
constexpr double kJoinReach = 12;
// The ink is fitted from this many stroke widths (and at least this many input units) away
// from a run's ends: at a corner, a junction or an end its ridge turns off the stroke's course.
constexpr double kEndMarginPerWidth = 1.5, kMinEndMargin = 1;
// Corners are turns measured between points this far (or a stroke width, if more) before and
// after a vertex, input units.
constexpr double kCornerWindow = 5;
// A run is straight when its ink lies on a line within the tolerance and its ends within this
// many tolerances of it; a corner moves to where two such lines meet within a stroke width.
constexpr double kEndSlack = 3;
// The ink's scatter is measured on edges holding this many samples away from their ends (this
// far, input units); the tolerance is at least this many times it.
constexpr size_t kNoiseSamples = 4;
constexpr double kNoiseMargin = 2, kNoiseTolerance = 3;
// Crossings are looked for on chords this close to the curves, this many times at most.
constexpr double kCrossingChord = 0.1;
constexpr int kCrossingRounds = 5;

struct Cubic {
  Vec2 p0, p1, p2, p3;
  Vec2 at(double t) const {
    const double s = 1 - t;
    return (s * s * s) * p0 + (3 * s * s * t) * p1 + (3 * s * t * t) * p2 + (t * t * t) * p3;
  }
  Vec2 d1(double t) const {
    const double s = 1 - t;
    return (3 * s * s) * (p1 - p0) + (6 * s * t) * (p2 - p1) + (3 * t * t) * (p3 - p2);
  }
  Vec2 d2(double t) const { return (6 * (1 - t)) * (p2 - 2 * p1 + p0) + (6 * t) * (p3 - 2 * p2 + p1); }
};

// Samples d_ of a run, in order: strict ones (the ink's, or the polyline's vertices) that the
// least-squares fit goes through and pieces meet at, and loose ones (the middles of the
// polyline's edges, which cut inside a bend) only held to kMiddleSlack tolerances.
class Fitter {
 public:
  // `polyline2`: each sample's squared distance from the polyline the run replaces (empty: 0); a
  // piece is not held closer to the ink on average than the polyline is over the same samples
  // (a wavering stroke that the polyline follows straight is not followed wave by wave).
  Fitter(const std::vector<Vec2>& d, const std::vector<char>& strict, double tolerance, std::vector<CurvePiece>& out,
         const std::vector<double>& polyline2 = {})
      : d_(d), strict_(strict), tol2_(tolerance * tolerance), out_(out), poly_sum_(d.size() + 1, 0.0) {
    for (size_t i = 0; i < d.size(); ++i) poly_sum_[i + 1] = poly_sum_[i] + (i < polyline2.size() ? polyline2[i] : 0);
  }

  // Fits the whole run with the unit tangents t1 (leaving d_.front()) and t2 (at d_.back(),
  // pointing back into the run) in as few pieces as the tolerance allows, each reaching as far
  // as one cubic can from where the last ended (the tangent where two meet: the samples'
  // direction there, so they meet smoothly).
  void fit_farthest(Vec2 t1, Vec2 t2) {
    const int last = static_cast<int>(d_.size()) - 1;
    std::vector<int> joins;  // the strict samples, where pieces may meet
    for (int i = 0; i <= last; ++i)
      if (strict_[i] || i == 0 || i == last) joins.push_back(i);
    const size_t nj = joins.size();
    std::vector<Vec2> tangent(nj);
    for (size_t k = 1; k + 1 < nj; ++k) tangent[k] = join_tangent(joins[k]);
    auto leave = [&](size_t k) { return k == 0 ? t1 : -1 * tangent[k]; };
    auto arrive = [&](size_t k) { return k + 1 == nj ? t2 : tangent[k]; };
    auto piece = [&](size_t from, size_t to, Cubic& c, double& mean) {
      return fits(joins[from], joins[to], leave(from), arrive(to), c, mean);
    };
    // Each piece as far as it reaches.
    std::vector<size_t> cut{0};
    while (cut.back() + 1 < nj) {
      const size_t at = cut.back();
      size_t reach = at + 1;
      int misses = 0;
      Cubic c;
      double mean = 0;
      for (size_t k = at + 1; k < nj && misses < kFarthestMisses; ++k) {
        if (piece(at, k, c, mean)) reach = k, misses = 0;
        else ++misses;
      }
      cut.push_back(reach);
    }
    // Then each meeting moves to where the worse of its two pieces fits best.
    for (int round = 0; round < kBalanceRounds; ++round)
      for (size_t i = 1; i + 1 < cut.size(); ++i) {
        double best = std::numeric_limits<double>::infinity();
        size_t to = cut[i];
        const size_t lo = std::max(cut[i - 1] + 1, cut[i] > kBalanceShift ? cut[i] - kBalanceShift : 0);
        const size_t hi = std::min(cut[i + 1] - 1, cut[i] + kBalanceShift);
        for (size_t k = lo; k <= hi; ++k) {
          Cubic c;
          double a = 0, b = 0;
          if (!piece(cut[i - 1], k, c, a) || !piece(k, cut[i + 1], c, b)) continue;
          if (std::max(a, b) < best) best = std::max(a, b), to = k;
        }
        cut[i] = to;
      }
    for (size_t i = 0; i + 1 < cut.size(); ++i) {
      Cubic c;
      double mean = 0;
      if (!piece(cut[i], cut[i + 1], c, mean)) c = chord_cubic(joins[cut[i]], joins[cut[i + 1]], leave(cut[i]), arrive(cut[i + 1]));
      emit(c);
    }
  }

 private:
  void emit(const Cubic& c) {
    CurvePiece p;
    p.c1 = c.p1;
    p.c2 = c.p2;
    p.end = c.p3;
    out_.push_back(p);
  }

  // The cubic from d_[first] to d_[last] with handles a third of the chord along t1 and t2.
  Cubic chord_cubic(int first, int last, Vec2 t1, Vec2 t2) const {
    const double a = norm(d_[last] - d_[first]) / 3;
    return {d_[first], d_[first] + a * t1, d_[last] + a * t2, d_[last]};
  }

  // Whether one cubic with these end tangents fits d_[first..last] within the tolerance (after
  // Newton reparameterization when it is near); c: that cubic.
  bool fits(int first, int last, Vec2 t1, Vec2 t2, Cubic& c, double& mean) const {
    std::vector<double> u = chord_parameters(first, last);
    c = generate(first, last, u, t1, t2);
    // The polyline's own mean over these samples, where that is the looser bound.
    const double tol2 = last - first > 1 ? std::max(tol2_, (poly_sum_[last] - poly_sum_[first + 1]) / (last - first - 1)) : tol2_;
    const double peak2 = kPeakPerTolerance * kPeakPerTolerance * tol2;
    double err = errors(first, last, c, u, mean);
    if (err <= peak2 && mean <= tol2) return true;
    if (err > kIterationFactor * kIterationFactor * tol2) return false;
    for (int round = 0; round < kNewtonRounds; ++round) {
      reparameterize(first, last, c, u);
      c = generate(first, last, u, t1, t2);
      err = errors(first, last, c, u, mean);
      if (err <= peak2 && mean <= tol2) return true;
    }
    return false;
  }

  // The largest squared distance from an interior sample to the curve at its parameter (a loose
  // one's counted kMiddleSlack times less), and (mean) their mean.
  double errors(int first, int last, const Cubic& c, const std::vector<double>& u, double& mean) const {
    double worst = 0, sum = 0;
    for (int i = first + 1; i < last; ++i) {
      const Vec2 e = c.at(u[i - first]) - d_[i];
      double e2 = dot(e, e);
      if (!strict_[i]) e2 /= kMiddleSlack * kMiddleSlack;
      worst = std::max(worst, e2);
      sum += e2;
    }
    mean = last - first > 1 ? sum / (last - first - 1) : 0;
    return worst;
  }

  // The direction back along the run at d_[split], from the samples about kTangentReach away.
  Vec2 chord_tangent(int first, int last, int split) const {
    int lo = split - 1, hi = split + 1;
    while (lo > first && norm(d_[split] - d_[lo]) < kTangentReach) --lo;
    while (hi < last && norm(d_[hi] - d_[split]) < kTangentReach) ++hi;
    return unit(d_[lo] - d_[hi]);
  }

  // The direction back along the run at d_[k]: the derivative there of the least-squares
  // parabola (in chord length) through the strict samples within kJoinReach either side, or
  // chord_tangent's when too few.
  Vec2 join_tangent(int k) const {
    const int last = static_cast<int>(d_.size()) - 1;
    double s02 = 0, s03 = 0, s04 = 0;
    Vec2 r1{}, r2{};
    int count = 0;
    for (int dir : {-1, 1}) {
      double s = 0;
      for (int i = k + dir; i >= 0 && i <= last; i += dir) {
        s += norm(d_[i] - d_[i - dir]);
        if (s > kJoinReach) break;
        if (!strict_[i]) continue;
        const double t = dir * s, t2 = t * t;
        const Vec2 y = d_[i] - d_[k];
        s02 += t2, s03 += t2 * t, s04 += t2 * t2;
        r1 = r1 + t * y, r2 = r2 + t2 * y;
        ++count;
      }
    }
    // The parabola through d_[k] itself: y(t) = b t + c t^2, least squares for b and c.
    const double det = s02 * s04 - s03 * s03;
    if (count < 3 || !(std::abs(det) > 1e-9 * std::max(1.0, s02 * s04))) return chord_tangent(0, last, k);
    const Vec2 b = (1 / det) * (s04 * r1 - s03 * r2);
    return norm(b) > 0 ? -1 * unit(b) : chord_tangent(0, last, k);
  }

  std::vector<double> chord_parameters(int first, int last) const {
    std::vector<double> u(static_cast<size_t>(last - first + 1), 0.0);
    for (int i = first + 1; i <= last; ++i) u[i - first] = u[i - first - 1] + norm(d_[i] - d_[i - 1]);
    const double total = u.back();
    for (double& x : u) x = total > 0 ? x / total : 0;
    return u;
  }

  // The least-squares cubic through the vertices with the given end tangents (Schneider's
  // generate_bezier).
  Cubic generate(int first, int last, const std::vector<double>& u, Vec2 t1, Vec2 t2) const {
    const Vec2 p0 = d_[first], p3 = d_[last];
    double c00 = 0, c01 = 0, c11 = 0, x0 = 0, x1 = 0;
    for (int i = first; i <= last; ++i) {
      if (!strict_[i]) continue;
      const double t = u[i - first], s = 1 - t;
      const double b0 = s * s * s, b1 = 3 * s * s * t, b2 = 3 * s * t * t, b3 = t * t * t;
      const Vec2 a0 = b1 * t1, a1 = b2 * t2;
      c00 += dot(a0, a0);
      c01 += dot(a0, a1);
      c11 += dot(a1, a1);
      const Vec2 tmp = d_[i] - ((b0 + b1) * p0 + (b2 + b3) * p3);
      x0 += dot(a0, tmp);
      x1 += dot(a1, tmp);
    }
    const double det = c00 * c11 - c01 * c01;
    double al = 0, ar = 0;
    if (std::abs(det) > 1e-12 * std::max(1.0, c00 * c11)) {
      al = (x0 * c11 - c01 * x1) / det;
      ar = (c00 * x1 - c01 * x0) / det;
    }
    // A degenerate or backward solution, or handles longer than the chord (a loop or an
    // overshoot, from samples the two tangents do not fit): Wu and Barsky's heuristic, a third
    // of the chord; the error check then splits the run.
    const double chord = norm(p3 - p0);
    const double eps = 1e-6 * chord;
    if (!(al > eps) || !(ar > eps) || !(al <= chord) || !(ar <= chord)) al = ar = chord / 3;
    return {p0, p0 + al * t1, p3 + ar * t2, p3};
  }

  // One Newton step per sample towards its nearest point on the curve.
  void reparameterize(int first, int last, const Cubic& c, std::vector<double>& u) const {
    for (int i = first + 1; i < last; ++i) {
      double& t = u[i - first];
      const Vec2 q = c.at(t) - d_[i], q1 = c.d1(t), q2 = c.d2(t);
      const double den = dot(q1, q1) + dot(q, q2);
      if (std::abs(den) > 1e-12) t = std::clamp(t - dot(q, q1) / den, 0.0, 1.0);
    }
    // Parameters must stay in order for the next least-squares fit to mean anything.
    for (size_t i = 1; i < u.size(); ++i) u[i] = std::max(u[i], u[i - 1]);
  }

  const std::vector<Vec2>& d_;
  const std::vector<char>& strict_;
  double tol2_;
  std::vector<CurvePiece>& out_;
  std::vector<double> poly_sum_;  // prefix sums of the samples' squared distances from the polyline
};

// Turn in degrees at b, going a -> b -> c.
double turn(Vec2 a, Vec2 b, Vec2 c) {
  const Vec2 u = unit(b - a), v = unit(c - b);
  return std::acos(std::clamp(dot(u, v), -1.0, 1.0)) * 180 / kPi;
}

// The direction in which a path leaves a at its end, towards b and then c: the tangent at a of
// the parabola through the three (by chord length), or the chord a b alone.
Vec2 end_tangent(Vec2 a, Vec2 b, const Vec2* c) {
  if (!c) return unit(b - a);
  const double s1 = norm(b - a), s2 = s1 + norm(*c - b);
  if (!(s1 > 0) || !(s2 > s1)) return unit(b - a);
  const Vec2 t = (s2 / (s1 * (s2 - s1))) * (b - a) - (s1 / (s2 * (s2 - s1))) * (*c - a);
  // (never turned past the first edge's side: a parabola's tangent stays within the turn)
  return dot(t, b - a) > 0 ? unit(t) : unit(b - a);
}

// The point `d` of arc length from v[i], forwards (d > 0) or backwards, along the polyline
// (round a closed one; an open one's ends stop it).
Vec2 along_from(const std::vector<Vec2>& v, bool closed, size_t i, double d) {
  const size_t n = v.size();
  const int step = d > 0 ? 1 : -1;
  double left = std::abs(d);
  Vec2 at = v[i];
  for (size_t k = 0; k < n; ++k) {
    const long j = static_cast<long>(i) + step;
    if (!closed && (j < 0 || j >= static_cast<long>(n))) return at;
    const size_t next = static_cast<size_t>((j + static_cast<long>(n)) % static_cast<long>(n));
    const double len = norm(v[next] - at);
    if (len >= left) return at + (left / len) * (v[next] - at);
    left -= len;
    at = v[next];
    i = next;
  }
  return at;
}

// The polyline's corners: vertices where the course turns by more than `angle` degrees between
// `window` before and `window` after (a corner the engine cut into two vertices is one), the
// largest turn of those within a window of each other.
std::vector<char> corners(const std::vector<Vec2>& v, bool closed, double angle, double window) {
  const size_t n = v.size();
  std::vector<double> t(n, 0.0);
  for (size_t i = 0; i < n; ++i) {
    if (!closed && (i == 0 || i + 1 == n)) continue;
    const Vec2 a = along_from(v, closed, i, -window), c = along_from(v, closed, i, window);
    if (norm(v[i] - a) > 0 && norm(c - v[i]) > 0) t[i] = turn(a, v[i], c);
  }
  std::vector<char> out(n, 0);
  std::vector<size_t> order(n);
  for (size_t i = 0; i < n; ++i) order[i] = i;
  std::stable_sort(order.begin(), order.end(), [&](size_t x, size_t y) { return t[x] > t[y]; });
  std::vector<char> off(n, 0);
  for (size_t i : order) {
    if (!(t[i] > angle) || off[i]) continue;
    out[i] = 1;
    // Suppress the others within the window on both sides.
    for (int dir : {-1, 1}) {
      double run = 0;
      size_t j = i;
      for (size_t k = 1; k < n; ++k) {
        const long nj = static_cast<long>(j) + dir;
        if (!closed && (nj < 0 || nj >= static_cast<long>(n))) break;
        const size_t next = static_cast<size_t>((nj + static_cast<long>(n)) % static_cast<long>(n));
        run += norm(v[next] - v[j]);
        if (run > window) break;
        off[next] = 1;
        j = next;
      }
    }
  }
  return out;
}

// The offset of p from its nearest point on the segment a b.
Vec2 off_segment(Vec2 p, Vec2 a, Vec2 b) {
  const Vec2 ap = p - a, ab = b - a;
  const double len2 = dot(ab, ab);
  return ap - (len2 > 0 ? std::clamp(dot(ap, ab) / len2, 0.0, 1.0) : 0) * ab;
}

// The largest distance of v[first..last]'s vertices from the chord v[first] v[last].
double off_chord(const std::vector<Vec2>& v, size_t first, size_t last) {
  double worst = 0;
  for (size_t i = first + 1; i < last; ++i) worst = std::max(worst, norm(off_segment(v[i], v[first], v[last])));
  return worst;
}

// A line: through c along the unit direction dir.
struct Line {
  Vec2 c, dir;
  double off(Vec2 p) const { return std::abs(dot(p - c, Vec2{-dir.y, dir.x})); }
};

// The total least-squares line of the ink (through its mean, along its scatter's main axis),
// when every sample lies within `tol` of it.
std::optional<Line> ink_line(const std::vector<Vec2>& ink, double tol) {
  if (ink.size() < 2) return std::nullopt;
  double mx = 0, my = 0;
  for (const Vec2& p : ink) mx += p.x, my += p.y;
  mx /= static_cast<double>(ink.size()), my /= static_cast<double>(ink.size());
  double sxx = 0, sxy = 0, syy = 0;
  for (const Vec2& p : ink) sxx += (p.x - mx) * (p.x - mx), sxy += (p.x - mx) * (p.y - my), syy += (p.y - my) * (p.y - my);
  const double theta = 0.5 * std::atan2(2 * sxy, sxx - syy);
  const Line line{{mx, my}, {std::cos(theta), std::sin(theta)}};
  for (const Vec2& p : ink)
    if (line.off(p) > tol) return std::nullopt;
  return line;
}

// Where two lines meet, unless they are nearly parallel.
std::optional<Vec2> meet(const Line& a, const Line& b) {
  const double den = a.dir.x * b.dir.y - a.dir.y * b.dir.x;
  if (std::abs(den) < 0.1) return std::nullopt;  // under about 6 degrees apart
  const Vec2 d = b.c - a.c;
  const double t = (d.x * b.dir.y - d.y * b.dir.x) / den;
  return a.c + t * a.dir;
}

// Each sample's squared distance from the polyline v[first..last], the samples in order along
// it: the nearest of the edges from a few before the last sample's nearest to a few after.
std::vector<double> offsets2(const std::vector<Vec2>& d, const std::vector<Vec2>& v, size_t first, size_t last) {
  constexpr size_t kBack = 2, kAhead = 8;
  if (last <= first) return std::vector<double>(d.size(), 0.0);  // (no edge)
  std::vector<double> out(d.size(), std::numeric_limits<double>::infinity());
  size_t at = first;
  for (size_t k = 0; k < d.size(); ++k) {
    const size_t lo = at >= first + kBack ? at - kBack : first, hi = std::min(last - 1, at + kAhead);
    for (size_t i = lo; i <= hi; ++i) {
      const Vec2 e = off_segment(d[k], v[i], v[i + 1]);
      const double e2 = dot(e, e);
      if (e2 < out[k]) out[k] = e2, at = i;
    }
  }
  return out;
}

// One run v[first..last] (vertices of the polyline, no corner inside) as pieces; t1 and t2 are
// the tangents at its ends (t2 pointing back), or zero for "one-sided, from the run itself".
// `ink`: the ink's samples along the run, inside its ends (may be empty: the polyline is fitted).
void fit_run(const std::vector<Vec2>& v, size_t first, size_t last, Vec2 t1, Vec2 t2, const std::vector<Vec2>& ink,
             double tol, std::vector<CurvePiece>& out) {
  if (norm(t1) == 0) t1 = end_tangent(v[first], v[first + 1], last > first + 1 ? &v[first + 2] : nullptr);
  if (norm(t2) == 0) t2 = end_tangent(v[last], v[last - 1], last > first + 1 ? &v[last - 2] : nullptr);
  std::vector<Vec2> d;
  std::vector<char> strict;
  if (ink.size() >= 2) {
    // The ink between the run's ends.
    d.push_back(v[first]);
    d.insert(d.end(), ink.begin(), ink.end());
    d.push_back(v[last]);
    strict.assign(d.size(), 1);
  } else {
    // No ink: the vertices, and the middles of the edges between them.
    for (size_t i = first; i < last; ++i) {
      d.push_back(v[i]);
      d.push_back(0.5 * (v[i] + v[i + 1]));
      strict.push_back(1);
      strict.push_back(0);
    }
    d.push_back(v[last]);
    strict.push_back(1);
  }
  Fitter(d, strict, tol, out, ink.size() >= 2 ? offsets2(d, v, first, last) : std::vector<double>{}).fit_farthest(t1, t2);
}

// `ink` (may be null): the polyline's ink samples by arc length from its first vertex.
CurvePath fit_polyline(std::vector<Vec2> v, bool closed, const CurveOptions& o, const detail::InkAlong* ink,
                       double width) {
  CurvePath path;
  path.closed = closed;
  // Repeated vertices carry no direction (and no arc length).
  v.erase(std::unique(v.begin(), v.end(), [](Vec2 a, Vec2 b) { return norm(a - b) < 1e-9; }), v.end());
  if (closed && v.size() > 1 && norm(v.front() - v.back()) < 1e-9) v.pop_back();
  if (v.size() < 2 || (closed && v.size() < 3)) {
    path.start = v.empty() ? Vec2{} : v[0];
    CurvePiece p;
    p.c1 = p.c2 = p.end = closed || v.size() < 2 ? path.start : v[1];
    p.straight = true;
    path.pieces.push_back(p);
    return path;
  }
  std::vector<char> corner = corners(v, closed, o.corner_angle, std::max(kCornerWindow, width));
  double shift = 0;  // arc length of the vertex the path starts at
  if (closed) {
    // Start at a corner when there is one; the vertex list then runs once round back to it.
    const auto first_corner = std::find(corner.begin(), corner.end(), 1);
    const size_t s = first_corner == corner.end() ? 0 : static_cast<size_t>(first_corner - corner.begin());
    for (size_t i = 0; i < s; ++i) shift += norm(v[i + 1] - v[i]);
    std::rotate(v.begin(), v.begin() + static_cast<long>(s), v.end());
    std::rotate(corner.begin(), corner.begin() + static_cast<long>(s), corner.end());
    v.push_back(v[0]);
    corner.push_back(corner[0]);
  }
  const size_t m = v.size();
  std::vector<double> at(m, 0.0);  // arc length of each vertex from the path's start
  for (size_t i = 1; i < m; ++i) at[i] = at[i - 1] + norm(v[i] - v[i - 1]);
  // The ink by arc length from the path's start, in order.
  std::vector<std::pair<double, Vec2>> along;
  if (ink) {
    const double total = at[m - 1];
    for (size_t k = 0; k < ink->s.size(); ++k) {
      double s = ink->s[k] - shift;
      if (closed && s < 0) s += total;
      along.push_back({s, ink->p[k]});
    }
    std::sort(along.begin(), along.end(), [](const auto& a, const auto& b) { return a.first < b.first; });
  }
  const double margin = std::max(kMinEndMargin, kEndMarginPerWidth * width);
  path.start = v[0];
  // The runs between corners, each with its ink.
  struct Run {
    size_t a, b;
    std::vector<Vec2> ink;
    std::optional<Line> line;  // the ink's line, when the ink lies on one
  };
  std::vector<Run> runs;
  size_t run_start = 0;
  for (size_t i = 1; i < m; ++i) {
    if (i + 1 < m && !corner[i]) continue;
    const bool smooth_loop = closed && run_start == 0 && i + 1 == m && !corner[0];
    const double lo = at[run_start] + (smooth_loop ? 0 : margin), hi = at[i] - (smooth_loop ? 0 : margin);
    Run run{run_start, i, {}, std::nullopt};
    for (const auto& [s, p] : along)
      if (s > lo && s < hi) run.ink.push_back(p);
    if (smooth_loop) {
      const Vec2 t = unit(v[1] - v[m - 2]);  // smooth across the start
      if (run.ink.size() >= 4) {
        // No vertex has to be kept: the loop starts and ends on the ink, smooth there too.
        path.start = run.ink[0];
        std::vector<Vec2> d(run.ink);
        d.push_back(run.ink[0]);
        const std::vector<char> strict(d.size(), 1);
        const Vec2 t0 = unit(run.ink[1] - run.ink.back());
        Fitter(d, strict, o.tolerance, path.pieces, offsets2(d, v, 0, m - 1)).fit_farthest(t0, -1 * t0);
      } else {
        fit_run(v, 0, m - 1, t, -1 * t, run.ink, o.tolerance, path.pieces);
      }
      return path;
    }
    run.line = ink_line(run.ink, o.tolerance);
    runs.push_back(std::move(run));
    run_start = i;
  }
  // A corner between two straight stretches of ink goes where their lines meet (the engine's
  // vertex sits inside the corner's ink), when that is near; a run is then straight when both
  // its ends lie on its ink's line.
  std::vector<Vec2> node(v);
  const double slack = kEndSlack * o.tolerance, reach = std::max(width, slack);
  const size_t nr = runs.size();
  auto next_of = [&](size_t k) -> std::optional<size_t> {
    if (k + 1 < nr) return k + 1;
    if (closed && nr > 1) return 0;
    return std::nullopt;
  };
  std::vector<char> moved(m, 0);
  for (size_t k = 0; k < nr; ++k) {
    const auto k2 = next_of(k);
    if (!k2 || !runs[k].line || !runs[*k2].line) continue;
    const size_t c = runs[k].b;
    const std::optional<Vec2> x = meet(*runs[k].line, *runs[*k2].line);
    if (!x || norm(*x - v[c]) > reach) continue;
    node[c] = *x;
    moved[c] = 1;
    if (closed && c == m - 1) node[0] = *x, moved[0] = 1;
  }
  auto straight_on_ink = [&](const Run& r) {
    return r.line && r.line->off(node[r.a]) <= slack && r.line->off(node[r.b]) <= slack;
  };
  // A moved corner whose run would not be straight goes back (the curve there starts at the vertex).
  for (bool changed = true; changed;) {
    changed = false;
    for (const Run& r : runs) {
      if (straight_on_ink(r) || (!moved[r.a] && !moved[r.b])) continue;
      for (size_t e : {r.a, r.b}) {
        const size_t twin = closed && e == 0 ? m - 1 : closed && e == m - 1 ? 0 : e;
        node[e] = v[e], node[twin] = v[twin];
        moved[e] = moved[twin] = 0;
      }
      changed = true;
    }
  }
  path.start = node[0];
  for (const Run& r : runs) {
    const size_t before = path.pieces.size();
    if (straight_on_ink(r) || (!moved[r.a] && !moved[r.b] && off_chord(v, r.a, r.b) <= o.tolerance)) {
      CurvePiece p;
      p.c1 = node[r.a];
      p.c2 = p.end = node[r.b];
      p.straight = true;
      path.pieces.push_back(p);
    } else {
      fit_run(v, r.a, r.b, {0, 0}, {0, 0}, r.ink, o.tolerance, path.pieces);
    }
    if (path.pieces.size() > before) path.pieces.back().corner = corner[r.b] != 0;
  }
  return path;
}

// The scatter of the ink's samples across the strokes (noise the curves should not follow): the
// median, over edges long enough to hold kNoiseSamples samples, of their samples' RMS distance
// from the samples' own line.
double ink_scatter(const Reconstruction& r, const std::vector<Polyline>& polylines,
                   const std::vector<detail::InkAlong>& along) {
  std::vector<double> rms;
  for (size_t k = 0; k < polylines.size(); ++k) {
    const Polyline& p = polylines[k];
    double s0 = 0;
    size_t j = 0;
    for (size_t e = 0; e < p.edges.size(); ++e) {
      const Vec2 a = r.vertices[static_cast<size_t>(p.vertices[e])];
      const Vec2 b = r.vertices[static_cast<size_t>(p.vertices[(e + 1) % p.vertices.size()])];
      const double s1 = s0 + norm(b - a);
      std::vector<Vec2> pts;
      for (; j < along[k].s.size() && along[k].s[j] < s1; ++j)
        if (along[k].s[j] > s0 + kNoiseMargin && along[k].s[j] < s1 - kNoiseMargin) pts.push_back(along[k].p[j]);
      s0 = s1;
      if (pts.size() < kNoiseSamples) continue;
      const std::optional<Line> line = ink_line(pts, std::numeric_limits<double>::infinity());
      double sq = 0;
      for (const Vec2& q : pts) sq += line->off(q) * line->off(q);
      rms.push_back(std::sqrt(sq / static_cast<double>(pts.size())));
    }
  }
  if (rms.empty()) return 0;
  std::nth_element(rms.begin(), rms.begin() + static_cast<long>(rms.size() / 2), rms.end());
  return rms[rms.size() / 2];
}

} // namespace

void fit_curves(Reconstruction& r, const CurveOptions& options, std::span<const WeightedPoint> ink) {
  r.curves.clear();
  const std::vector<Polyline> polylines = chain_polylines(r);
  const std::vector<detail::InkAlong> along = detail::ink_along(r, polylines, ink);
  // On a noisy page the tolerance grows with the ink's scatter, so that curves follow strokes,
  // not their noise.
  CurveOptions o = options;
  if (!ink.empty()) o.tolerance = std::max(o.tolerance, kNoiseTolerance * ink_scatter(r, polylines, along));
  auto fit = [&](size_t k, bool on_ink) {
    const Polyline& p = polylines[k];
    std::vector<Vec2> v;
    v.reserve(p.vertices.size());
    for (int i : p.vertices) v.push_back(r.vertices[static_cast<size_t>(i)]);
    const double width = polyline_width(r, p);
    CurvePath path = fit_polyline(std::move(v), p.closed, o, ink.empty() || !on_ink ? nullptr : &along[k], width);
    path.width = width;
    return path;
  };
  for (size_t k = 0; k < polylines.size(); ++k) r.curves.push_back(fit(k, true));
  // Curves that cross (one another, or themselves) are fitted again to their polylines instead of
  // the ink, and then go back to their polylines, which do not cross; until none crosses (a
  // polyline given back may cross a third path's curve).
  std::vector<char> on_polyline(polylines.size(), 0);  // fitted again to its polyline
  for (int round = 0; round < kCrossingRounds; ++round) {
    const std::vector<char> crossing = detail::crossing_paths(r.curves, kCrossingChord);
    bool any = false;
    for (size_t k = 0; k < polylines.size(); ++k) {
      if (!crossing[k]) continue;
      CurvePath& c = r.curves[k];
      const Polyline& p = polylines[k];
      const bool was_polyline = std::all_of(c.pieces.begin(), c.pieces.end(), [](const CurvePiece& q) { return q.straight; }) &&
                                c.pieces.size() == p.edges.size();
      if (was_polyline) continue;
      any = true;
      if (!ink.empty() && !on_polyline[k]) {
        on_polyline[k] = 1;
        c = fit(k, false);
        continue;
      }
      CurvePath straight = polyline_path(r, p);
      c.start = straight.start;
      c.pieces = std::move(straight.pieces);
    }
    if (!any) break;
  }
}

CurvePath polyline_path(const Reconstruction& r, const Polyline& p) {
  CurvePath c;
  c.start = r.vertices[static_cast<size_t>(p.vertices[0])];
  c.closed = p.closed;
  for (size_t i = 1; i <= p.edges.size(); ++i) {
    CurvePiece q;
    q.c1 = i == 1 ? c.start : c.pieces.back().end;
    q.end = q.c2 = r.vertices[static_cast<size_t>(p.vertices[i % p.vertices.size()])];
    q.straight = true;
    q.corner = true;
    c.pieces.push_back(q);
  }
  return c;
}

size_t curve_nodes(const std::vector<CurvePath>& paths) {
  size_t n = 0;
  for (const CurvePath& p : paths) n += p.pieces.size() + (p.closed ? 0 : 1);
  return n;
}

} // namespace otvec
