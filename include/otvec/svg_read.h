#pragma once
//! \file svg_read.h
//! Reading any tool's SVG as drawn geometry (for `otvec compare`): its size in path commands and
//! nodes, and its shapes flattened to polylines in the coordinates of the image it traces.
#include "otvec/transport_cost.h"
#include <cstddef>
#include <string>
#include <vector>

namespace otvec {

//! A drawn shape flattened to a polyline, in image pixels.
struct SvgPolyline {
  std::vector<Vec2> points;  //!< vertices in drawing order
  bool closed = false;       //!< true when the last point joins the first
  bool filled = false;       //!< true when the shape has a fill (an outline), false for a bare stroke
};

//! What an SVG draws, measured as `otvec compare` reports it.
struct SvgDrawing {
  size_t paths = 0;      //!< drawing elements: path, line, polyline, polygon, rect, circle, ellipse
  size_t nodes = 0;      //!< on-curve points: the end point of every segment command, and each point of a shape
  size_t controls = 0;   //!< off-curve control points of curve commands (C, S, Q)
  size_t bytes = 0;      //!< file size
  std::vector<SvgPolyline> polylines;  //!< every shape's outline or stroke, curves flattened
  std::vector<Vec2> dots;              //!< centres of circles and ellipses
};

//! \brief Reads an SVG file and maps its user space onto an image of the given size the way a
//! renderer fits a document to a viewport (viewBox, width/height with units, transforms).
//! \throw IoError when the file cannot be read; InvalidInput when it is not SVG
SvgDrawing read_svg_drawing(const std::string& path, double image_width, double image_height);

//! \brief The same from an SVG document's text; `name` is used in messages.
//! \throw InvalidInput when it is not SVG, or a coordinate is out of range
SvgDrawing parse_svg_drawing(const std::string& text, const std::string& name, double image_width, double image_height);

} // namespace otvec
