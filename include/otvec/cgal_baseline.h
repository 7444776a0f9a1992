#pragma once
//! \file cgal_baseline.h
//! CGAL's Optimal_transportation_reconstruction_2 on the same input and options: the baseline
//! otvec measures itself against (for comparisons, tests and the benchmark; not used by the engine).

#include "otvec/reconstruct.h"

namespace otvec {

//! \brief Runs CGAL's package with options.target_vertices (or options.tolerance), sample_size,
//! relevance and seed; CGAL relocates twice after every collapse (its default).
//! The result's cost is CGAL's own cost of its own plan, summed as Eq. 2.6 does.
//! Isolated vertices carry mass 0 (CGAL does not expose vertex masses).
//! \throw InvalidInput as reconstruct()
ReconstructResult reconstruct_with_cgal(const std::vector<WeightedPoint>& points, const ReconstructOptions& options);

} // namespace otvec
