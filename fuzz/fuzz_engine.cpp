// libFuzzer target: the engine on tiny point sets made from bytes (duplicates, collinear runs,
// huge and tiny magnitudes); it must end with a valid triangulation and conserve mass.
#include "otvec/errors.h"
#include "otvec/reconstruct.h"

#include <cmath>
#include <cstdint>
#include <cstdlib>
#include <cstring>
#include <vector>

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  if (size < 2) return 0;
  const uint8_t mode = data[0], scale_byte = data[1];
  data += 2;
  size -= 2;
  // Each point: two int16 coordinates and a mass byte.
  const double scale = std::ldexp(1.0, static_cast<int>(scale_byte % 80) - 40);  // 2^-40 .. 2^39
  std::vector<otvec::WeightedPoint> pts;
  double mass = 0;
  for (size_t i = 0; i + 5 <= size && pts.size() < 96; i += 5) {
    int16_t x, y;
    std::memcpy(&x, data + i, 2);
    std::memcpy(&y, data + i + 2, 2);
    const double m = 0.25 + data[i + 4] / 32.0;
    pts.push_back({x * scale, y * scale, m, 0});
    mass += m;
  }
  if (pts.empty()) return 0;
  otvec::ReconstructOptions o;
  o.validate = true;
  o.seed = mode;
  o.sample_size = mode & 1 ? 0 : 10;
  if (mode & 2) o.tolerance = 8 * scale;
  else o.target_vertices = 1 + mode % 9;
  o.relocate_every_step = mode & 4;
  o.relevance = mode & 8 ? 1.0 : 0.0;
  try {
    const otvec::ReconstructResult r = otvec::reconstruct(pts, o);
    double out = 0;
    for (const auto& e : r.result.edges) out += e.mass;
    for (const auto& e : r.result.filtered_edges) out += e.mass;
    for (double v : r.result.vertex_mass) out += v;
    if (std::abs(out - mass) > 1e-9 * mass) std::abort();
    if (!std::isfinite(r.result.cost)) std::abort();
  } catch (const otvec::InvalidInput&) {
  }
  return 0;
}
