#pragma once
//! \file curves.h
//! The curve stage: each polyline of a reconstruction becomes cubic Bezier pieces and straight
//! segments (Schneider's least-squares fit, Graphics Gems 1990), smooth (G1) where the polyline
//! bends gently and sharp at its corners, its ends and junctions where they were.

#include "otvec/polylines.h"
#include "otvec/reconstruction.h"

#include <span>
#include <vector>

namespace otvec {

//! How curves are fitted.
struct CurveOptions {
  //! A polyline vertex turning by more than this many degrees is a corner (the fit is cut there).
  double corner_angle = 30;
  //! RMS distance of each piece from the ink (averaged along the stroke; or the polyline's own
  //! RMS distance from the same ink, where that is more), or without ink from the polyline,
  //! input units; no sample farther than 1.25 times it.
  double tolerance = 0.5;
};

//! \brief Fits r.curves to r's polylines (chain_polylines' order), replacing what was there.
//! Every path starts at its polyline's first vertex and ends at its last, and is cut at its
//! corners; between them the curve follows the ink (each ink point counted for its nearest
//! edge, averaged along the stroke) within `tolerance` in as few pieces as it allows, or
//! without ink the polyline; at a node not marked a corner the tangents of the two pieces are
//! parallel.
//! \param ink the points r was made from (empty: the polylines are fitted)
void fit_curves(Reconstruction& r, const CurveOptions& options, std::span<const WeightedPoint> ink = {});

//! \brief A polyline of r as a path of straight pieces (control points at each piece's ends,
//! every node a corner); closed when the polyline is, its width left 0.
CurvePath polyline_path(const Reconstruction& r, const Polyline& polyline);

//! \brief Points along a path, each piece cut into chords no farther than `chord_error` from it
//! (straight pieces are one chord); the first point is the path's start.
std::vector<Vec2> flatten_curve(const CurvePath& path, double chord_error);

//! On-curve nodes of the paths (the ends of their pieces, and the starts of open ones).
size_t curve_nodes(const std::vector<CurvePath>& paths);

} // namespace otvec
