#pragma once
//! \file plot_paths.h
//! The paths as the line-art exporters draw them: chains joined through junctions into long
//! strokes, their widths gathered into a few classes, and ordered and turned so that a pen
//! plotter or a laser travels little between them.

#include "otvec/reconstruction.h"

#include <cstddef>
#include <vector>

namespace otvec {

//! How the drawn paths are made from a reconstruction.
struct PlotOptions {
  bool curves = false;     //!< draw r.curves (one per chain_polylines entry) instead of the polylines
  bool join = true;        //!< join chains that meet at a junction into one path, the straightest pairs first (same width class only)
  bool order = true;       //!< order and turn the paths to shorten pen-up travel (nearest neighbour, then 2-opt)
  bool auto_width = true;  //!< each path as wide as its ink (polyline_width); false: every path `stroke_width`
  double stroke_width = 1; //!< the width of every path without auto_width, input units
  int width_classes = 4;   //!< with auto_width, the widths gathered into at most this many classes (0: each path its own)
  bool colors = false;     //!< each path in its ink's colour (r.edge_colors, 16 levels a channel); joins only within one colour
};

//! What the exporters draw.
struct PlotPaths {
  std::vector<CurvePath> paths;      //!< in drawing order; a polyline is a path of straight pieces; width: its class's
  std::vector<int> width_class;      //!< for each path, its index in class_widths
  std::vector<double> class_widths;  //!< the stroke width of each class, input units, rounded to 0.001, ascending
  std::vector<uint32_t> colors;      //!< with PlotOptions::colors, each path's 0xRRGGBB; else empty
  bool curves = false;               //!< the paths are the fitted curves (and the filled areas are drawn from theirs)
  double travel = 0;                 //!< pen-up travel: the sum of the jumps from each path's end to the next one's start
};

//! \brief The drawn paths of `r`: every kept edge (or curve piece) exactly once.
PlotPaths plot_paths(const Reconstruction& r, const PlotOptions& options);

//! \brief The pen-up travel of paths drawn in this order (each from its start to its end).
double pen_travel(const std::vector<CurvePath>& paths);

//! The end point of a path (its start when closed).
Vec2 path_end(const CurvePath& path);

//! The same path drawn the other way.
CurvePath reversed(const CurvePath& path);

} // namespace otvec
