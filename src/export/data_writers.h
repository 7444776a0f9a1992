#pragma once
// Data formats: plain segments, JSON, DXF, each written to a stream.

#include "otvec/export.h"

#include <ostream>

namespace otvec::detail {

// `x1 y1 x2 y2` a line, one line per kept edge, or (curves) per chord of the flattened curves.
void write_segments(std::ostream& out, const Reconstruction& r, bool curves, double chord_error);
// Vertices, edges with their costs, isolated vertices, polylines, curves (when fitted) and totals.
void write_json(std::ostream& out, const ExportInput& in);
// DXF R2000: one LWPOLYLINE entity per drawn path (drawn_paths: joined, in pen order, a layer a
// width class), the curves flattened, or one SPLINE per curve path; images in mm (inches with
// Units::In) at the dpi, y flipped so that drawings stand upright; point sets as they are.
void write_dxf(std::ostream& out, const ExportInput& in, bool curves, const ExportOptions& options);

} // namespace otvec::detail
