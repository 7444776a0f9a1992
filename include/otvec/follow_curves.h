#pragma once
//! \file follow_curves.h
//! Puts back on the ink the middle of edges that cut across a curve: where a vertex of degree 2
//! turns by a moderate angle and the ink beside the middle of an adjacent edge lies off that
//! edge, the edge is split at the ink. A polygon vertex on a smooth turn then stops reading as
//! a corner; a true corner, whose sides are straight, is left alone.
#include "otvec/reconstruct.h"

#include <cstddef>
#include <span>

namespace otvec {

//! When follow_curves() splits an edge.
struct FollowCurvesOptions {
  double min_turn = 20;     //!< degrees: a vertex of degree 2 turning less is on a straight run
  double max_turn = 70;     //!< degrees: a vertex turning more is a corner
  double min_offset = 0.25; //!< input units: the ink's mean offset from the edge's middle that calls for a split
  double min_length = 4;    //!< input units: shorter edges are not split
};

//! \brief Splits edges of `r` next to moderately turning vertices at the ink of `points` (the
//! points the reconstruction was made from). Each half keeps half the edge's mass and costs;
//! no split is made that would make two edges cross. Returns the number of edges split.
size_t follow_curves(Reconstruction& r, std::span<const WeightedPoint> points, const FollowCurvesOptions& options = {});

} // namespace otvec
