// Reading an SVG as drawn geometry: a small walker over the element tree (tinyxml2) that
// composes transforms, parses path data and flattens curves and arcs to polylines.
#include "otvec/svg_read.h"

#include "otvec/errors.h"

#include <tinyxml2.h>

#include <algorithm>
#include <cctype>
#include <cmath>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <numbers>
#include <optional>
#include <string_view>

namespace otvec {
namespace {

constexpr int kCurveSteps = 16;  // segments per flattened Bezier curve
constexpr int kEllipseSteps = 32;

// x' = a x + c y + e, y' = b x + d y + f (SVG's matrix order).
struct Affine {
  double a = 1, b = 0, c = 0, d = 1, e = 0, f = 0;
  Vec2 apply(Vec2 p) const { return {a * p.x + c * p.y + e, b * p.x + d * p.y + f}; }
  // this then (after) other: the point goes through `other` first.
  Affine operator*(const Affine& o) const {
    return {a * o.a + c * o.b, b * o.a + d * o.b, a * o.c + c * o.d, b * o.c + d * o.d,
            a * o.e + c * o.f + e, b * o.e + d * o.f + f};
  }
};

// Numbers of an attribute or path data, with SVG's compact forms ("1.5.5", "1-2", "1e-3").
class NumberReader {
public:
  explicit NumberReader(std::string_view s) : s_(s) {}
  void skip_separators() {
    while (i_ < s_.size() && (std::isspace(static_cast<unsigned char>(s_[i_])) || s_[i_] == ',')) ++i_;
  }
  bool at_number() {
    skip_separators();
    if (i_ >= s_.size()) return false;
    const char c = s_[i_];
    return std::isdigit(static_cast<unsigned char>(c)) || c == '-' || c == '+' || c == '.';
  }
  std::optional<double> number() {
    if (!at_number()) return std::nullopt;
    size_t j = i_;
    if (s_[j] == '+' || s_[j] == '-') ++j;
    bool dot = false, digits = false;
    while (j < s_.size() && (std::isdigit(static_cast<unsigned char>(s_[j])) || (s_[j] == '.' && !dot))) {
      if (s_[j] == '.') dot = true; else digits = true;
      ++j;
    }
    if (!digits) return std::nullopt;
    if (j < s_.size() && (s_[j] == 'e' || s_[j] == 'E')) {
      size_t k = j + 1;
      if (k < s_.size() && (s_[k] == '+' || s_[k] == '-')) ++k;
      if (k < s_.size() && std::isdigit(static_cast<unsigned char>(s_[k]))) {
        while (k < s_.size() && std::isdigit(static_cast<unsigned char>(s_[k]))) ++k;
        j = k;
      }
    }
    const double v = std::strtod(std::string(s_.substr(i_, j - i_)).c_str(), nullptr);
    i_ = j;
    return v;
  }
  // An arc flag: a single 0 or 1, which may be written without a separator.
  std::optional<bool> flag() {
    skip_separators();
    if (i_ < s_.size() && (s_[i_] == '0' || s_[i_] == '1')) return s_[i_++] == '1';
    return std::nullopt;
  }
  std::optional<char> command() {
    skip_separators();
    if (i_ < s_.size() && std::isalpha(static_cast<unsigned char>(s_[i_]))) return s_[i_++];
    return std::nullopt;
  }
  bool done() { skip_separators(); return i_ >= s_.size(); }

private:
  std::string_view s_;
  size_t i_ = 0;
};

// A length with an optional unit, in CSS pixels (96 per inch); `percent_of` resolves %.
std::optional<double> parse_length(const char* text, double percent_of) {
  if (!text) return std::nullopt;
  char* end = nullptr;
  const double v = std::strtod(text, &end);
  if (end == text || !std::isfinite(v)) return std::nullopt;
  std::string unit(end);
  unit.erase(std::remove_if(unit.begin(), unit.end(), [](char c) { return std::isspace(static_cast<unsigned char>(c)); }),
             unit.end());
  if (unit.empty() || unit == "px") return v;
  if (unit == "pt") return v * 96.0 / 72.0;
  if (unit == "pc") return v * 16.0;
  if (unit == "in") return v * 96.0;
  if (unit == "cm") return v * 96.0 / 2.54;
  if (unit == "mm") return v * 96.0 / 25.4;
  if (unit == "%") return v / 100.0 * percent_of;
  return v;  // em, ex: no font here; taken as user units
}

double attr(const tinyxml2::XMLElement* el, const char* name, double fallback = 0) {
  const auto v = parse_length(el->Attribute(name), 0);
  return v ? *v : fallback;
}

Affine parse_transform(const char* text) {
  Affine m;
  if (!text) return m;
  std::string_view s(text);
  size_t i = 0;
  while (i < s.size()) {
    while (i < s.size() && !std::isalpha(static_cast<unsigned char>(s[i]))) ++i;
    size_t j = i;
    while (j < s.size() && std::isalpha(static_cast<unsigned char>(s[j]))) ++j;
    const std::string_view name = s.substr(i, j - i);
    const size_t open = s.find('(', j), close = s.find(')', j);
    if (name.empty() || open == std::string_view::npos || close == std::string_view::npos || close < open) break;
    NumberReader args(s.substr(open + 1, close - open - 1));
    std::vector<double> v;
    while (auto x = args.number()) v.push_back(*x);
    Affine t;
    const double deg = std::numbers::pi / 180;
    if (name == "matrix" && v.size() == 6) {
      t = {v[0], v[1], v[2], v[3], v[4], v[5]};
    } else if (name == "translate" && !v.empty()) {
      t.e = v[0];
      t.f = v.size() > 1 ? v[1] : 0;
    } else if (name == "scale" && !v.empty()) {
      t.a = v[0];
      t.d = v.size() > 1 ? v[1] : v[0];
    } else if (name == "rotate" && !v.empty()) {
      const double c = std::cos(v[0] * deg), sn = std::sin(v[0] * deg);
      t = {c, sn, -sn, c, 0, 0};
      if (v.size() == 3) t = Affine{1, 0, 0, 1, v[1], v[2]} * t * Affine{1, 0, 0, 1, -v[1], -v[2]};
    } else if (name == "skewX" && !v.empty()) {
      t.c = std::tan(v[0] * deg);
    } else if (name == "skewY" && !v.empty()) {
      t.b = std::tan(v[0] * deg);
    }
    m = m * t;
    i = close + 1;
  }
  return m;
}

// The value of a presentation property, from the attribute or the style attribute.
std::optional<std::string> property(const tinyxml2::XMLElement* el, const char* name) {
  if (const char* style = el->Attribute("style")) {
    std::string_view s(style);
    const std::string key = name;
    size_t pos = 0;
    while (pos < s.size()) {
      size_t end = s.find(';', pos);
      if (end == std::string_view::npos) end = s.size();
      std::string_view decl = s.substr(pos, end - pos);
      const size_t colon = decl.find(':');
      if (colon != std::string_view::npos) {
        std::string k(decl.substr(0, colon));
        k.erase(std::remove_if(k.begin(), k.end(), [](char c) { return std::isspace(static_cast<unsigned char>(c)); }), k.end());
        if (k == key) {
          std::string v(decl.substr(colon + 1));
          v.erase(0, v.find_first_not_of(" \t"));
          v.erase(v.find_last_not_of(" \t") + 1);
          return v;
        }
      }
      pos = end + 1;
    }
  }
  if (const char* v = el->Attribute(name)) return std::string(v);
  return std::nullopt;
}

// Flattens one path's data; counts its nodes and control points.
class PathFlattener {
public:
  PathFlattener(const Affine& m, bool filled, SvgDrawing& out) : m_(m), filled_(filled), out_(out) {}

