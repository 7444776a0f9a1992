#pragma once
//! \file ink_mask.h
//! Which pixels of an image are ink, and how dark: a plain byte map.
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
  std::vector<uint8_t> ink;     //!< row-major: 0 for background, else the ink's darkness, 1 (faintest or not known) to 255 (full)
  double unit = 1;              //!< a pixel's side in the frame's units (1 / the image's scale)

  //! Number of ink pixels.
  size_t count() const { return ink.size() - static_cast<size_t>(std::count(ink.begin(), ink.end(), uint8_t{0})); }
  //! The byte of the pixel under frame point (x, y) (0 outside the image).
  uint8_t at(double x, double y) const {
    const double cx = std::floor(x / unit), cy = std::floor(y / unit);
    if (!(cx >= 0 && cy >= 0 && cx < width && cy < height)) return 0;
    return ink[static_cast<size_t>(cy) * width + static_cast<size_t>(cx)];
  }
  //! True when the pixel under frame point (x, y) is ink.
  bool covers(double x, double y) const { return at(x, y) != 0; }
  //! The darkness of the pixel under frame point (x, y) in [0, 1] (0: background).
  double darkness(double x, double y) const { return at(x, y) / 255.0; }
};

} // namespace otvec
