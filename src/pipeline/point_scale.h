#pragma once
// How far apart a point set's points lie, and how far they scatter off its lines: the scales its
// default tolerance follows.
#include "otvec/geometry.h"

#include <span>

namespace otvec::detail {

struct PointScale {
  //! The median distance from a point to its 8th nearest other point (0 when fewer than two
  //! points, or most lie on top of others).
  double spacing = 0;
  //! The scatter across the set's lines: at the smallest neighbourhood (8, 16, 32 or 64 nearest)
  //! where the points lie along a line (the median of their spread across it under a fifth of
  //! that along it), the median spread across (RMS); 0 when no such neighbourhood.
  double noise = 0;
};

//! The scales of `points`, measured among up to `samples` points spread evenly through the list
//! (on a denser set, at that many points' resolution).
PointScale point_scale(std::span<const WeightedPoint> points, size_t samples = 8192);

} // namespace otvec::detail
