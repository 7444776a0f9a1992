// Line art through cairo: SVG, PDF, PS, EPS and PNG, plus the dispatch of every format.
#include "export/data_writers.h"
#include "otvec/atomic_file.h"
#include "otvec/errors.h"
#include "otvec/export.h"
#include "otvec/curves.h"
#include "otvec/polylines.h"

#include <cairo-pdf.h>
#include <cairo-ps.h>
#include <cairo.h>

#include <cmath>
#include <cstdio>
#include <fstream>
#include <iomanip>
#include <ostream>
#include <sstream>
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
    py = (y - page.y0) * scale;
  }
};

View make_view(const ExportInput& in, const ExportOptions& opt) {
  if (!(opt.dpi > 0)) throw InvalidInput("dpi must be > 0");
  View v;
  v.page = page_for(in.input, in.result);
  v.scale = 72.0 / opt.dpi;
  if (!in.input.has_frame()) {
    // A point set has no pixel size: give its page a readable size.
    const double side = std::max(v.page.width, v.page.height) * v.scale;
    if (side > 4000 || side < 200) v.scale *= 1000 / side;
  }
  if (v.w_pt() > 32000 || v.h_pt() > 32000)
    throw InvalidInput("the page would be " + std::to_string(int(v.w_pt())) + " x " + std::to_string(int(v.h_pt())) +
                       " pt, larger than cairo can draw; raise --dpi");
  return v;
}

// What drawing needs of a backend: paths, strokes and dots in page points.
class Painter {
public:
  virtual ~Painter() = default;
  virtual void background(const Rgb& c) = 0;
  virtual void move_to(double x, double y) = 0;
  virtual void line_to(double x, double y) = 0;
  virtual void curve_to(double x1, double y1, double x2, double y2, double x3, double y3) = 0;
  virtual void close() = 0;
  // Strokes the path built since the last stroke.
  virtual void stroke(const Rgb& c, double width, double alpha = 1) = 0;
  virtual void dot(double x, double y, double r, const Rgb& c, double alpha = 1) = 0;
};

void check_caps(const std::string& caps) {
  if (caps != "round" && caps != "butt" && caps != "square")
    throw InvalidInput("line caps '" + caps + "' are not round, butt or square");
}

class CairoPainter : public Painter {
public:
  CairoPainter(cairo_t* cr, const std::string& caps) : cr_(cr) {
    const bool round = caps == "round";
    cairo_set_line_cap(cr, round ? CAIRO_LINE_CAP_ROUND : caps == "butt" ? CAIRO_LINE_CAP_BUTT : CAIRO_LINE_CAP_SQUARE);
    cairo_set_line_join(cr, round ? CAIRO_LINE_JOIN_ROUND : CAIRO_LINE_JOIN_MITER);
  }
  void background(const Rgb& c) override {
    cairo_set_source_rgb(cr_, c.r, c.g, c.b);
    cairo_paint(cr_);
  }
  void move_to(double x, double y) override { cairo_move_to(cr_, x, y); }
  void line_to(double x, double y) override { cairo_line_to(cr_, x, y); }
  void curve_to(double x1, double y1, double x2, double y2, double x3, double y3) override {
    cairo_curve_to(cr_, x1, y1, x2, y2, x3, y3);
  }
  void close() override { cairo_close_path(cr_); }
  void stroke(const Rgb& c, double width, double alpha) override {
    cairo_set_source_rgba(cr_, c.r, c.g, c.b, alpha);
    cairo_set_line_width(cr_, width);
    cairo_stroke(cr_);
  }
  void dot(double x, double y, double r, const Rgb& c, double alpha) override {
    cairo_set_source_rgba(cr_, c.r, c.g, c.b, alpha);
    cairo_new_sub_path(cr_);
    cairo_arc(cr_, x, y, r, 0, 2 * M_PI);
    cairo_fill(cr_);
  }

private:
  cairo_t* cr_;
};

