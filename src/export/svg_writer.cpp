// SVG for editors: the page in input units at its real size, a title and metadata, one Inkscape
// layer a width class with the style on the layer, and ids on the paths.
#include "export/draw_page.h"
#include "otvec/errors.h"
#include "otvec/export.h"
#include "otvec/version.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <ostream>
#include <sstream>
#include <string>

namespace otvec {
namespace detail {
namespace {

// Text as an XML attribute value or element content (control characters dropped).
std::string xml(const std::string& s) {
  std::string o;
  for (unsigned char c : s) {
    if (c == '&') o += "&amp;";
    else if (c == '<') o += "&lt;";
    else if (c == '>') o += "&gt;";
    else if (c == '"') o += "&quot;";
    else if (c >= 0x20 || c == '\t') o += static_cast<char>(c);
  }
  return o;
}

std::string hex(const Rgb& c) {
  char buf[8];
  std::snprintf(buf, sizeof buf, "#%02x%02x%02x", int(std::lround(c.r * 255)), int(std::lround(c.g * 255)), int(std::lround(c.b * 255)));
  return buf;
}

// Numbers with as many decimals as a millionth of the page's diagonal needs, trailing zeros cut.
class Numbers {
public:
  explicit Numbers(double diagonal) {
    const double step = std::max(diagonal, 1e-300) * 1e-6;
    decimals_ = std::clamp(static_cast<int>(std::ceil(-std::log10(step))), 0, 15);
  }
  std::string operator()(double v) const {
    char buf[64];
    std::snprintf(buf, sizeof buf, "%.*f", decimals_, v);
    std::string s = buf;
    if (s.find('.') != std::string::npos) {
      s.erase(s.find_last_not_of('0') + 1);
      if (s.back() == '.') s.pop_back();
    }
    if (s == "-0") s = "0";
    return s;
  }

private:
  int decimals_ = 3;
};

class SvgPainter : public Painter {
public:
  SvgPainter(std::ostream& out, const Numbers& num) : out_(out), num_(num) {}
  void begin_layer(const std::string& id, const std::string& label, const Style& s) override {
    out_ << "<g id=\"" << id << "\" inkscape:groupmode=\"layer\" inkscape:label=\"" << xml(label) << '"';
    if (s.paint == Style::Paint::Stroke) {
      if (depth_ == 0) out_ << " fill=\"none\" stroke=\"" << hex(s.color) << '"';  // (layers inside inherit them)
      if (s.width > 0) out_ << " stroke-width=\"" << num_(s.width) << '"';
      if (s.alpha < 1) out_ << " stroke-opacity=\"" << num_(s.alpha) << '"';
    } else if (s.paint == Style::Paint::Fill) {
      out_ << " fill=\"" << hex(s.color) << "\" stroke=\"none\"";
      if (s.alpha < 1) out_ << " fill-opacity=\"" << num_(s.alpha) << '"';
    }
    out_ << ">\n";
    ++depth_;
  }
  void end_layer() override {
    out_ << "</g>\n";
    --depth_;
    color_.clear();
  }
  void color(const Rgb& c) override { color_ = hex(c); }
  void background(const Rgb& c) override {
    out_ << "<rect x=\"0\" y=\"0\" width=\"" << num_(w_) << "\" height=\"" << num_(h_) << "\" fill=\"" << hex(c) << "\" stroke=\"none\"/>\n";
  }
  void move_to(Vec2 p) override { d_ << (d_.tellp() > 0 ? " M" : "M") << num_(p.x) << ' ' << num_(p.y); }
  void line_to(Vec2 p) override { d_ << " L" << num_(p.x) << ' ' << num_(p.y); }
  void curve_to(Vec2 c1, Vec2 c2, Vec2 p) override {
    d_ << " C" << num_(c1.x) << ' ' << num_(c1.y) << ' ' << num_(c2.x) << ' ' << num_(c2.y) << ' ' << num_(p.x) << ' ' << num_(p.y);
  }
  void close() override { d_ << " Z"; }
  void stroke() override {
    const std::string d = d_.str();
    d_.str("");
    d_.clear();
    if (d.empty()) return;
    out_ << "<path id=\"p" << ++paths_ << '"';
    if (!color_.empty()) out_ << " stroke=\"" << color_ << '"';
    out_ << " d=\"" << d << "\"/>\n";
  }
  void fill() override {
    const std::string d = d_.str();
    d_.str("");
    d_.clear();
    if (d.empty()) return;
    out_ << "<path id=\"f" << ++fills_ << "\" fill-rule=\"evenodd\" d=\"" << d << "\"/>\n";
  }
  void dot(Vec2 c, double r) override { out_ << "<circle cx=\"" << num_(c.x) << "\" cy=\"" << num_(c.y) << "\" r=\"" << num_(r) << "\"/>\n"; }
  void page(double w, double h) { w_ = w, h_ = h; }

private:
  std::ostream& out_;
  const Numbers& num_;
  std::ostringstream d_;
  double w_ = 0, h_ = 0;
  int depth_ = 0;
  size_t paths_ = 0, fills_ = 0;
  std::string color_;  // the next paths' own stroke colour (empty: the layer's)
};

// The root's width or height: the page in the asked units.
std::string length(const Numbers& num, double inches, Units u) {
  switch (u) {
    case Units::Mm: return num(inches * 25.4) + "mm";
    case Units::In: return num(inches) + "in";
    case Units::Pt: return num(inches * 72) + "pt";
    case Units::Px: break;
  }
  return num(inches * 96);
}

} // namespace
} // namespace detail

void write_svg(std::ostream& out, const ExportInput& in, const ExportOptions& opt) {
  using namespace detail;
  if (opt.round_caps != "round" && opt.round_caps != "butt" && opt.round_caps != "square")
    throw InvalidInput("line caps '" + opt.round_caps + "' are not round, butt or square");
  const View v = make_view(in, opt, 0);
  const double ipu = v.inches_per_unit;
  const Numbers num(std::hypot(v.width(), v.height()));
  const PlotPaths paths = drawn_paths(Format::Svg, in, opt);
  const std::string name = in.source_name == "-" ? "stdin" : std::filesystem::path(in.source_name).filename().string();
  out << "<?xml version=\"1.0\" encoding=\"UTF-8\"?>\n"
      << "<svg xmlns=\"http://www.w3.org/2000/svg\" xmlns:inkscape=\"http://www.inkscape.org/namespaces/inkscape\" version=\"1.1\""
      << " width=\"" << length(num, v.width() * ipu, opt.units) << "\" height=\"" << length(num, v.height() * ipu, opt.units)
      << "\" viewBox=\"0 0 " << num(v.width()) << ' ' << num(v.height()) << "\""
      << " stroke-linecap=\"" << opt.round_caps << "\" stroke-linejoin=\"" << (opt.round_caps == "round" ? "round" : "miter") << "\">\n"
      << "<title>" << xml(name.empty() ? "otvec drawing" : name) << "</title>\n"
      << "<metadata><rdf:RDF xmlns:rdf=\"http://www.w3.org/1999/02/22-rdf-syntax-ns#\" xmlns:cc=\"http://creativecommons.org/ns#\""
      << " xmlns:dc=\"http://purl.org/dc/elements/1.1/\"><cc:Work rdf:about=\"\"><dc:format>image/svg+xml</dc:format>"
      << "<dc:title>" << xml(name) << "</dc:title><dc:source>" << xml(name) << "</dc:source>"
      << "<dc:creator><cc:Agent><dc:title>otvec " << version() << "</dc:title></cc:Agent></dc:creator>"
      << "<dc:description>options: " << xml(in.options.empty() ? "(defaults)" : in.options) << "; " << paths.paths.size()
      << " paths, pen-up travel " << num(paths.travel) << "</dc:description></cc:Work></rdf:RDF></metadata>\n";
  SvgPainter painter(out, num);
  painter.page(v.width(), v.height());
  draw(painter, v, in, opt, paths, false);
  out << "</svg>\n";
  if (!out) throw IoError("cannot write SVG: write error");
}

} // namespace otvec
