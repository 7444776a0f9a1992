// Line art through cairo: SVG, PDF, PS, EPS and PNG, plus the dispatch of every format.
#include "export/data_writers.h"
#include "export/safe_file.h"
#include "otvec/errors.h"
#include "otvec/export.h"
#include "otvec/polylines.h"

#include <cairo-pdf.h>
#include <cairo-ps.h>
#include <cairo-svg.h>
#include <cairo.h>

#include <cmath>
#include <ostream>
#include <stdexcept>

namespace otvec {
namespace {

struct Rgb {
  double r = 0, g = 0, b = 0;
};

Rgb parse_color(const std::string& s) {
  auto hex = [&](size_t i) { return std::stoi(s.substr(i, 2), nullptr, 16) / 255.0; };
  if (s.size() != 7 || s[0] != '#' || s.find_first_not_of("0123456789abcdefABCDEF", 1) != std::string::npos)
    throw InvalidInput("color '" + s + "' is not of the form #rrggbb");
  return {hex(1), hex(3), hex(5)};
}

// Input coordinates to page points.
struct View {
  Page page;
  double scale = 1;  // pt per input unit
  double w_pt() const { return page.width * scale; }
  double h_pt() const { return page.height * scale; }
  void to_page(double x, double y, double& px, double& py) const {
    px = (x - page.x0) * scale;
    py = (page.y_up ? page.y0 + page.height - y : y - page.y0) * scale;
  }
};

View make_view(const ExportInput& in, const ExportOptions& opt) {
  if (!(opt.dpi > 0)) throw InvalidInput("dpi must be > 0");
  View v;
  v.page = page_for(in.input, in.result);
  v.scale = 72.0 / opt.dpi;
  if (v.page.y_up) {
    // A point set has no pixel size: give its page a readable size.
    const double side = std::max(v.page.width, v.page.height) * v.scale;
    if (side > 4000 || side < 200) v.scale *= 1000 / side;
  }
  if (v.w_pt() > 32000 || v.h_pt() > 32000)
    throw InvalidInput("the page would be " + std::to_string(int(v.w_pt())) + " x " + std::to_string(int(v.h_pt())) +
                       " pt, larger than cairo can draw; raise --dpi");
  return v;
}

void set_caps(cairo_t* cr, const std::string& caps) {
  if (caps == "butt") {
    cairo_set_line_cap(cr, CAIRO_LINE_CAP_BUTT);
    cairo_set_line_join(cr, CAIRO_LINE_JOIN_MITER);
  } else if (caps == "square") {
    cairo_set_line_cap(cr, CAIRO_LINE_CAP_SQUARE);
    cairo_set_line_join(cr, CAIRO_LINE_JOIN_MITER);
  } else if (caps == "round") {
    cairo_set_line_cap(cr, CAIRO_LINE_CAP_ROUND);
    cairo_set_line_join(cr, CAIRO_LINE_JOIN_ROUND);
  } else {
    throw InvalidInput("line caps '" + caps + "' are not round, butt or square");
  }
}

void segment(cairo_t* cr, const View& v, Vec2 a, Vec2 b) {
  double x, y;
  v.to_page(a.x, a.y, x, y);
  cairo_move_to(cr, x, y);
  v.to_page(b.x, b.y, x, y);
  cairo_line_to(cr, x, y);
}

void draw_edges(cairo_t* cr, const View& v, const Reconstruction& r, const std::vector<ResultEdge>& edges) {
  for (const ResultEdge& e : edges) segment(cr, v, r.vertices[e.a], r.vertices[e.b]);
}

// The debug layer of thesis Fig. 3.1: points, ghost edges, filtered and kept solid edges.
void draw_debug(cairo_t* cr, const View& v, const ExportInput& in) {
  const Reconstruction& r = in.result;
  double max_mass = 0;
  for (const WeightedPoint& p : in.input.points) max_mass = std::max(max_mass, p.mass);
  cairo_set_source_rgba(cr, 0.45, 0.45, 0.45, 0.6);
  for (const WeightedPoint& p : in.input.points) {
    double x, y;
    v.to_page(p.x, p.y, x, y);
    const double rad = std::max(0.15, 0.6 * std::sqrt(p.mass / max_mass)) * v.scale;
    cairo_new_sub_path(cr);
    cairo_arc(cr, x, y, rad, 0, 2 * M_PI);
  }
  cairo_fill(cr);
  cairo_set_line_width(cr, 0.3 * v.scale);
  cairo_set_source_rgb(cr, 0.8, 0.8, 0.8);
  for (const Segment& s : r.ghost_edges) segment(cr, v, s.a, s.b);
  cairo_stroke(cr);
  cairo_set_line_width(cr, 1.2 * v.scale);
  cairo_set_source_rgb(cr, 0.85, 0.1, 0.1);
  draw_edges(cr, v, r, r.filtered_edges);
  cairo_stroke(cr);
  cairo_set_source_rgb(cr, 0.1, 0.65, 0.2);
  draw_edges(cr, v, r, r.edges);
  cairo_stroke(cr);
}

// Draws the whole page onto a cairo context.
void draw(cairo_t* cr, const View& v, const ExportInput& in, const ExportOptions& opt, bool opaque_page) {
  const Reconstruction& r = in.result;
  set_caps(cr, opt.round_caps);
  if (!opt.background.empty() || opaque_page) {
    const Rgb bg = opt.background.empty() ? Rgb{1, 1, 1} : parse_color(opt.background);
    cairo_set_source_rgb(cr, bg.r, bg.g, bg.b);
    cairo_paint(cr);
  }
  if (opt.debug_layer) draw_debug(cr, v, in);
  const Rgb ink = opt.debug_layer ? Rgb{0.1, 0.65, 0.2} : parse_color(opt.color);
  cairo_set_source_rgb(cr, ink.r, ink.g, ink.b);
  if (!opt.debug_layer) {
    for (const Polyline& p : chain_polylines(r)) {
      double w = opt.auto_width ? polyline_width(r, p) : opt.stroke_width;
      if (!(w > 0)) w = opt.auto_width ? 1.0 : opt.stroke_width;
      cairo_set_line_width(cr, w * v.scale);
      double x, y;
      v.to_page(r.vertices[p.vertices[0]].x, r.vertices[p.vertices[0]].y, x, y);
      cairo_move_to(cr, x, y);
      for (size_t i = 1; i < p.vertices.size(); ++i) {
        v.to_page(r.vertices[p.vertices[i]].x, r.vertices[p.vertices[i]].y, x, y);
        cairo_line_to(cr, x, y);
      }
      if (p.closed) cairo_close_path(cr);
      cairo_stroke(cr);
    }
  }
  if (opt.draw_isolated || opt.debug_layer) {
    double max_mass = 0;
    for (const IsolatedVertex& iv : r.isolated) max_mass = std::max(max_mass, iv.mass);
    const double base = std::max(opt.auto_width ? 1.0 : opt.stroke_width, 1.0);
    for (const IsolatedVertex& iv : r.isolated) {
      if (iv.mass < opt.min_isolated_mass || !(max_mass > 0)) continue;
      double x, y;
      v.to_page(iv.position.x, iv.position.y, x, y);
      // Area proportional to mass: the heaviest dot has a diameter of twice the stroke width.
      const double rad = base * std::sqrt(iv.mass / max_mass) * v.scale;
      cairo_new_sub_path(cr);
      cairo_arc(cr, x, y, rad, 0, 2 * M_PI);
      cairo_fill(cr);
    }
  }
}

void check(cairo_status_t s, const char* what) {
  if (s != CAIRO_STATUS_SUCCESS) throw std::runtime_error(std::string(what) + ": " + cairo_status_to_string(s));
}

void write_vector(const std::string& file, Format f, const ExportInput& in, const ExportOptions& opt) {
  const View v = make_view(in, opt);
  cairo_surface_t* s = nullptr;
  switch (f) {
    case Format::Svg: s = cairo_svg_surface_create(file.c_str(), v.w_pt(), v.h_pt()); break;
    case Format::Pdf: s = cairo_pdf_surface_create(file.c_str(), v.w_pt(), v.h_pt()); break;
    case Format::Ps:
    case Format::Eps:
      s = cairo_ps_surface_create(file.c_str(), v.w_pt(), v.h_pt());
      if (f == Format::Eps) cairo_ps_surface_set_eps(s, 1);
      break;
    default: throw std::logic_error("not a vector format");
  }
  check(cairo_surface_status(s), "cannot create the page");
  cairo_t* cr = cairo_create(s);
  try {
    draw(cr, v, in, opt, false);
  } catch (...) {
    cairo_destroy(cr);
    cairo_surface_destroy(s);
    throw;
  }
  cairo_status_t st = cairo_status(cr);
  cairo_destroy(cr);
  cairo_surface_finish(s);
  if (st == CAIRO_STATUS_SUCCESS) st = cairo_surface_status(s);
  cairo_surface_destroy(s);
  check(st, "cairo failed");
}

void write_png(const std::string& file, const ExportInput& in, const ExportOptions& opt) {
  const View v = make_view(in, opt);
  const int w = std::max(1, static_cast<int>(std::ceil(v.w_pt()))), h = std::max(1, static_cast<int>(std::ceil(v.h_pt())));
  cairo_surface_t* s = cairo_image_surface_create(CAIRO_FORMAT_ARGB32, w, h);
  check(cairo_surface_status(s), "cannot create the image");
  cairo_t* cr = cairo_create(s);
  try {
    draw(cr, v, in, opt, true);
  } catch (...) {
    cairo_destroy(cr);
    cairo_surface_destroy(s);
    throw;
  }
  cairo_destroy(cr);
  const cairo_status_t st = cairo_surface_write_to_png(s, file.c_str());
  cairo_surface_destroy(s);
  check(st, "cannot write the PNG");
}

cairo_status_t to_stream(void* closure, const unsigned char* data, unsigned int length) {
  auto* out = static_cast<std::ostream*>(closure);
  out->write(reinterpret_cast<const char*>(data), length);
  return out->good() ? CAIRO_STATUS_SUCCESS : CAIRO_STATUS_WRITE_ERROR;
}

} // namespace

void write_svg(std::ostream& out, const ExportInput& in, const ExportOptions& opt) {
  const View v = make_view(in, opt);
  cairo_surface_t* s = cairo_svg_surface_create_for_stream(to_stream, &out, v.w_pt(), v.h_pt());
  cairo_t* cr = cairo_create(s);
  try {
    draw(cr, v, in, opt, false);
  } catch (...) {
    cairo_destroy(cr);
    cairo_surface_destroy(s);
    throw;
  }
  cairo_destroy(cr);
  cairo_surface_finish(s);
  const cairo_status_t st = cairo_surface_status(s);
  cairo_surface_destroy(s);
  if (st != CAIRO_STATUS_SUCCESS) throw IoError(std::string("cannot write SVG to the output: ") + cairo_status_to_string(st));
}

void write_result(const std::string& path, Format format, const ExportInput& in, const ExportOptions& opt) {
  // Check the options before touching the file system.
  make_view(in, opt);
  if (!opt.background.empty()) parse_color(opt.background);
  parse_color(opt.color);
  detail::write_atomically(path, [&](const std::string& temp) {
    switch (format) {
      case Format::Svg:
      case Format::Pdf:
      case Format::Ps:
      case Format::Eps: write_vector(temp, format, in, opt); break;
      case Format::Png: write_png(temp, in, opt); break;
      case Format::Txt: detail::write_segments(temp, in.result); break;
      case Format::Json: detail::write_json(temp, in); break;
      case Format::Dxf: detail::write_dxf(temp, in); break;
    }
  });
}

} // namespace otvec
