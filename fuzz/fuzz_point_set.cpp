// libFuzzer target: the text point-set reader must accept or reject any bytes, never crash.
#include "otvec/errors.h"
#include "otvec/point_set.h"

#include <cmath>
#include <cstdint>
#include <cstdlib>
#include <sstream>
#include <string>

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  std::istringstream in(std::string(reinterpret_cast<const char*>(data), size));
  try {
    const otvec::PointSet s = otvec::read_point_set(in, "fuzz", size % 3 == 0 ? 5 : 0);
    for (const otvec::WeightedPoint& p : s.points)
      if (!std::isfinite(p.x) || !std::isfinite(p.y) || !(p.mass > 0)) std::abort();  // the reader's promise
  } catch (const otvec::InvalidInput&) {
  }
  return 0;
}
