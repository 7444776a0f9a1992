// Curves back to chords (for the segment text and flattened DXF): each cubic cut in halves
// until its control points lie within the chord error of its chord.
#include "otvec/curves.h"

#include <algorithm>
#include <cmath>

namespace otvec {
namespace {

constexpr int kMaxDepth = 16;  // 65,536 chords a piece at most

double distance_to_chord(Vec2 p, Vec2 a, Vec2 b) {
  const double dx = b.x - a.x, dy = b.y - a.y, len2 = dx * dx + dy * dy;
  double t = len2 > 0 ? ((p.x - a.x) * dx + (p.y - a.y) * dy) / len2 : 0;
  t = std::clamp(t, 0.0, 1.0);
  return std::hypot(p.x - a.x - t * dx, p.y - a.y - t * dy);
}

Vec2 mid(Vec2 a, Vec2 b) { return {(a.x + b.x) / 2, (a.y + b.y) / 2}; }

// A cubic lies in the hull of its control points: within the error when they are.
void flatten(Vec2 p0, Vec2 p1, Vec2 p2, Vec2 p3, double err, int depth, std::vector<Vec2>& out) {
  if (depth >= kMaxDepth || std::max(distance_to_chord(p1, p0, p3), distance_to_chord(p2, p0, p3)) <= err) {
    out.push_back(p3);
    return;
  }
  const Vec2 a = mid(p0, p1), b = mid(p1, p2), c = mid(p2, p3), ab = mid(a, b), bc = mid(b, c), m = mid(ab, bc);
  flatten(p0, a, ab, m, err, depth + 1, out);
  flatten(m, bc, c, p3, err, depth + 1, out);
}

} // namespace

std::vector<Vec2> flatten_curve(const CurvePath& path, double chord_error) {
  std::vector<Vec2> out{path.start};
  Vec2 at = path.start;
  for (const CurvePiece& p : path.pieces) {
    if (p.straight) out.push_back(p.end);
    else flatten(at, p.c1, p.c2, p.end, chord_error, 0, out);
    at = p.end;
  }
  return out;
}

} // namespace otvec