  void run(const char* data) {
    if (!data) return;
    NumberReader r(data);
    char cmd = 0;
    while (!r.done()) {
      if (auto c = r.command()) {
        cmd = *c;
        if (cmd == 'Z' || cmd == 'z') { close(); continue; }
      } else if (cmd == 0 || !r.at_number()) {
        break;  // malformed data: keep what was read, as renderers do
      }
      if (!step(cmd, r)) break;
      if (cmd == 'M') cmd = 'L';  // pairs after a moveto are linetos
      if (cmd == 'm') cmd = 'l';
    }
    finish();
  }

private:
  bool step(char cmd, NumberReader& r) {
    const bool rel = std::islower(static_cast<unsigned char>(cmd));
    const Vec2 o = rel ? cur_ : Vec2{0, 0};
    // Reads one coordinate pair (x first: the two reads are sequenced here, not as arguments).
    auto pair = [&]() -> std::optional<Vec2> {
      const auto x = r.number();
      const auto y = x ? r.number() : std::nullopt;
      if (!x || !y) return std::nullopt;
      return Vec2{o.x + *x, o.y + *y};
    };
    switch (std::toupper(static_cast<unsigned char>(cmd))) {
      case 'M': {
        auto p = pair();
        if (!p) return false;
        finish();
        start_ = cur_ = *p;
        line_.push_back(m_.apply(*p));
        ++out_.nodes;
        return true;
      }
      case 'L': {
        auto p = pair();
        if (!p) return false;
        line_to(*p);
        return true;
      }
      case 'H': {
        auto x = r.number();
        if (!x) return false;
        line_to({(rel ? cur_.x : 0) + *x, cur_.y});
        return true;
      }
      case 'V': {
        auto y = r.number();
        if (!y) return false;
        line_to({cur_.x, (rel ? cur_.y : 0) + *y});
        return true;
      }
      case 'C': {
        const auto c1 = pair();
        const auto c2 = pair();
        const auto p = pair();
        if (!c1 || !c2 || !p) return false;
        cubic(*c1, *c2, *p);
        out_.controls += 2;
        return true;
      }
      case 'S': {
        auto c2 = pair();
        auto p = pair();
        if (!c2 || !p) return false;
        const Vec2 c1 = last_was_cubic_ ? Vec2{2 * cur_.x - ctrl_.x, 2 * cur_.y - ctrl_.y} : cur_;
        cubic(c1, *c2, *p);
        out_.controls += 1;
        return true;
      }
      case 'Q': {
        auto c = pair();
        auto p = pair();
        if (!c || !p) return false;
        quadratic(*c, *p);
        out_.controls += 1;
        return true;
      }
      case 'T': {
        auto p = pair();
        if (!p) return false;
        const Vec2 c = last_was_quad_ ? Vec2{2 * cur_.x - ctrl_.x, 2 * cur_.y - ctrl_.y} : cur_;
        quadratic(c, *p);
        return true;
      }
      case 'A': {
        const auto rx = r.number();
        const auto ry = r.number();
        const auto rot = r.number();
        const auto large = r.flag();
        const auto sweep = r.flag();
        const auto p = pair();
        if (!rx || !ry || !rot || !large || !sweep || !p) return false;
        arc(std::abs(*rx), std::abs(*ry), *rot, *large, *sweep, *p);
        return true;
      }
      default:
        return false;
    }
  }

