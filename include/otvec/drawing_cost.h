#pragma once
//! \file drawing_cost.h
//! The transport cost of points onto a drawing that has no triangulation (any tool's polylines):
//! the W2 cost of Eq. 2.6 under the assignment of Sec. 2.4 (nearest segment or dot, then per
//! segment the cheaper of keeping its points and sending each to its nearest endpoint).
//! A closed polyline repeats its first point at its end.
#include "otvec/point_set.h"
#include "otvec/transport_cost.h"
#include <limits>
#include <span>
#include <vector>

namespace otvec {

//! The cost of a drawing, as Reconstruction reports it.
struct DrawingCost {
  double cost = std::numeric_limits<double>::infinity();  //!< W2, the square root of every simplex's squared cost
  double normal_cost = 0;      //!< square root of the normal parts (edges' N^2 and vertices')
  double tangential_cost = 0;  //!< square root of the edges' T^2
  size_t segments = 0;         //!< segments the points were assigned among
  size_t solid_segments = 0;   //!< segments that kept their points
};

//! \brief W2 cost of the points to a uniform measure on the polylines' segments (thesis widths:
//! bare segments) and a point measure on each dot. Infinite when there is nothing to go to.
DrawingCost drawing_transport_cost(std::span<const WeightedPoint> points,
                                   const std::vector<std::vector<Vec2>>& polylines,
                                   const std::vector<Vec2>& dots);

} // namespace otvec
