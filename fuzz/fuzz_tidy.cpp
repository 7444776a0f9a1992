// libFuzzer target: the structure clean-up on small plane graphs made from bytes (distinct
// vertices on a coarse grid, so that collinear and touching cases are common; edges kept only if
// they cross none before them) with an ink mask from bytes or none; it must leave an embedding
// (no two edges crossing) and conserve mass.
#include "otvec/tidy.h"

#include <CGAL/Exact_predicates_exact_constructions_kernel.h>
#include <CGAL/intersections.h>

#include <cmath>
#include <cstdint>
#include <cstdlib>
#include <vector>

namespace {

using K = CGAL::Exact_predicates_exact_constructions_kernel;

// Do two segments meet anywhere but at an end point they share?
bool cross(const K::Segment_2& s, const K::Segment_2& t) {
  const auto x = CGAL::intersection(s, t);
  if (!x) return false;
  const K::Point_2* p = boost::get<K::Point_2>(&*x);
  if (!p) return true;  // overlapping
  return !((*p == s.source() || *p == s.target()) && (*p == t.source() || *p == t.target()));
}

bool has_crossing(const otvec::Reconstruction& r) {
  std::vector<K::Segment_2> segs;
  for (const auto& e : r.edges) {
    if (e.a < 0 || e.b < 0 || e.a >= static_cast<int>(r.vertices.size()) || e.b >= static_cast<int>(r.vertices.size()))
      std::abort();
    const otvec::Vec2 a = r.vertices[e.a], b = r.vertices[e.b];
    segs.push_back({K::Point_2(a.x, a.y), K::Point_2(b.x, b.y)});
  }
  for (size_t i = 0; i < segs.size(); ++i)
    for (size_t j = i + 1; j < segs.size(); ++j)
      if (cross(segs[i], segs[j])) return true;
  return false;
}

double mass_of(const otvec::Reconstruction& r) {
  double m = 0;
  for (const auto& e : r.edges) m += e.mass;
  for (const auto& e : r.filtered_edges) m += e.mass;
  for (double v : r.vertex_mass) m += v;
  return m;
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  if (size < 4) return 0;
  const uint8_t mode = data[0], nv = 2 + data[1] % 40, unit_byte = data[2], ne = data[3] % 64;
  data += 4;
  size -= 4;
  const double unit = 0.5 + unit_byte % 8;  // grid step, input units
  size_t at = 0;
  auto next = [&]() -> uint8_t { return at < size ? data[at++] : 0; };
  // Distinct vertices, as the engine's are: a repeated place names the vertex already there.
  otvec::Reconstruction r;
  std::vector<int> id(nv);
  for (int i = 0; i < nv; ++i) {
    const otvec::Vec2 p{(next() % 32) * unit, (next() % 32) * unit};
    const double m = (next() % 4) * 0.5;
    id[i] = static_cast<int>(r.vertices.size());
    for (size_t k = 0; k < r.vertices.size(); ++k)
      if (r.vertices[k].x == p.x && r.vertices[k].y == p.y) id[i] = static_cast<int>(k);
    if (id[i] == static_cast<int>(r.vertices.size())) {
      r.vertices.push_back(p);
      r.vertex_mass.push_back(0);
    }
    r.vertex_mass[id[i]] += m;
  }
  std::vector<K::Segment_2> segs;
  for (int i = 0; i < ne; ++i) {
    const int a = id[next() % nv], b = id[next() % nv];
    const uint8_t w = next(), m = next();
    const otvec::Vec2 pa = r.vertices[a], pb = r.vertices[b];
    if (a == b || (pa.x == pb.x && pa.y == pb.y)) continue;
    const K::Segment_2 s(K::Point_2(pa.x, pa.y), K::Point_2(pb.x, pb.y));
    bool ok = true;
    for (const auto& t : segs) ok = ok && !cross(s, t) && !(s == t || s == t.opposite());
    if (!ok) continue;
    segs.push_back(s);
    otvec::ResultEdge e;
    e.a = a;
    e.b = b;
    e.width = (w % 16) * unit * 0.5;  // 0: no width (the option's minimum applies)
    e.mass = (m % 8) * std::hypot(pa.x - pb.x, pa.y - pb.y) * 0.25;  // 0: a link
    e.normal = 0.01 * e.mass;
    e.tangential = 0.01 * e.mass;
    r.edges.push_back(e);
  }
  // The ink: a 32 x 32 grid of cells of the vertices' grid, from the remaining bytes.
  std::vector<uint8_t> cells(32 * 32, 0);
  for (size_t i = 0; i < cells.size(); ++i) cells[i] = (next() >> (i % 8)) & 1;
  auto on_ink = [&](double x, double y) {
    const int cx = static_cast<int>(std::floor(x / unit + 0.5)), cy = static_cast<int>(std::floor(y / unit + 0.5));
    if (cx < 0 || cy < 0 || cx >= 32 || cy >= 32) return false;
    return cells[cy * 32 + cx] != 0;
  };
  otvec::TidyOptions o;
  o.min_width = unit;
  if (mode & 1) o.curve_offset = 0;
  std::vector<otvec::WeightedPoint> ink;
  if (mode & 2)
    for (const otvec::Vec2& v : r.vertices) ink.push_back({v.x, v.y, 1.0, 0});
  const double mass = mass_of(r);
  if (mode & 4) otvec::tidy(r, o, ink, on_ink);
  else otvec::tidy(r, o, ink);
  if (std::abs(mass_of(r) - mass) > 1e-9 * std::max(1.0, mass)) std::abort();
  if (has_crossing(r)) std::abort();
  return 0;
}
