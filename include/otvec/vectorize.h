#pragma once
//! \file vectorize.h
//! The pipeline of `otvec INPUT -o OUT.svg`: input -> points -> reconstruction -> clean-up, with
//! the command line's defaults. The command line, the benchmark and a library user all call it;
//! writing the result is the exporters' (export.h).

#include "otvec/curves.h"
#include "otvec/point_set.h"
#include "otvec/raster.h"
#include "otvec/reconstruct.h"
#include "otvec/tidy.h"

#include <functional>
#include <string>
#include <vector>

namespace otvec {

//! How the ink's width enters the reconstruction (images).
enum class InkWidth {
  Contract,  //!< each stroke contracted onto its centerline, each edge as wide as its ink
  Band,      //!< edges carry a band measure as wide as their ink
  None,      //!< the thesis's model on the raw pixels
};

//! Whether the clean-up runs.
enum class TidyMode {
  Auto,  //!< for images
  On,    //!< always
  Off,   //!< never
};

//! Which ink is traced as filled outlines (images in gray mode).
enum class TraceMode {
  Auto,        //!< the regions that are areas rather than strokes (much wider than the page's strokes)
  Centerline,  //!< none: every stroke as its centerline
  Outline,     //!< every region, as potrace does
};

//! The raster front end as the command line sets it: Otsu's threshold, the page flattened over
//! 30 px, stroke widths measured and strokes contracted, points merged within a quarter pixel
//! on images of over 200,000 ink pixels.
RasterOptions default_raster_options();

//! Everything the pipeline takes; every field has the command line's default.
struct VectorizeOptions {
  RasterOptions raster = default_raster_options();  //!< images: the front end (its width flags follow `width`)
  InkWidth width = InkWidth::Contract;              //!< images: how the ink's width is modelled
  //! Max RMS normal transport distance per edge, input units; < 0: automatic, that is (with no
  //! vertex target) 1 px for images, 0.6 px on speckled pages; for point sets a fifth of the
  //! median distance to the 8th nearest point, or 6 times the scatter across a densely sampled
  //! noisy line (pipeline/point_scale.h).
  double tolerance = -1;
  double tangential_tolerance = -1;   //!< < 0: 3 x the tolerance (with no vertex target)
  //! Drop groups of edges none of which reaches this relevance; < 0: automatic, that is 200 on
  //! speckled pages, 50 on other images, 0 (keep all) for point sets.
  double component_relevance = -1;
  double max_width = 0;               //!< > 0: edges carry a band measure of the optimal width up to this (point sets)
  TraceMode trace = TraceMode::Auto;  //!< images: which regions are filled outlines (outline/fill_regions.h)
  //! Max RMS distance of an outline's edges from the ink's boundary, input units; < 0: automatic (a third of a pixel)
  double outline_tolerance = -1;
  TidyMode tidy = TidyMode::Auto;     //!< the structure clean-up
  TidyOptions tidy_options;           //!< its scales (min_width: 1 px for images, 0 for point sets)
  //! The engine: target, levels, queue, relocation, T0, relevance, seed, threads, progress; its
  //! tolerances and component relevance come from the fields above.
  ReconstructOptions engine;
  bool curves = false;                //!< fit curves to the result and its levels (curves.h)
  double corner_angle = CurveOptions{}.corner_angle;  //!< ... cut at vertices turning by more, degrees
  //! ... within this RMS distance of the ink (or the polylines), input units; < 0: automatic, that is 0.5 px for
  //! images, and for point sets half the engine's tolerance
  double curve_tolerance = -1;
  size_t max_points = 0;              //!< point sets: keep a seeded random subset of at most this many (0: all)
  uint64_t max_memory = 0;            //!< refuse inputs needing more bytes (0: default_memory_limit())
  //! The reconstruction to run (empty: otvec's engine, reconstruct()); a baseline can stand in.
  std::function<ReconstructResult(const std::vector<WeightedPoint>&, const ReconstructOptions&)> reconstruct;
  //! Called with the name of each stage as it starts ("reading image", ...); may be empty.
  std::function<void(const std::string&)> stage;
};

//! What the pipeline made, with what it found on the way.
struct VectorizeResult {
  PointSet input;                 //!< the points reconstructed (an image's frame is its size)
  bool image = false;             //!< the input was an image
  double threshold = 0;           //!< images: the mass threshold applied
  bool inverted = false;          //!< images: read as light ink on a dark page
  size_t ink_pixels = 0;          //!< images: pixels above the threshold
  double speck_fraction = 0;      //!< images: share of the ink in specks
  size_t fill_regions = 0;        //!< images: ink regions traced as filled outlines (their points are not in `input`)
  double fill_share = 0;          //!< images: their share of the ink's mass
  double ink_left_out = 0;        //!< share of the input's mass in no drawn line (isolated vertices, filtered edges)
  ColourImage colour;             //!< images with RasterOptions::keep_colour: their colours (the edges' in Reconstruction::edge_colors)
  std::vector<std::string> warnings; //!< what the user should know, each naming the input
  ReconstructOptions engine;      //!< the engine's options as used (defaults resolved)
  ReconstructResult reconstruction; //!< the result and its levels, cleaned up
  bool tidied = false;            //!< the clean-up ran
  TidyStats tidy;                 //!< what the clean-up changed (on the result)
  double seconds_load = 0;        //!< reading the input
  double seconds_reconstruct = 0; //!< the engine
  double seconds_tidy = 0;        //!< the clean-up
  double seconds_curves = 0;      //!< the curve stage
  double seconds_outlines = 0;    //!< finding and tracing the filled areas
};

//! True when the file name is that of a text point set (.xy .xym .txt .csv).
bool looks_like_point_set(const std::string& path);

//! \brief Runs the pipeline on a file: a text point set by its name (unless its first bytes are
//! an image's), else an image.
//! \throw IoError for a file that cannot be read; InvalidInput for bad content or options, or an
//!        input over the memory limit (the message says which option raises it)
VectorizeResult vectorize_file(const std::string& path, const VectorizeOptions& options);

//! \brief Runs the pipeline on pixels in memory (a numpy array, a frame); `name` is used in
//! messages. The pixels of an image file give what vectorize_file gives on the file.
VectorizeResult vectorize_pixels(const PixelView& pixels, const VectorizeOptions& options, const std::string& name);

//! \brief Runs the pipeline on the bytes of an encoded image (read from a pipe); `name` is used in messages.
VectorizeResult vectorize_image_bytes(const std::vector<uint8_t>& bytes, const VectorizeOptions& options,
                                      const std::string& name);

//! \brief Runs the pipeline on an image already decoded into points (read_image_points).
VectorizeResult vectorize_raster(RasterPoints points, const VectorizeOptions& options, const std::string& name);

//! \brief Runs the pipeline on a point set; `name` is used in messages.
VectorizeResult vectorize_points(PointSet points, const VectorizeOptions& options, const std::string& name);

} // namespace otvec