// SVG written directly, with full-precision coordinates (cairo rounds to 1/256 pt).
class SvgPainter : public Painter {
public:
  SvgPainter(std::ostream& out, double w, double h, const std::string& caps) : out_(out) {
    out_ << std::setprecision(10);
    out_ << "<?xml version=\"1.0\" encoding=\"UTF-8\"?>\n"
         << "<svg xmlns=\"http://www.w3.org/2000/svg\" version=\"1.1\" width=\"" << w << "pt\" height=\"" << h
         << "pt\" viewBox=\"0 0 " << w << ' ' << h << "\">\n"
         << "<g fill=\"none\" stroke-linecap=\"" << caps << "\" stroke-linejoin=\""
         << (caps == "round" ? "round" : "miter") << "\">\n";
    w_ = w;
    h_ = h;
  }
  ~SvgPainter() override = default;
  void finish() { out_ << "</g>\n</svg>\n"; }
  void background(const Rgb& c) override {
    out_ << "<rect x=\"0\" y=\"0\" width=\"" << w_ << "\" height=\"" << h_ << "\" fill=\"" << hex(c) << "\" stroke=\"none\"/>\n";
  }
  void move_to(double x, double y) override { d_ << (d_.tellp() > 0 ? " M " : "M ") << x << ' ' << y; }
  void line_to(double x, double y) override { d_ << " L " << x << ' ' << y; }
  void curve_to(double x1, double y1, double x2, double y2, double x3, double y3) override {
    d_ << " C " << x1 << ' ' << y1 << ' ' << x2 << ' ' << y2 << ' ' << x3 << ' ' << y3;
  }
  void close() override { d_ << " Z"; }
  void stroke(const Rgb& c, double width, double alpha) override {
    const std::string d = d_.str();
    d_.str("");
    d_.clear();
    if (d.empty()) return;
    out_ << "<path stroke=\"" << hex(c) << "\" stroke-width=\"" << width << '"';
    if (alpha < 1) out_ << " stroke-opacity=\"" << alpha << '"';
    out_ << " d=\"" << d << "\"/>\n";
  }
  void dot(double x, double y, double r, const Rgb& c, double alpha) override {
    out_ << "<circle cx=\"" << x << "\" cy=\"" << y << "\" r=\"" << r << "\" fill=\"" << hex(c) << "\" stroke=\"none\"";
    if (alpha < 1) out_ << " fill-opacity=\"" << alpha << '"';
    out_ << "/>\n";
  }

private:
  static std::string hex(const Rgb& c) {
    char buf[8];
    std::snprintf(buf, sizeof buf, "#%02x%02x%02x", int(std::lround(c.r * 255)), int(std::lround(c.g * 255)),
                  int(std::lround(c.b * 255)));
    return buf;
  }
  std::ostream& out_;
  std::ostringstream d_;
  double w_ = 0, h_ = 0;
  // (d_ is reset per stroke)
};

void segment(Painter& p, const View& v, Vec2 a, Vec2 b) {
  double x, y;
  v.to_page(a.x, a.y, x, y);
  p.move_to(x, y);
  v.to_page(b.x, b.y, x, y);
  p.line_to(x, y);
}

void draw_edges(Painter& p, const View& v, const Reconstruction& r, const std::vector<ResultEdge>& edges) {
  for (const ResultEdge& e : edges) segment(p, v, r.vertices[e.a], r.vertices[e.b]);
}

// The debug layer of thesis Fig. 3.1: points, ghost edges, filtered and kept solid edges.
void draw_debug(Painter& p, const View& v, const ExportInput& in) {
  const Reconstruction& r = in.result;
  double max_mass = 0;
  for (const WeightedPoint& q : in.input.points) max_mass = std::max(max_mass, q.mass);
  for (const WeightedPoint& q : in.input.points) {
    double x, y;
    v.to_page(q.x, q.y, x, y);
    p.dot(x, y, std::max(0.15, 0.6 * std::sqrt(q.mass / max_mass)) * v.scale, {0.45, 0.45, 0.45}, 0.6);
  }
  for (const Segment& s : r.ghost_edges) segment(p, v, s.a, s.b);
  p.stroke({0.8, 0.8, 0.8}, 0.3 * v.scale);
  draw_edges(p, v, r, r.filtered_edges);
  p.stroke({0.85, 0.1, 0.1}, 1.2 * v.scale);
  draw_edges(p, v, r, r.edges);
  p.stroke({0.1, 0.65, 0.2}, 1.2 * v.scale);
}

