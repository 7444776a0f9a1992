#pragma once
//! \file reconstruct.h
//! Optimal-transport reconstruction and simplification of a weighted point set
//! (de Goes, Cohen-Steiner, Alliez, Desbrun; thesis chapters 2-3).

#include "otvec/point_set.h"
#include "otvec/reconstruction.h"
#include "otvec/transport_cost.h"

#include <cstddef>
#include <cstdint>
#include <functional>
#include <utility>
#include <vector>

namespace otvec {

//! The measure an edge carries (width-aware transport).
enum class WidthModel {
  None,   //!< a uniform measure on the segment (the thesis)
  Free,   //!< a uniform measure on a band of the optimal width in [0, max_width]
  Prior,  //!< a band as wide as its points' stroke width (WeightedPoint::width), within width_slack
};

//! Tuning of reconstruct(); every field has a usable default.
struct ReconstructOptions {
  size_t target_vertices = 0;      //!< stop at this many vertices (pins not counted); 0: no target
  double tolerance = 0;            //!< max RMS normal transport distance per simplex, input units; 0: off
  double tangential_tolerance = 0; //!< max RMS tangential transport distance per edge; 0: off
  std::vector<size_t> levels;      //!< extra vertex counts at which to keep a result (fine to coarse)
  size_t sample_size = 10;         //!< multiple-choice sample (Sec. 3.6.2); 0: exhaustive queue throughout
  bool lazy_updates = true;        //!< exhaustive queue: evaluate changed vertices again when they reach the top
  //! Multiple choice by tolerance: rounds whose candidates are picked and simulated at once (on
  //! all threads; the result does not depend on the count). 0: automatic, that is 8 on inputs
  //! of more than 200,000 distinct points, else 1 (a round at a time).
  size_t batch_rounds = 0;
  size_t relocation_steps = 100;   //!< relocate vertices during the last this-many collapses (Sec. 3.6.3)
  bool relocate_every_step = false;//!< relocate after every collapse
  size_t final_relocation_rounds = 5; //!< rounds of relocation of every vertex once simplification ends
  //! Build T0 from a random subset of this many points (Sec. 3.6.1). 0: automatic, that is all
  //! points, unless a vertex target is set and the input has more than init_per_vertex times
  //! the largest vertex count asked for (and more than init_min points): then that many.
  size_t init_points = 0;
  size_t init_per_vertex = 20;     //!< automatic T0: this many points per vertex asked for; 0: always all points
  size_t init_min = 20000;         //!< automatic T0: never fewer points than this
  //! Build T0 from one point per grid cell of this side (the one nearest the cell's mass
  //! centroid; all points keep their mass), or per cell of twice the side where its points lie
  //! along a line crossing it. 0: automatic, that is 4 x tolerance when stopping by tolerance (no
  //! vertex target) on more than init_cell_min_points distinct points, else all points;
  //! negative: never. Not used with init_points or an automatic random subset.
  double init_cell = 0;
  size_t init_cell_min_points = 200000; //!< automatic grid T0: only on inputs of more distinct points
  double relevance = 0;            //!< drop solid edges whose relevance is below this (Sec. 3.5); 0: keep all
  double component_relevance = 0;  //!< drop connected groups of edges none of which reaches this relevance; 0: keep
  //! A group of edges that component_relevance would drop is kept when this returns true for its
  //! edges (as segments); empty: dropped. The vectorizer keeps a group that lies on ink all along.
  std::function<bool(const std::vector<std::pair<Vec2, Vec2>>&)> keep_component;
  WidthModel width_model = WidthModel::None; //!< what an edge's measure is: a segment, or a band
  double max_width = 0;            //!< WidthModel::Free: the largest width of an edge's measure
  double width_slack = 0.25;       //!< WidthModel::Prior: an edge's width stays in [(1 - s) w, (1 + s) w]
  uint64_t seed = 1;               //!< seed of every random choice
  unsigned threads = 0;            //!< threads simulating candidate collapses (same result for any count); 0: the cores, at most 8
  bool prune_by_bounds = true;     //!< to a vertex target: skip candidates a cheap lower bound rules out (same result; false to compare)
  bool reuse_simulations = true;   //!< one thread: apply the chosen collapse from its simulation, not a new one (same result; false to compare)
  bool trim_stencil = true;        //!< leave out of a change's update stencil the vertices beyond ring edges that keep their points (same result; false to compare)
  bool keep_triangulation = false; //!< also return the final triangulation's ghost edges (debug layer)
  bool validate = false;           //!< check the triangulation after every collapse (slow; for tests)
  //! Called now and then with (collapses done, collapses expected); may be empty.
  std::function<void(size_t, size_t)> progress;
};

//! Counters and timings of a run.
struct ReconstructStats {
  size_t input_points = 0;       //!< points given
  size_t distinct_points = 0;    //!< after merging coincident points
  size_t initial_vertices = 0;   //!< vertices of T0 (pins not counted)
  size_t collapses = 0;          //!< half-edge collapses done
  size_t flips = 0;              //!< edge flips done to make collapses possible (Sec. 3.3.1)
  size_t relocations = 0;        //!< vertex moves accepted (Sec. 3.4)
  size_t simulations = 0;        //!< collapses simulated
  size_t blocked = 0;            //!< simulated collapses that flips could not make valid
  size_t pruned = 0;             //!< collapses not simulated in full: a lower bound of their cost change ruled them out
  size_t tolerance_rejections = 0; //!< simulated collapses rejected by the tolerance
  size_t known_failures = 0;     //!< collapses not simulated again: they failed and nothing near them changed since
  double seconds_triangulate = 0;  //!< Delaunay and the initial plan
  double seconds_simplify = 0;     //!< the collapse loop, relocation included
  double seconds_extract = 0;      //!< building the results
  double seconds_exhaustive = 0;   //!< part of seconds_simplify spent with the exhaustive queue
  size_t exhaustive_from = 0;      //!< vertex count at which the exhaustive queue took over (0: never)
};

//! What reconstruct() returns.
struct ReconstructResult {
  Reconstruction result;               //!< at the target (or where the tolerance stopped it)
  std::vector<Reconstruction> levels;  //!< one per requested level, in the order asked
  ReconstructStats stats;              //!< counters and timings
};

//! \brief Reconstructs a point set as vertices and edges minimizing the W2 transport cost.
//! \param points the input, masses > 0 (coincident points merge their mass)
//! \param options target count and/or tolerance, and the tuning of the algorithm
//! \pre options.target_vertices > 0 or options.tolerance > 0 or options.tangential_tolerance > 0
//! \throw InvalidInput for an empty set, a non-finite coordinate, a mass <= 0, or no stop rule
ReconstructResult reconstruct(const std::vector<WeightedPoint>& points, const ReconstructOptions& options);

} // namespace otvec
