#pragma once
// Where fitted curves cross: the clean-up leaves no two edges crossing, and the curves keep it so.
#include "otvec/reconstruction.h"

#include <vector>

namespace otvec::detail {

//! For each path, whether its curve (flattened to `chord_error`) crosses another path's or its
//! own, away from the nodes they share.
std::vector<char> crossing_paths(const std::vector<CurvePath>& paths, double chord_error);

} // namespace otvec::detail
