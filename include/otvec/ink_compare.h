#pragma once
//! \file ink_compare.h
//! Ink masks and the raster fidelity scores of `otvec compare`: F-measure within a radius, IoU,
//! Chamfer and Hausdorff distances between two sets of ink pixels.
#include "otvec/ink_mask.h"

#include <cstddef>
#include <cstdint>
#include <string>
#include <vector>

namespace otvec {

//! \brief Renders an SVG file at the given size with librsvg (fitted to the viewport as a
//! browser would), composited on white; ink is every pixel at least half dark.
//! \throw IoError or InvalidInput naming the file when it cannot be read or rendered
InkMask render_svg_ink(const std::string& path, int width, int height);

//! How well one ink set matches another.
struct InkScores {
  double precision = 0;    //!< share of result ink within the radius of reference ink
  double recall = 0;       //!< share of reference ink within the radius of result ink
  double f = 0;            //!< harmonic mean of the two
  double iou = 0;          //!< pixels in both over pixels in either
  double chamfer = 0;      //!< symmetric Chamfer distance: mean of the two mean nearest-ink distances, pixels
  double chamfer_p95 = 0;  //!< 95th percentile of the nearest-ink distances of both sets, pixels
  double hausdorff = 0;    //!< largest nearest-ink distance of either set, pixels
  size_t reference_pixels = 0;  //!< ink pixels of the reference
  size_t result_pixels = 0;     //!< ink pixels of the result
};

//! \brief Scores a result's ink against the reference ink of the same size. An empty set has
//! infinite distances and scores 0.
//! \param radius tolerance of precision and recall, pixels
InkScores compare_ink(const InkMask& reference, const InkMask& result, double radius);

} // namespace otvec
