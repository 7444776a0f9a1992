#pragma once
// The ink along each polyline, for the curve fit: every ink point goes to its nearest edge
// (within a stroke's reach), at the arc length of its projection on that edge's polyline, and
// the points of each short stretch of arc are averaged into one sample of the ink's centreline.
#include "otvec/polylines.h"
#include "otvec/reconstruction.h"

#include <span>
#include <vector>

namespace otvec::detail {

//! One polyline's ink: samples in increasing arc length from its first vertex.
struct InkAlong {
  std::vector<double> s;  //!< arc length along the polyline
  std::vector<Vec2> p;    //!< the mean ink point there
};

//! The ink along each of `polylines` (chain_polylines(r)); points projecting past a polyline's
//! open ends (the blob of a junction or an end) are left out.
std::vector<InkAlong> ink_along(const Reconstruction& r, const std::vector<Polyline>& polylines,
                                std::span<const WeightedPoint> ink);

} // namespace otvec::detail
