// Pages and format names.
#include "otvec/export.h"

#include <algorithm>
#include <cmath>
#include <filesystem>

namespace otvec {

namespace {
const std::pair<const char*, Format> kFormats[] = {
    {"svg", Format::Svg}, {"pdf", Format::Pdf}, {"ps", Format::Ps},     {"eps", Format::Eps},
    {"png", Format::Png}, {"txt", Format::Txt}, {"json", Format::Json}, {"dxf", Format::Dxf},
};
std::string lower(std::string s) {
  std::transform(s.begin(), s.end(), s.begin(), [](unsigned char c) { return std::tolower(c); });
  return s;
}
} // namespace

std::optional<Format> format_from_name(const std::string& name) {
  const std::string n = lower(name);
  for (const auto& [k, f] : kFormats)
    if (n == k) return f;
  return std::nullopt;
}

std::optional<Format> format_from_path(const std::string& path) {
  std::string ext = std::filesystem::path(path).extension().string();
  if (ext.empty()) return std::nullopt;
  return format_from_name(ext.substr(1));
}

std::string format_extension(Format f) {
  for (const auto& [k, g] : kFormats)
    if (g == f) return k;
  return "svg";
}

Page page_for(const PointSet& input, const Reconstruction& r) {
  Page p;
  if (input.has_frame()) {
    p.width = input.width;
    p.height = input.height;
    return p;
  }
  double x0 = INFINITY, y0 = INFINITY, x1 = -INFINITY, y1 = -INFINITY;
  auto grow = [&](double x, double y) { x0 = std::min(x0, x); y0 = std::min(y0, y); x1 = std::max(x1, x); y1 = std::max(y1, y); };
  for (const WeightedPoint& q : input.points) grow(q.x, q.y);
  for (const Vec2& v : r.vertices) grow(v.x, v.y);
  if (!(x1 >= x0)) { x0 = y0 = 0; x1 = y1 = 1; }
  double margin = 0.05 * std::hypot(x1 - x0, y1 - y0);
  if (!(margin > 0)) margin = 1;
  p.x0 = x0 - margin;
  p.y0 = y0 - margin;
  p.width = x1 - x0 + 2 * margin;
  p.height = y1 - y0 + 2 * margin;
  return p;
}

} // namespace otvec
