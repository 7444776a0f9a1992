// Where fitted curves cross (see curve_crossings.h): the flattened chords on a uniform grid, the
// pairs in each cell tested for a proper crossing.
#include "curves/curve_crossings.h"

#include "otvec/curves.h"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <unordered_map>

namespace otvec::detail {
namespace {

constexpr double kCell = 8;  // input units

struct Chord {
  Vec2 a, b;
  size_t path;
};

double orient(Vec2 a, Vec2 b, Vec2 c) { return (b.x - a.x) * (c.y - a.y) - (b.y - a.y) * (c.x - a.x); }
bool same(Vec2 a, Vec2 b) { return a.x == b.x && a.y == b.y; }

// Proper crossings only: chords that share an end (a node, or neighbours along one path) do not.
bool cross(const Chord& s, const Chord& t) {
  if (same(s.a, t.a) || same(s.a, t.b) || same(s.b, t.a) || same(s.b, t.b)) return false;
  const double o1 = orient(s.a, s.b, t.a), o2 = orient(s.a, s.b, t.b);
  const double o3 = orient(t.a, t.b, s.a), o4 = orient(t.a, t.b, s.b);
  return ((o1 > 0 && o2 < 0) || (o1 < 0 && o2 > 0)) && ((o3 > 0 && o4 < 0) || (o3 < 0 && o4 > 0));
}

} // namespace

std::vector<char> crossing_paths(const std::vector<CurvePath>& paths, double chord_error) {
  std::vector<Chord> chords;
  for (size_t k = 0; k < paths.size(); ++k) {
    const std::vector<Vec2> p = flatten_curve(paths[k], chord_error);
    for (size_t i = 1; i < p.size(); ++i)
      if (!same(p[i - 1], p[i])) chords.push_back({p[i - 1], p[i], k});
  }
  std::unordered_map<uint64_t, std::vector<uint32_t>> cells;
  auto key = [](long i, long j) { return (static_cast<uint64_t>(static_cast<uint32_t>(i)) << 32) | static_cast<uint32_t>(j); };
  for (uint32_t c = 0; c < chords.size(); ++c) {
    const Chord& s = chords[c];
    const long i0 = static_cast<long>(std::floor(std::min(s.a.x, s.b.x) / kCell)), i1 = static_cast<long>(std::floor(std::max(s.a.x, s.b.x) / kCell));
    const long j0 = static_cast<long>(std::floor(std::min(s.a.y, s.b.y) / kCell)), j1 = static_cast<long>(std::floor(std::max(s.a.y, s.b.y) / kCell));
    for (long i = i0; i <= i1; ++i)
      for (long j = j0; j <= j1; ++j) cells[key(i, j)].push_back(c);
  }
  std::vector<char> out(paths.size(), 0);
  for (const auto& [cell, members] : cells)
    for (size_t x = 0; x < members.size(); ++x)
      for (size_t y = x + 1; y < members.size(); ++y) {
        const Chord& s = chords[members[x]];
        const Chord& t = chords[members[y]];
        if ((out[s.path] && out[t.path]) || !cross(s, t)) continue;
        out[s.path] = out[t.path] = 1;
      }
  return out;
}

} // namespace otvec::detail
