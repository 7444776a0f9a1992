#pragma once
//! \file tidy.h
//! Structure clean-up of a reconstruction's graph, at the scale of its strokes: dangling ends
//! that stop short of a stroke join it (T- and X-junctions), junctions closer than a stroke
//! width become one, spurs shorter than a stroke width go, and specks of ink become isolated
//! vertices. Plain data in and out.
#include "otvec/reconstruct.h"

#include <cstddef>

namespace otvec {

//! Scales of the clean-up, in stroke widths (an edge's `width`, or `min_width` where it has none).
struct TidyOptions {
  double snap = 1.5;       //!< a dangling end joins an edge this far ahead of it (0: off)
  double merge = 1.0;      //!< junctions joined by an edge this short become one vertex (0: off)
  double spur = 1.0;       //!< chains from an end to a junction this short are removed (0: off)
  double speck = 1.0;      //!< groups of edges with less ink than a stroke this many widths long become isolated vertices (0: off)
  double straighten = 0.75; //!< vertices of degree 2 this close to their neighbours' chord go, input units (0: off)
  double min_width = 1.0;  //!< the stroke width assumed for edges without one, input units
};

//! What tidy_structure() changed.
struct TidyStats {
  size_t snapped = 0;  //!< dangling ends joined to an edge
  size_t merged = 0;   //!< junction pairs made one
  size_t pruned = 0;   //!< spurs removed
  size_t straightened = 0; //!< kinks removed
  size_t specks = 0;   //!< groups of edges made isolated vertices
};

//! \brief Cleans up the graph of `r` in place. Mass is conserved (a removed spur's mass goes to
//! its junction vertex; a split edge's mass and costs are shared in proportion to length); no
//! change is made that would make two edges cross. `cost` and its parts stay the engine's.
TidyStats tidy_structure(Reconstruction& r, const TidyOptions& options);

} // namespace otvec
