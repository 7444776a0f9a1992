// The page as layers: background, debug layers, lines by width class, dots.
#include "export/draw_page.h"

#include "otvec/errors.h"

#include <algorithm>
#include <cmath>

namespace otvec::detail {

Rgb parse_color(const std::string& s) {
  auto hex = [&](size_t i) { return std::stoi(s.substr(i, 2), nullptr, 16) / 255.0; };
  if (s.size() != 7 || s[0] != '#' || s.find_first_not_of("0123456789abcdefABCDEF", 1) != std::string::npos)
    throw InvalidInput("color '" + s + "' is not of the form #rrggbb");
  return {hex(1), hex(3), hex(5)};
}

View make_view(const ExportInput& in, const ExportOptions& opt, double per_inch) {
  if (!(opt.dpi > 0 && std::isfinite(opt.dpi))) throw InvalidInput("dpi must be > 0");
  View v;
  v.page = page_for(in.input, in.result);
  v.inches_per_unit = 1 / opt.dpi;
  if (!in.input.has_frame()) {
    // A point set has no pixel size: give its page a readable size.
    const double side = std::max(v.page.width, v.page.height) * v.inches_per_unit * 72;
    if (side > 4000 || side < 200) v.inches_per_unit *= 1000 / side;
  }
  v.scale = per_inch > 0 ? v.inches_per_unit * per_inch : 1;
  // cairo's surfaces end at 32767 units a side (pt for PDF and PS, px for PNG).
  if (per_inch > 0 && (v.width() > 32000 || v.height() > 32000))
    throw InvalidInput("the page would be " + std::to_string(static_cast<long long>(v.width())) + " x " +
                       std::to_string(static_cast<long long>(v.height())) + (per_inch == 72 ? " pt" : " px") +
                       ", larger than cairo can draw; raise --dpi");
  return v;
}

namespace {

void segment(Painter& p, const View& v, Vec2 a, Vec2 b) {
  p.move_to(v.map(a));
  p.line_to(v.map(b));
}

void draw_edges(Painter& p, const View& v, const Reconstruction& r, const std::vector<ResultEdge>& edges) {
  for (const ResultEdge& e : edges) segment(p, v, r.vertices[e.a], r.vertices[e.b]);
}

// The debug layers of thesis Fig. 3.1: points, ghost edges, filtered and kept solid edges.
void draw_debug(Painter& p, const View& v, const ExportInput& in) {
  const Reconstruction& r = in.result;
  const double px = v.scale;  // one input unit in drawing units
  double max_mass = 0;
  for (const WeightedPoint& q : in.input.points) max_mass = std::max(max_mass, q.mass);
  p.begin_layer("debug-points", "input points", {Style::Paint::Fill, {0.45, 0.45, 0.45}, 0, 0.6});
  for (const WeightedPoint& q : in.input.points) p.dot(v.map({q.x, q.y}), std::max(0.15, 0.6 * std::sqrt(q.mass / max_mass)) * px);
  p.end_layer();
  p.begin_layer("debug-ghost-edges", "ghost edges", {Style::Paint::Stroke, {0.8, 0.8, 0.8}, 0.3 * px, 1});
  for (const Segment& s : r.ghost_edges) segment(p, v, s.a, s.b);
  p.stroke();
  p.end_layer();
  p.begin_layer("debug-filtered-edges", "filtered edges", {Style::Paint::Stroke, {0.85, 0.1, 0.1}, 1.2 * px, 1});
  draw_edges(p, v, r, r.filtered_edges);
  p.stroke();
  p.end_layer();
  p.begin_layer("debug-kept-edges", "kept edges", {Style::Paint::Stroke, {0.1, 0.65, 0.2}, 1.2 * px, 1});
  draw_edges(p, v, r, r.edges);
  p.stroke();
  p.end_layer();
}

// Adds a path to the one being built (a closed path without its last straight piece: the close draws it).
void add_path(Painter& p, const View& v, const CurvePath& c) {
  p.move_to(v.map(c.start));
  // A closed path's last straight piece is the close itself.
  const size_t n = c.pieces.size() - (c.closed && c.pieces.size() > 1 && c.pieces.back().straight ? 1 : 0);
  for (size_t i = 0; i < n; ++i) {
    const CurvePiece& q = c.pieces[i];
    if (q.straight) p.line_to(v.map(q.end));
    else p.curve_to(v.map(q.c1), v.map(q.c2), v.map(q.end));
  }
  if (c.closed) p.close();
}

void draw_path(Painter& p, const View& v, const CurvePath& c) {
  add_path(p, v, c);
  p.stroke();
}

// The filled areas: every outline in one path, filled by the even-odd rule.
void draw_fills(Painter& p, const View& v, const Reconstruction& r, bool curves, const Rgb& ink) {
  if (r.outlines.empty()) return;
  p.begin_layer("fills", "filled areas", {Style::Paint::Fill, ink, 0, 1});
  if (curves && !r.outline_curves.empty()) {
    for (const CurvePath& c : r.outline_curves) add_path(p, v, c);
  } else {
    for (const auto& ring : r.outlines) {
      if (ring.empty()) continue;
      p.move_to(v.map(ring[0]));
      for (size_t i = 1; i < ring.size(); ++i) p.line_to(v.map(ring[i]));
      p.close();
    }
  }
  p.fill();
  p.end_layer();
}

std::string width_label(double w) {
  char buf[40];
  std::snprintf(buf, sizeof buf, "width %g", w);
  return buf;
}

} // namespace

void draw(Painter& p, const View& v, const ExportInput& in, const ExportOptions& opt, const PlotPaths& paths, bool opaque_page) {
  const Reconstruction& r = in.result;
  if (!opt.background.empty() || opaque_page) {
    p.begin_layer("background", "background", {});
    p.background(opt.background.empty() ? Rgb{1, 1, 1} : parse_color(opt.background));
    p.end_layer();
  }
  if (opt.debug_layer) draw_debug(p, v, in);
  const Rgb ink = opt.debug_layer ? Rgb{0.1, 0.65, 0.2} : parse_color(opt.color);
  if (!opt.debug_layer) draw_fills(p, v, r, paths.curves, ink);
  if (!opt.debug_layer) {
    // One layer of lines, or one a width class when there are several.
    const size_t classes = paths.class_widths.size();
    const bool one = classes <= 1;
    p.begin_layer("lines", "lines", {Style::Paint::Stroke, ink, one && classes ? paths.class_widths[0] * v.scale : 0, 1});
    for (size_t k = 0; k < classes; ++k) {
      if (!one) p.begin_layer("width-" + std::to_string(k + 1), width_label(paths.class_widths[k]), {Style::Paint::Stroke, ink, paths.class_widths[k] * v.scale, 1});
      for (size_t i = 0; i < paths.paths.size(); ++i) {
        if (paths.width_class[i] != static_cast<int>(k)) continue;
        if (!paths.colors.empty()) {
          const uint32_t c = paths.colors[i];
          p.color({((c >> 16) & 0xff) / 255.0, ((c >> 8) & 0xff) / 255.0, (c & 0xff) / 255.0});
        }
        draw_path(p, v, paths.paths[i]);
      }
      if (!one) p.end_layer();
    }
    p.end_layer();
  }
  if (opt.draw_isolated || opt.debug_layer) {
    double max_mass = 0;
    for (const IsolatedVertex& iv : r.isolated) max_mass = std::max(max_mass, iv.mass);
    const double base = std::max(opt.auto_width ? 1.0 : opt.stroke_width, 1.0);
    p.begin_layer("dots", "isolated vertices", {Style::Paint::Fill, ink, 0, 1});
    for (const IsolatedVertex& iv : r.isolated) {
      if (iv.mass < opt.min_isolated_mass || !(max_mass > 0)) continue;
      // Area proportional to mass: the heaviest dot is twice the stroke width across.
      p.dot(v.map(iv.position), base * std::sqrt(iv.mass / max_mass) * v.scale);
    }
    p.end_layer();
  }
}

} // namespace otvec::detail

namespace otvec {

PlotPaths drawn_paths(Format f, const ExportInput& in, const ExportOptions& opt) {
  PlotOptions po;
  po.curves = uses_curves(f, opt, in.result);
  po.join = opt.join == JoinMode::On || (opt.join == JoinMode::Auto && opt.round_caps == "round");
  po.order = opt.order;
  po.auto_width = opt.auto_width;
  po.stroke_width = opt.stroke_width;
  po.width_classes = opt.width_classes;
  po.colors = opt.keep_color;
  return plot_paths(in.result, po);
}

} // namespace otvec
