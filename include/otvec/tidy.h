#pragma once
//! \file tidy.h
//! Structure clean-up of a reconstruction's graph, at the scale of its strokes: dangling ends
//! that stop short of a stroke join it (T- and X-junctions; given the ink's
//! darkness, a lighter line, hatching, only where it goes on across it), ends across a gap
//! in the ink join each other, paths that pass over each other's ink join there, junctions
//! closer than a stroke width become one, doubled strokes become one, spurs shorter than a
//! stroke width go, specks of ink become isolated vertices, and (given the ink) acute forks close
//! where their arms meet and edges that cut across a curve are split at it. Plain data in and out.
#include "otvec/reconstruct.h"

#include <cstddef>
#include <functional>
#include <span>

namespace otvec {

//! Scales of the clean-up, in stroke widths (an edge's `width`, or `min_width` where it has none).
struct TidyOptions {
  double snap = 1.0;       //!< a dangling end joins an edge this far ahead of it (0: off)
  double snap_ink = 4.0;   //!< ... or this far, given where the ink lies, when the join runs over ink all the way (a stroke stopping short inside a junction's blob)
  double snap_ink_max = 30; //!< ... but never farther than this over ink, input units (in a wide brush stroke the ink runs on and says little)
  double bridge = 2.0;     //!< two dangling ends this far apart that face each other, or whose directions meet ahead of both, or (given the ink) the two ends of one long chain running the same way over ink between them, are joined (0: off)
  double cross = 1.0;      //!< given the ink: two paths passing this close over ink without meeting are joined there (0: off)
  double undouble = 1.25;  //!< of two chains between the same junctions (or from one junction to two ends) that stay this close to each other, the lighter goes, and so does a separate path this close to a longer stroke all along; given the ink, of two chains between the same junctions one mostly across the page goes beside one along the ink (0: off, and so is the removal of small loops)
  double merge = 1.0;      //!< junctions joined by an edge this short become one vertex (0: off)
  bool fork = true;        //!< given the ink: an acute fork's junction moves to where its arms' courses meet (false: off)
  double spur = 1.0;       //!< chains from an end to a junction this short are removed (0: off)
  double speck = 1.0;      //!< groups of edges with less ink than a stroke this many widths long become isolated vertices (0: off)
  double straighten = 0.75; //!< vertices of degree 2 this close to their neighbours' chord go, input units (0: off)
  double fold = 1.0;       //!< a path turning back at both ends of an edge this many stroke widths long (a Z) loses one of the two vertices (0: off)
  double min_width = 1.0;  //!< the stroke width assumed for edges without one, input units
  //! Given the ink: an edge next to a vertex of degree 2 turning by curve_min_turn to
  //! curve_max_turn degrees is split at the ink when the ink beside its middle lies this far off
  //! it on average, input units (0: off). A polygon vertex on a smooth turn then stops reading as
  //! a corner; a corner between straight sides stays.
  double curve_offset = 0.25;
  double curve_min_turn = 20;   //!< degrees: a vertex turning less is on a straight run
  double curve_max_turn = 70;   //!< degrees: a vertex turning more is a corner
  double curve_min_length = 4;  //!< input units: shorter edges are not split for a curve
  //! Given the ink: a vertex of degree 2 turning by bend_min_turn to curve_max_turn degrees
  //! whose ink passes over curve_offset inside it (a rounded bend, not a corner) becomes two
  //! vertices where a circle through the ink touches its edges; one whose ink passes inside it
  //! by less moves onto the ink (0: off).
  double bend_min_turn = 30;
};

//! What tidy() changed.
struct TidyStats {
  size_t snapped = 0;  //!< dangling ends joined to an edge
  size_t light = 0;    //!< ends of light lines (hatching) left at the darker stroke they stop at
  size_t bridged = 0;  //!< pairs of dangling ends joined across a gap
  size_t undoubled = 0; //!< doubled chains removed
  size_t strays = 0;   //!< separate paths removed that doubled a longer stroke
  size_t loops = 0;    //!< small loops (specks ringed by edges) removed
  size_t crossed = 0;  //!< pairs of paths joined where they pass over one another's ink
  size_t merged = 0;   //!< junction pairs made one
  size_t pruned = 0;   //!< spurs removed
  size_t forks = 0;    //!< acute forks' junctions moved to where their arms meet
  size_t straightened = 0; //!< kinks removed
  size_t unfolded = 0;     //!< switchbacks removed
  size_t specks = 0;   //!< groups of edges made isolated vertices
  size_t rounded = 0;  //!< vertices at rounded bends made two
  size_t settled = 0;  //!< vertices at bends moved inward onto the ink
  size_t curved = 0;   //!< edges split at the ink of a curve
};

//! \brief Cleans up the graph of `r` in place. Mass is conserved (a removed spur's mass goes to
//! its junction vertex; a split edge's mass and costs are shared in proportion to length); no
//! change is made that would make two edges cross. `cost` and its parts stay the engine's.
//! \param ink the points `r` was made from, for following curves (empty: that step is skipped)
//! \param on_ink where the ink lies: true at a point over ink (empty: not known)
//! \param darkness the ink's darkness at a point, in [0, 1] (empty: not known); a line lighter than
//!        the stroke it stops at (hatching) then joins it only where another goes on across it
TidyStats tidy(Reconstruction& r, const TidyOptions& options, std::span<const WeightedPoint> ink = {},
                         const std::function<bool(double, double)>& on_ink = {},
                         const std::function<double(double, double)>& darkness = {});

} // namespace otvec