  void ensure_started() {
    if (line_.empty()) line_.push_back(m_.apply(cur_));
  }
  void line_to(Vec2 p) {
    ensure_started();
    line_.push_back(m_.apply(p));
    cur_ = p;
    ++out_.nodes;
    last_was_cubic_ = last_was_quad_ = false;
  }
  void cubic(Vec2 c1, Vec2 c2, Vec2 p) {
    ensure_started();
    const Vec2 p0 = cur_;
    for (int i = 1; i <= kCurveSteps; ++i) {
      const double t = double(i) / kCurveSteps, u = 1 - t;
      const double w0 = u * u * u, w1 = 3 * u * u * t, w2 = 3 * u * t * t, w3 = t * t * t;
      line_.push_back(m_.apply({w0 * p0.x + w1 * c1.x + w2 * c2.x + w3 * p.x, w0 * p0.y + w1 * c1.y + w2 * c2.y + w3 * p.y}));
    }
    cur_ = p;
    ctrl_ = c2;
    ++out_.nodes;
    last_was_cubic_ = true;
    last_was_quad_ = false;
  }
  void quadratic(Vec2 c, Vec2 p) {
    ensure_started();
    const Vec2 p0 = cur_;
    for (int i = 1; i <= kCurveSteps; ++i) {
      const double t = double(i) / kCurveSteps, u = 1 - t;
      line_.push_back(m_.apply({u * u * p0.x + 2 * u * t * c.x + t * t * p.x, u * u * p0.y + 2 * u * t * c.y + t * t * p.y}));
    }
    cur_ = p;
    ctrl_ = c;
    ++out_.nodes;
    last_was_quad_ = true;
    last_was_cubic_ = false;
  }
  // Elliptical arc, endpoint to centre parameterization (SVG 1.1, appendix F.6).
  void arc(double rx, double ry, double rot_deg, bool large, bool sweep, Vec2 p) {
    const Vec2 p0 = cur_;
    if (rx == 0 || ry == 0 || (p0.x == p.x && p0.y == p.y)) {
      line_to(p);
      return;
    }
    ensure_started();
    const double phi = rot_deg * std::numbers::pi / 180, cp = std::cos(phi), sp = std::sin(phi);
    const double dx = (p0.x - p.x) / 2, dy = (p0.y - p.y) / 2;
    const double x1 = cp * dx + sp * dy, y1 = -sp * dx + cp * dy;
    const double lambda = (x1 * x1) / (rx * rx) + (y1 * y1) / (ry * ry);
    if (lambda > 1) {
      rx *= std::sqrt(lambda);
      ry *= std::sqrt(lambda);
    }
    const double num = rx * rx * ry * ry - rx * rx * y1 * y1 - ry * ry * x1 * x1;
    const double den = rx * rx * y1 * y1 + ry * ry * x1 * x1;
    double k = den > 0 ? std::sqrt(std::max(0.0, num / den)) : 0;
    if (large == sweep) k = -k;
    const double cxp = k * rx * y1 / ry, cyp = -k * ry * x1 / rx;
    const double cx = cp * cxp - sp * cyp + (p0.x + p.x) / 2, cy = sp * cxp + cp * cyp + (p0.y + p.y) / 2;
    auto angle = [](double ux, double uy, double vx, double vy) { return std::atan2(ux * vy - uy * vx, ux * vx + uy * vy); };
    const double t1 = angle(1, 0, (x1 - cxp) / rx, (y1 - cyp) / ry);
    double dt = angle((x1 - cxp) / rx, (y1 - cyp) / ry, (-x1 - cxp) / rx, (-y1 - cyp) / ry);
    if (!sweep && dt > 0) dt -= 2 * std::numbers::pi;
    if (sweep && dt < 0) dt += 2 * std::numbers::pi;
    if (!std::isfinite(dt) || !std::isfinite(t1) || !std::isfinite(cx) || !std::isfinite(cy)) {
      line_to(p);  // radii or ends out of a double's range: the chord (checked finite later)
      return;
    }
    const int steps = std::max(2, static_cast<int>(std::ceil(std::abs(dt) / (2 * std::numbers::pi) * kEllipseSteps)));
    for (int i = 1; i <= steps; ++i) {
      const double t = t1 + dt * i / steps;
      const double ex = rx * std::cos(t), ey = ry * std::sin(t);
      line_.push_back(i == steps ? m_.apply(p) : m_.apply({cp * ex - sp * ey + cx, sp * ex + cp * ey + cy}));
    }
    cur_ = p;
    ++out_.nodes;
    last_was_cubic_ = last_was_quad_ = false;
  }
  void close() {
    if (line_.size() >= 2) {
      line_.push_back(m_.apply(start_));
      out_.polylines.push_back({std::move(line_), true, filled_});
    }
    line_.clear();
    cur_ = start_;
    last_was_cubic_ = last_was_quad_ = false;
  }
  void finish() {
    if (line_.size() >= 2) {
      // An open subpath of a filled shape is closed by the fill.
      if (filled_) line_.push_back(line_.front());
      out_.polylines.push_back({std::move(line_), filled_, filled_});
    }
    line_.clear();
  }

