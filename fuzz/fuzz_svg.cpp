// libFuzzer target: compare's SVG reader on any bytes (never a crash, only finite coordinates),
// and the transport cost of a few points onto what it read.
#include "otvec/drawing_cost.h"
#include "otvec/errors.h"
#include "otvec/svg_read.h"

#include <cmath>
#include <cstdint>
#include <cstdlib>
#include <string>

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  const std::string text(reinterpret_cast<const char*>(data), size);
  try {
    const otvec::SvgDrawing d = otvec::parse_svg_drawing(text, "fuzz.svg", 64, 48);
    std::vector<std::vector<otvec::Vec2>> lines;
    size_t nodes = 0;
    for (const otvec::SvgPolyline& l : d.polylines) {
      for (const otvec::Vec2& p : l.points)
        if (!std::isfinite(p.x) || !std::isfinite(p.y)) std::abort();  // the reader's promise
      nodes += l.points.size();
      lines.push_back(l.points);
    }
    if (nodes > 200000) return 0;  // (a huge drawing: its cost is not this target's business)
    const std::vector<otvec::WeightedPoint> pts = {{1.5, 2.5, 1}, {30, 20, 2}, {60, 40, 0.5}};
    const otvec::DrawingCost c = otvec::drawing_transport_cost(pts, lines, d.dots);
    if (std::isnan(c.cost)) std::abort();
  } catch (const otvec::InvalidInput&) {
  }
  return 0;
}
