#pragma once
// What every line-art format draws, in layers, through a small painter interface (cairo's or
// the SVG writer's).
#include "otvec/export.h"
#include "otvec/plot_paths.h"

#include <string>

namespace otvec::detail {

struct Rgb {
  double r = 0, g = 0, b = 0;
};

// "#rrggbb" as a colour. \throw InvalidInput naming the text when it is not one
Rgb parse_color(const std::string& s);

// Input coordinates to the drawing's units.
struct View {
  Page page;
  double scale = 1;           // drawing units per input unit
  double inches_per_unit = 1; // the drawing's real size: 1 / dpi, and for a point set (no pixels)
                              // what makes its page 200 to 4000 pt on its longer side
  double width() const { return page.width * scale; }
  double height() const { return page.height * scale; }
  Vec2 map(Vec2 p) const { return {(p.x - page.x0) * scale, (p.y - page.y0) * scale}; }
};

// The view at `per_inch` drawing units an inch (72: pt, 96: px); 0: drawing units are input units.
// \throw InvalidInput for a dpi that is not > 0, or a page beyond what cairo can draw
View make_view(const ExportInput& in, const ExportOptions& options, double per_inch);

// A layer's shared style: what its paths or dots are drawn with unless they say otherwise.
struct Style {
  enum class Paint { None, Stroke, Fill };
  Paint paint = Paint::None;  // strokes paths, fills dots, or neither (a background)
  Rgb color;
  double width = 0;  // stroke width, drawing units (0: set by the layers inside)
  double alpha = 1;
};

class Painter {
public:
  virtual ~Painter() = default;
  virtual void begin_layer(const std::string& id, const std::string& label, const Style& style) = 0;
  virtual void end_layer() = 0;
  virtual void background(const Rgb& c) = 0;
  virtual void move_to(Vec2 p) = 0;
  virtual void line_to(Vec2 p) = 0;
  virtual void curve_to(Vec2 c1, Vec2 c2, Vec2 p) = 0;
  virtual void close() = 0;
  // Strokes the path built since the last stroke in the layer's style (its colour: the last
  // color() given in the layer, if any).
  virtual void stroke() = 0;
  // Fills the path built since the last stroke or fill in the layer's colour, by the even-odd rule.
  virtual void fill() = 0;
  // The stroke colour of the next paths of this layer.
  virtual void color(const Rgb& c) = 0;
  // A filled disc in the layer's colour.
  virtual void dot(Vec2 centre, double radius) = 0;
};

// Draws the whole page: background, debug layers, the filled areas, the lines by width class, the dots.
void draw(Painter& p, const View& v, const ExportInput& in, const ExportOptions& options, const PlotPaths& paths,
          bool opaque_page);

} // namespace otvec::detail
