// Line art through cairo: PDF, PS, EPS and PNG, plus the dispatch of every format.
#include "export/data_writers.h"
#include "export/draw_page.h"
#include "otvec/atomic_file.h"
#include "otvec/errors.h"
#include "otvec/export.h"

#include <cairo-pdf.h>
#include <cairo-ps.h>
#include <cairo.h>

#include <cmath>
#include <sstream>
#include <stdexcept>

namespace otvec {
namespace {

using detail::Painter;
using detail::Rgb;
using detail::Style;
using detail::View;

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
  void begin_layer(const std::string&, const std::string&, const Style& s) override {
    stack_.push_back(s);
    use(s);
  }
  void end_layer() override {
    stack_.pop_back();
    if (!stack_.empty()) use(stack_.back());
  }
  void background(const Rgb& c) override {
    cairo_set_source_rgb(cr_, c.r, c.g, c.b);
    cairo_paint(cr_);
  }
  void move_to(Vec2 p) override { cairo_move_to(cr_, p.x, p.y); }
  void line_to(Vec2 p) override { cairo_line_to(cr_, p.x, p.y); }
  void curve_to(Vec2 a, Vec2 b, Vec2 p) override { cairo_curve_to(cr_, a.x, a.y, b.x, b.y, p.x, p.y); }
  void close() override { cairo_close_path(cr_); }
  void stroke() override { cairo_stroke(cr_); }
  void fill() override {
    cairo_set_fill_rule(cr_, CAIRO_FILL_RULE_EVEN_ODD);
    cairo_fill(cr_);
  }
  void color(const Rgb& c) override { cairo_set_source_rgba(cr_, c.r, c.g, c.b, stack_.empty() ? 1.0 : stack_.back().alpha); }
  void dot(Vec2 c, double r) override {
    cairo_new_sub_path(cr_);
    cairo_arc(cr_, c.x, c.y, r, 0, 2 * M_PI);
    cairo_fill(cr_);
  }

private:
  void use(const Style& s) {
    if (s.paint == Style::Paint::None) return;
    cairo_set_source_rgba(cr_, s.color.r, s.color.g, s.color.b, s.alpha);
    if (s.width > 0) cairo_set_line_width(cr_, s.width);
  }
  cairo_t* cr_;
  std::vector<Style> stack_;
};

void check(cairo_status_t s, const char* what) {
  if (s != CAIRO_STATUS_SUCCESS) throw std::runtime_error(std::string(what) + ": " + cairo_status_to_string(s));
}

// Draws the page onto a cairo surface; on an exception the surface is destroyed and it rethrows.
cairo_status_t paint(cairo_surface_t* s, const View& v, const ExportInput& in, const ExportOptions& opt, bool opaque,
                     Format f) {
  cairo_t* cr = cairo_create(s);
  try {
    CairoPainter painter(cr, opt.round_caps);
    detail::draw(painter, v, in, opt, drawn_paths(f, in, opt), opaque);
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
  const View v = detail::make_view(in, opt, 72);
  std::string bytes;
  cairo_surface_t* s = nullptr;
  switch (f) {
    case Format::Pdf: s = cairo_pdf_surface_create_for_stream(append, &bytes, v.width(), v.height()); break;
    case Format::Ps:
    case Format::Eps:
      s = cairo_ps_surface_create_for_stream(append, &bytes, v.width(), v.height());
      if (f == Format::Eps) cairo_ps_surface_set_eps(s, 1);
      break;
    default: throw std::logic_error("not a vector format");
  }
  check(cairo_surface_status(s), "cannot create the page");
  cairo_status_t st = paint(s, v, in, opt, false, f);
  cairo_surface_finish(s);
  if (st == CAIRO_STATUS_SUCCESS) st = cairo_surface_status(s);
  cairo_surface_destroy(s);
  check(st, "cairo failed");
  return bytes;
}

std::string png_bytes(const ExportInput& in, const ExportOptions& opt) {
  const View v = detail::make_view(in, opt, 96);
  const int w = std::max(1, static_cast<int>(std::ceil(v.width()))), h = std::max(1, static_cast<int>(std::ceil(v.height())));
  cairo_surface_t* s = cairo_image_surface_create(CAIRO_FORMAT_ARGB32, w, h);
  check(cairo_surface_status(s), "cannot create the image");
  std::string bytes;
  cairo_status_t st = paint(s, v, in, opt, true, Format::Png);
  if (st == CAIRO_STATUS_SUCCESS) st = cairo_surface_write_to_png_stream(s, append, &bytes);
  cairo_surface_destroy(s);
  check(st, "cannot make the PNG");
  return bytes;
}

} // namespace

bool uses_curves(Format f, const ExportOptions& opt, const Reconstruction& r) {
  if ((r.curves.empty() && r.outline_curves.empty()) || opt.curves == CurveUse::Off) return false;
  if (opt.curves == CurveUse::On) return true;
  return f == Format::Svg || f == Format::Pdf || f == Format::Ps || f == Format::Eps || f == Format::Png;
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
  const bool cairo = format == Format::Pdf || format == Format::Ps || format == Format::Eps || format == Format::Png;
  detail::make_view(in, opt, !cairo ? 0 : format == Format::Png ? 96 : 72);
  if (!(opt.chord_error > 0 && std::isfinite(opt.chord_error))) throw InvalidInput("the chord error must be a number > 0");
  check_caps(opt.round_caps);
  if (!opt.background.empty()) detail::parse_color(opt.background);
  detail::parse_color(opt.color);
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
