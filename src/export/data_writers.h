#pragma once
// Data formats: plain segments, JSON, DXF. Each writes to a path and throws on failure.

#include "otvec/export.h"

#include <string>

namespace otvec::detail {

// `x1 y1 x2 y2` a line, one line per kept edge.
void write_segments(const std::string& path, const Reconstruction& r);
// Vertices, edges with their costs, isolated vertices, polylines and totals.
void write_json(const std::string& path, const ExportInput& in);
// One LWPOLYLINE entity per polyline (y flipped for images, so that drawings stand upright).
void write_dxf(const std::string& path, const ExportInput& in);

} // namespace otvec::detail
