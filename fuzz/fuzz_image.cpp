// libFuzzer target: bytes -> image decode -> weighted points, with contraction; never a crash.
#include "otvec/errors.h"
#include "otvec/raster.h"

#include <cmath>
#include <cstdint>
#include <cstdlib>
#include <vector>

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  const std::vector<uint8_t> bytes(data, data + size);
  otvec::RasterOptions o;
  o.max_pixels = 1 << 20;
  o.threshold_kind = size % 2 ? otvec::ThresholdKind::Otsu : otvec::ThresholdKind::None;
  o.stroke_widths = o.contract = size % 3 != 0;
  o.background_radius = size % 5 == 0 ? 0 : 8;
  o.mode = size % 7 == 0 ? otvec::RasterMode::Gradient : otvec::RasterMode::Gray;
  // Crops near int's limits (x + width must not wrap past the bounds check), and plain ones.
  if (size % 11 == 0) o.crop = {2147483647 - static_cast<int>(size % 5), 0, 10, 10};
  if (size % 13 == 0) o.crop = {static_cast<int>(size % 3), static_cast<int>(size % 4), 5, 2147483647};
  if (size % 17 == 0) o.crop = {1, 1, 3, 3};
  try {
    const otvec::RasterPoints rp = otvec::decode_image_points(bytes, "fuzz", o);
    for (const otvec::WeightedPoint& p : rp.points.points)
      if (!std::isfinite(p.x) || !std::isfinite(p.y) || !(p.mass > 0)) std::abort();
  } catch (const otvec::InvalidInput&) {
  }
  return 0;
}
