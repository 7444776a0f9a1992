#pragma once
//! \file ink_mask.h
//! Which pixels of an image are ink: a plain bitmap.
#include <algorithm>
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <vector>

namespace otvec {

//! Which pixels of an image are ink.
struct InkMask {
  int width = 0;                //!< columns
  int height = 0;               //!< rows
  std::vector<uint8_t> ink;     //!< row-major, 1 for ink, 0 for background
  double unit = 1;              //!< a pixel's side in the frame's units (1 / the image's scale)

  //! Number of ink pixels.
  size_t count() const { return static_cast<size_t>(std::count(ink.begin(), ink.end(), uint8_t{1})); }
  //! True when the pixel under frame point (x, y) is ink.
  bool covers(double x, double y) const {
    const double cx = std::floor(x / unit), cy = std::floor(y / unit);
    if (!(cx >= 0 && cy >= 0 && cx < width && cy < height)) return false;
    return ink[static_cast<size_t>(cy) * width + static_cast<size_t>(cx)] != 0;
  }
};

} // namespace otvec