  Affine m_;
  bool filled_;
  SvgDrawing& out_;
  std::vector<Vec2> line_;
  Vec2 cur_, start_, ctrl_;
  bool last_was_cubic_ = false, last_was_quad_ = false;
};

bool is_container_skipped(std::string_view name) {
  return name == "defs" || name == "clipPath" || name == "mask" || name == "symbol" || name == "marker" ||
         name == "pattern" || name == "metadata" || name == "title" || name == "desc" || name == "style";
}

void add_shape(std::vector<Vec2> pts, bool closed, bool filled, const Affine& m, SvgDrawing& out) {
  if (pts.size() < 2) return;
  for (auto& p : pts) p = m.apply(p);
  if (closed) pts.push_back(pts.front());
  out.polylines.push_back({std::move(pts), closed, filled});
}

void walk(const tinyxml2::XMLElement* el, const Affine& parent, bool parent_filled, SvgDrawing& out) {
  for (const auto* child = el->FirstChildElement(); child; child = child->NextSiblingElement()) {
    std::string_view name = child->Name();
    if (const size_t colon = name.find(':'); colon != std::string_view::npos) name = name.substr(colon + 1);
    if (is_container_skipped(name)) continue;
    if (auto display = property(child, "display"); display && *display == "none") continue;
    const Affine m = parent * parse_transform(child->Attribute("transform"));
    bool filled = parent_filled;
    if (auto fill = property(child, "fill")) filled = *fill != "none" && *fill != "transparent";
    if (name == "g" || name == "a" || name == "svg" || name == "switch") {
      walk(child, m, filled, out);
      continue;
    }
    if (name == "path") {
      ++out.paths;
      PathFlattener(m, filled, out).run(child->Attribute("d"));
    } else if (name == "line") {
      ++out.paths;
      out.nodes += 2;
      add_shape({{attr(child, "x1"), attr(child, "y1")}, {attr(child, "x2"), attr(child, "y2")}}, false, false, m, out);
    } else if (name == "polyline" || name == "polygon") {
      ++out.paths;
      NumberReader r(child->Attribute("points") ? child->Attribute("points") : "");
      std::vector<Vec2> pts;
      while (true) {
        auto x = r.number();
        auto y = r.number();
        if (!x || !y) break;
        pts.push_back({*x, *y});
      }
      out.nodes += pts.size();
      add_shape(std::move(pts), name == "polygon" || filled, filled, m, out);
    } else if (name == "rect") {
      ++out.paths;
      out.nodes += 4;
      const double x = attr(child, "x"), y = attr(child, "y"), w = attr(child, "width"), h = attr(child, "height");
      if (w > 0 && h > 0) add_shape({{x, y}, {x + w, y}, {x + w, y + h}, {x, y + h}}, true, filled, m, out);
    } else if (name == "circle" || name == "ellipse") {
      ++out.paths;
      ++out.nodes;
      out.dots.push_back(m.apply({attr(child, "cx"), attr(child, "cy")}));
    }
  }
}

} // namespace

SvgDrawing read_svg_drawing(const std::string& path, double image_width, double image_height) {
  std::error_code ec;
  if (!std::filesystem::exists(path, ec)) throw IoError("cannot open '" + path + "': no such file");
  if (std::filesystem::is_directory(path, ec)) throw IoError("cannot read '" + path + "': it is a folder");
  std::ifstream in(path, std::ios::binary);
  if (!in) throw IoError("cannot open '" + path + "': not readable");
  const std::string text((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  if (in.bad()) throw IoError("cannot read '" + path + "': read error");
  return parse_svg_drawing(text, path, image_width, image_height);
}

SvgDrawing parse_svg_drawing(const std::string& text, const std::string& path, double image_width, double image_height) {
  tinyxml2::XMLDocument doc;
  if (doc.Parse(text.data(), text.size()) != tinyxml2::XML_SUCCESS)
    throw InvalidInput("'" + path + "' is not an SVG file: " + std::string(doc.ErrorStr() ? doc.ErrorStr() : "XML error"));
  const tinyxml2::XMLElement* root = doc.RootElement();
  std::string_view root_name = root ? root->Name() : "";
  if (const size_t colon = root_name.find(':'); colon != std::string_view::npos) root_name = root_name.substr(colon + 1);
  if (root_name != "svg") throw InvalidInput("'" + path + "' is not an SVG file: its root element is not <svg>");

  SvgDrawing out;
  out.bytes = text.size();

  // The document's user space, fitted to the image as a renderer fits it to a viewport of that
  // size (preserveAspectRatio xMidYMid meet).
  double vx = 0, vy = 0, vw = 0, vh = 0;
  if (const char* vb = root->Attribute("viewBox")) {
    NumberReader r(vb);
    auto a = r.number(), b = r.number(), c = r.number(), d = r.number();
    if (a && b && c && d && *c > 0 && *d > 0) vx = *a, vy = *b, vw = *c, vh = *d;
  }
  if (vw <= 0) {
    vw = parse_length(root->Attribute("width"), image_width).value_or(image_width);
    vh = parse_length(root->Attribute("height"), image_height).value_or(image_height);
  }
  Affine fit;
  if (vw > 0 && vh > 0) {
    const double s = std::min(image_width / vw, image_height / vh);
    fit = {s, 0, 0, s, (image_width - vw * s) / 2 - vx * s, (image_height - vh * s) / 2 - vy * s};
  }
  bool filled = true;  // SVG's initial fill is black
  if (auto fill = property(root, "fill")) filled = *fill != "none" && *fill != "transparent";
  walk(root, fit * parse_transform(root->Attribute("transform")), filled, out);
  // A number out of a double's range (L 1e400), a transform that overflows, or a coordinate so
  // far off the page that its square overflows in the transport cost (L 1e200): refused here,
  // not met later as a page of infinite size or a cost that is not a number.
  constexpr double kMaxCoordinate = 1e12;  // pixels; NaN fails the comparison too
  auto in_range = [](Vec2 p) { return std::abs(p.x) <= kMaxCoordinate && std::abs(p.y) <= kMaxCoordinate; };
  bool ok = std::all_of(out.dots.begin(), out.dots.end(), in_range);
  for (const SvgPolyline& l : out.polylines) ok = ok && std::all_of(l.points.begin(), l.points.end(), in_range);
  if (!ok) throw InvalidInput("'" + path + "': a coordinate is out of range (over 1e12 pixels after its transforms)");
  return out;
}

} // namespace otvec
