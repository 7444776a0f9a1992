#pragma once
// The boundaries of a binary image's regions as closed loops through the midpoints between ink
// and page pixels (marching squares; diagonal neighbours of ink are joined, as 8-connected
// regions are).
#include "otvec/geometry.h"

#include <cstdint>
#include <vector>

namespace otvec::detail {

//! \brief Every boundary of the regions of `on` (row-major, `width` x `height`, nonzero: inside),
//! each loop with the inside on its left in y-down coordinates (outer boundaries run counter-
//! clockwise on the screen, holes clockwise), not repeating its first point; pixel (x, y)'s centre
//! is at ((x + 0.5) unit, (y + 0.5) unit). Loops in the order of their top-left points.
std::vector<std::vector<Vec2>> boundary_loops(const std::vector<uint8_t>& on, int width, int height, double unit);

//! The signed area a closed loop encloses (shoelace formula; positive when it runs clockwise on
//! the screen, y down).
double loop_area(const std::vector<Vec2>& loop);

} // namespace otvec::detail