// One curve path, moved to its start (closed: the last piece ends at the start, then Z).
void draw_curve(Painter& p, const View& v, const CurvePath& c) {
  double x, y, x1, y1, x2, y2;
  v.to_page(c.start.x, c.start.y, x, y);
  p.move_to(x, y);
  for (const CurvePiece& q : c.pieces) {
    v.to_page(q.end.x, q.end.y, x, y);
    if (q.straight) {
      p.line_to(x, y);
      continue;
    }
    v.to_page(q.c1.x, q.c1.y, x1, y1);
    v.to_page(q.c2.x, q.c2.y, x2, y2);
    p.curve_to(x1, y1, x2, y2, x, y);
  }
  if (c.closed) p.close();
}

// Draws the whole page.
void draw(Painter& p, const View& v, const ExportInput& in, const ExportOptions& opt, bool opaque_page, bool curves) {
  const Reconstruction& r = in.result;
  if (!opt.background.empty() || opaque_page) p.background(opt.background.empty() ? Rgb{1, 1, 1} : parse_color(opt.background));
  if (opt.debug_layer) draw_debug(p, v, in);
  const Rgb ink = opt.debug_layer ? Rgb{0.1, 0.65, 0.2} : parse_color(opt.color);
  if (!opt.debug_layer && curves) {
    for (const CurvePath& c : r.curves) {
      double w = opt.auto_width ? c.width : opt.stroke_width;
      if (!(w > 0)) w = 1.0;
      draw_curve(p, v, c);
      p.stroke(ink, w * v.scale);
    }
  } else if (!opt.debug_layer) {
    for (const Polyline& pl : chain_polylines(r)) {
      double w = opt.auto_width ? polyline_width(r, pl) : opt.stroke_width;
      if (!(w > 0)) w = 1.0;
      double x, y;
      v.to_page(r.vertices[pl.vertices[0]].x, r.vertices[pl.vertices[0]].y, x, y);
      p.move_to(x, y);
      for (size_t i = 1; i < pl.vertices.size(); ++i) {
        v.to_page(r.vertices[pl.vertices[i]].x, r.vertices[pl.vertices[i]].y, x, y);
        p.line_to(x, y);
      }
      if (pl.closed) p.close();
      p.stroke(ink, w * v.scale);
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
      // Area proportional to mass: the heaviest dot is twice the stroke width across.
      p.dot(x, y, base * std::sqrt(iv.mass / max_mass) * v.scale, ink);
    }
  }
}

void check(cairo_status_t s, const char* what) {
  if (s != CAIRO_STATUS_SUCCESS) throw std::runtime_error(std::string(what) + ": " + cairo_status_to_string(s));
}

// Draws the page onto a cairo surface; on an exception the surface is destroyed and it rethrows.
cairo_status_t paint(cairo_surface_t* s, const View& v, const ExportInput& in, const ExportOptions& opt, bool opaque,
                     bool curves) {
  cairo_t* cr = cairo_create(s);
  try {
    CairoPainter painter(cr, opt.round_caps);
    draw(painter, v, in, opt, opaque, curves);
  } catch (...) {
    cairo_destroy(cr);
    cairo_surface_destroy(s);
    throw;
  }
  const cairo_status_t st = cairo_status(cr);
  cairo_destroy(cr);
  return st;
}

// cairo's stream writer: appends to a string.
cairo_status_t append(void* closure, const unsigned char* data, unsigned int length) {
  static_cast<std::string*>(closure)->append(reinterpret_cast<const char*>(data), length);
  return CAIRO_STATUS_SUCCESS;
}

