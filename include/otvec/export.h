#pragma once
//! \file export.h
//! Writing a reconstruction as line art (SVG, PDF, PS, EPS, PNG through cairo) or as data
//! (segments text, JSON, DXF). Exporters see only the plain Reconstruction.

#include "otvec/atomic_file.h"
#include "otvec/plot_paths.h"
#include "otvec/point_set.h"
#include "otvec/reconstruct.h"

#include <iosfwd>
#include <optional>
#include <string>

namespace otvec {

//! Output formats.
enum class Format { Svg, Pdf, Ps, Eps, Png, Txt, Json, Dxf };

//! The format named by a file's extension (.svg .pdf .ps .eps .png .txt .json .dxf), if any.
std::optional<Format> format_from_path(const std::string& path);
//! The format of a name ("svg", "pdf", ...), if any.
std::optional<Format> format_from_name(const std::string& name);
//! The usual extension of a format, without the dot.
std::string format_extension(Format f);

//! The drawing's page: which part of the input plane it shows.
struct Page {
  double x0 = 0, y0 = 0;          //!< input coordinates of the page's top-left corner
  double width = 0, height = 0;   //!< size in input units (y points down, as in images and SVG)
};

//! \brief The page for an input: the image's frame when it has one, else the bounding box of the
//! points and the result with a margin of 5% of its diagonal. y points down in both.
Page page_for(const PointSet& input, const Reconstruction& r);

//! Which outputs draw the fitted curves (Reconstruction::curves) instead of the polylines.
enum class CurveUse {
  Auto,  //!< SVG, PDF, PS, EPS and PNG; the segment text and DXF keep the polylines
  On,    //!< every format: the segment text and DXF flattened (or DXF as SPLINEs)
  Off,   //!< none
};

//! The unit of an SVG's page size (its coordinates are always input units) and of a DXF's
//! coordinates (mm unless inches are asked for).
enum class Units { Px, Mm, In, Pt };

//! When chains meeting at a junction are drawn as one path.
enum class JoinMode {
  Auto,  //!< with round caps and joins, where joining changes nothing drawn
  On,    //!< always
  Off,   //!< never: every chain its own path
};

//! Line art options.
struct ExportOptions {
  double stroke_width = 1;        //!< line width in input units (ignored with auto_width)
  bool auto_width = false;        //!< each polyline as wide as its ink (see polyline_width)
  int width_classes = 4;          //!< with auto_width, the widths gathered into at most this many classes (0: one a path)
  std::string color = "#000000";  //!< stroke color, #rrggbb
  bool keep_color = false;        //!< each path in its ink's colour (Reconstruction::edge_colors, when kept); dots in `color`
  std::string background;         //!< page color, #rrggbb; empty: transparent (white for PDF/PS)
  double dpi = 96;                //!< input units per inch: 1 unit = 96/dpi px = 72/dpi pt
  Units units = Units::Px;        //!< the unit of the SVG's width and height; DXF in inches with In, else mm
  JoinMode join = JoinMode::Auto; //!< chains joined through junctions into long strokes
  bool order = true;              //!< paths ordered and turned to shorten pen-up travel
  bool draw_isolated = false;     //!< draw isolated vertices as dots, area proportional to mass
  double min_isolated_mass = 0;   //!< leave out isolated vertices lighter than this
  bool debug_layer = false;       //!< also draw input points, ghost edges, kept (green) and filtered (red) edges
  std::string round_caps = "round"; //!< line cap and join: "round", "butt" or "square"
  CurveUse curves = CurveUse::Auto; //!< where the fitted curves are drawn (when the result has them)
  double chord_error = 0.05;      //!< curves written as chords (segment text, DXF): their max distance from the curve, input units
  bool dxf_splines = false;       //!< curves in DXF as SPLINE entities instead of chords
};

//! True when `format` is written from the result's curves under these options.
bool uses_curves(Format format, const ExportOptions& options, const Reconstruction& result);

//! What to write, beside the result.
struct ExportInput {
  const Reconstruction& result;
  const PointSet& input;                  //!< the points the result came from (page, debug layer)
  std::string source_name;                //!< for the JSON, and the SVG's title (its file name)
  std::string options = {};               //!< the options the result was made with, for the SVG's metadata
};

//! \brief The paths the line art of `format` draws under these options: chains joined, widths
//! in classes, in pen order (what SVG, PDF, PS, EPS, PNG and DXF draw).
PlotPaths drawn_paths(Format format, const ExportInput& in, const ExportOptions& options);

//! \brief Writes the result to `path` in `format`, through a temporary file beside it renamed
//! into place when complete: a failure leaves no file behind.
//! \throw IoError naming the path when it cannot be written
void write_result(const std::string& path, Format format, const ExportInput& in, const ExportOptions& options);

//! \brief The bytes of the result in `format` (what write_result writes; for standard output).
//! \throw InvalidInput for bad options, std::runtime_error when cairo fails
std::string result_bytes(Format format, const ExportInput& in, const ExportOptions& options);

//! Writes the result as SVG to a stream (for standard output).
void write_svg(std::ostream& out, const ExportInput& in, const ExportOptions& options);

} // namespace otvec
