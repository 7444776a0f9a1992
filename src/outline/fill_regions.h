#pragma once
// Which parts of a page's ink are areas (a silhouette, black hair, a logo) rather than strokes:
// whole connected regions of the ink mask, each decided from how much of it is far wider than
// the page's strokes.
#include "otvec/ink_mask.h"

#include <cstddef>
#include <vector>

namespace otvec::detail {

//! The ink regions traced as filled outlines.
struct FillRegions {
  std::vector<uint8_t> fill;   //!< row-major like the mask: 1 on a pixel of a filled region (empty when none is)
  size_t regions = 0;          //!< filled regions
  size_t pixels = 0;           //!< their pixels
  double stroke_radius = 0;    //!< the page's stroke half-width: the median distance from its strokes' axes to the page, pixels
  double thick_radius = 0;     //!< a region is an area when over half of it lies in discs this wide that fit in the ink
};

//! \brief The regions of `mask` (8-connected) that are areas: over half of their pixels in discs
//! of radius R inside the ink (R twice the page's stroke half-width, at least 3 px), their widest
//! disc 2.5 times R, and that thick part not itself a long stroke (a thick lace among thin
//! lines). The page's strokes are its largest regions at least 8 times as long as they are wide.
//! With `all`, every region (outline tracing).
FillRegions fill_regions(const InkMask& mask, bool all);

//! The narrowest stroke width, pixels (2 D - 1 at a ridge pixel D from the page), that a region
//! traced as an area has somewhere: a page whose strokes are all narrower has none.
double narrowest_area_width();

} // namespace otvec::detail