std::string vector_bytes(Format f, const ExportInput& in, const ExportOptions& opt) {
  const View v = make_view(in, opt);
  std::string bytes;
  cairo_surface_t* s = nullptr;
  switch (f) {
    case Format::Pdf: s = cairo_pdf_surface_create_for_stream(append, &bytes, v.w_pt(), v.h_pt()); break;
    case Format::Ps:
    case Format::Eps:
      s = cairo_ps_surface_create_for_stream(append, &bytes, v.w_pt(), v.h_pt());
      if (f == Format::Eps) cairo_ps_surface_set_eps(s, 1);
      break;
    default: throw std::logic_error("not a vector format");
  }
  check(cairo_surface_status(s), "cannot create the page");
  cairo_status_t st = paint(s, v, in, opt, false, uses_curves(f, opt, in.result));
  cairo_surface_finish(s);
  if (st == CAIRO_STATUS_SUCCESS) st = cairo_surface_status(s);
  cairo_surface_destroy(s);
  check(st, "cairo failed");
  return bytes;
}

std::string png_bytes(const ExportInput& in, const ExportOptions& opt) {
  const View v = make_view(in, opt);
  const int w = std::max(1, static_cast<int>(std::ceil(v.w_pt()))), h = std::max(1, static_cast<int>(std::ceil(v.h_pt())));
  cairo_surface_t* s = cairo_image_surface_create(CAIRO_FORMAT_ARGB32, w, h);
  check(cairo_surface_status(s), "cannot create the image");
  std::string bytes;
  cairo_status_t st = paint(s, v, in, opt, true, uses_curves(Format::Png, opt, in.result));
  if (st == CAIRO_STATUS_SUCCESS) st = cairo_surface_write_to_png_stream(s, append, &bytes);
  cairo_surface_destroy(s);
  check(st, "cannot make the PNG");
  return bytes;
}

} // namespace

bool uses_curves(Format f, const ExportOptions& opt, const Reconstruction& r) {
  if (r.curves.empty() || opt.curves == CurveUse::Off) return false;
  if (opt.curves == CurveUse::On) return true;
  return f == Format::Svg || f == Format::Pdf || f == Format::Ps || f == Format::Eps || f == Format::Png;
}

void write_svg(std::ostream& out, const ExportInput& in, const ExportOptions& opt) {
  check_caps(opt.round_caps);
  const View v = make_view(in, opt);
  SvgPainter painter(out, v.w_pt(), v.h_pt(), opt.round_caps);
  draw(painter, v, in, opt, false, uses_curves(Format::Svg, opt, in.result));
  painter.finish();
  if (!out) throw IoError("cannot write SVG: write error");
}

std::string result_bytes(Format format, const ExportInput& in, const ExportOptions& opt) {
  switch (format) {
    case Format::Pdf:
    case Format::Ps:
    case Format::Eps: return vector_bytes(format, in, opt);
    case Format::Png: return png_bytes(in, opt);
    default: break;
  }
  std::ostringstream out;
  switch (format) {
    case Format::Svg: write_svg(out, in, opt); break;
    case Format::Txt: detail::write_segments(out, in.result, uses_curves(format, opt, in.result), opt.chord_error); break;
    case Format::Json: detail::write_json(out, in); break;
    case Format::Dxf: detail::write_dxf(out, in, uses_curves(format, opt, in.result), opt); break;
    default: break;
  }
  return std::move(out).str();
}

void write_result(const std::string& path, Format format, const ExportInput& in, const ExportOptions& opt) {
  // Check the options before touching the file system.
  make_view(in, opt);
  if (!(opt.chord_error > 0 && std::isfinite(opt.chord_error))) throw InvalidInput("the chord error must be a number > 0");
  check_caps(opt.round_caps);
  if (!opt.background.empty()) parse_color(opt.background);
  parse_color(opt.color);
  std::string bytes;
  try {
    bytes = result_bytes(format, in, opt);
  } catch (const std::bad_alloc&) {
    throw IoError("cannot write '" + path + "': out of memory");
  } catch (const std::runtime_error& e) {
    throw IoError("cannot write '" + path + "': " + e.what());
  }
  write_file_atomically(path, bytes);
}

} // namespace otvec
