#pragma once
//! \file outlines.h
//! Filled areas as closed outlines: samples of each boundary loop reconstructed and simplified by
//! the transport engine (the thesis's own setting: a shape from samples of its boundary), then
//! optionally fitted with curves.

#include "otvec/curves.h"
#include "otvec/reconstruct.h"

#include <vector>

namespace otvec {

//! \brief Each loop (closed, its points in order along it, about evenly spaced) simplified: the
//! engine's vertices for the loop's points under `engine` (its tolerance the stop rule), in the
//! loop's order. A loop of a few points, or one the engine leaves without area, stays as given.
//! \throw InvalidInput for a non-finite point or options without a stop rule
std::vector<std::vector<Vec2>> simplify_outlines(const std::vector<std::vector<Vec2>>& loops, const ReconstructOptions& engine);

//! \brief Curves for closed outlines (see fit_curves): one closed path an outline of at least
//! three vertices, each fitted to its own loop of `ink` (the boundary samples, in the outlines'
//! order; none: the outline), corners kept. No two cross: a loop of a few sides that a curve
//! crosses (a pinhole by the edge) is left out, other crossing outlines keep their polygons.
std::vector<CurvePath> fit_outline_curves(const std::vector<std::vector<Vec2>>& outlines, const CurveOptions& options,
                                          const std::vector<std::vector<Vec2>>& ink);

//! The outlines as a reconstruction of cycles (each outline's vertices, an edge from each to the next).
Reconstruction outline_cycles(const std::vector<std::vector<Vec2>>& outlines);

} // namespace otvec
