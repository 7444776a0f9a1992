// Plain segments, JSON and DXF writers.
#include "export/data_writers.h"

#include "otvec/curves.h"
#include "otvec/polylines.h"

#include <nlohmann/json.hpp>

#include <cmath>
#include <ostream>
#include <iomanip>
#include <stdexcept>

namespace otvec::detail {
namespace {

double finite_or_max(double v) { return std::isfinite(v) ? v : std::numeric_limits<double>::max(); }

} // namespace

void write_segments(std::ostream& out, const Reconstruction& r, bool curves, double chord_error) {
  out << std::setprecision(10);
  auto line = [&](Vec2 a, Vec2 b) { out << a.x << ' ' << a.y << ' ' << b.x << ' ' << b.y << '\n'; };
  auto flattened = [&](const CurvePath& c) {
    const std::vector<Vec2> p = flatten_curve(c, chord_error);
    for (size_t i = 1; i < p.size(); ++i) line(p[i - 1], p[i]);
  };
  if (curves) {
    for (const CurvePath& c : r.curves) flattened(c);
  } else {
    for (const ResultEdge& e : r.edges) line(r.vertices[e.a], r.vertices[e.b]);
  }
  // The filled areas' outlines, after the lines.
  if (curves && !r.outline_curves.empty()) {
    for (const CurvePath& c : r.outline_curves) flattened(c);
  } else {
    for (const auto& ring : r.outlines)
      for (size_t i = 0; i < ring.size(); ++i) line(ring[i], ring[(i + 1) % ring.size()]);
  }
}

void write_json(std::ostream& out, const ExportInput& in) {
  const Reconstruction& r = in.result;
  nlohmann::ordered_json j;
  j["source"] = in.source_name;
  if (in.input.has_frame()) j["frame"] = {{"width", in.input.width}, {"height", in.input.height}};
  nlohmann::json vertices = nlohmann::json::array();
  for (size_t v = 0; v < r.vertices.size(); ++v)
    vertices.push_back({{"x", r.vertices[v].x}, {"y", r.vertices[v].y}, {"mass", r.vertex_mass[v]}});
  auto edges_json = [](const std::vector<ResultEdge>& edges) {
    nlohmann::json a = nlohmann::json::array();
    for (const ResultEdge& e : edges)
      a.push_back({{"a", e.a}, {"b", e.b}, {"mass", e.mass}, {"normal_cost", e.normal},
                   {"tangential_cost", e.tangential}, {"relevance", finite_or_max(e.relevance)}, {"width", e.width}});
    return a;
  };
  j["vertices"] = vertices;
  j["edges"] = edges_json(r.edges);
  j["filtered_edges"] = edges_json(r.filtered_edges);
  nlohmann::json iso = nlohmann::json::array();
  for (const IsolatedVertex& v : r.isolated) iso.push_back({{"x", v.position.x}, {"y", v.position.y}, {"mass", v.mass}});
  j["isolated_vertices"] = iso;
  nlohmann::json polys = nlohmann::json::array();
  for (const Polyline& p : chain_polylines(r))
    polys.push_back({{"vertices", p.vertices}, {"closed", p.closed}, {"width", polyline_width(r, p)}});
  j["polylines"] = polys;
  // Each path: its start, then pieces of [c1, c2, end] (a straight piece: "line", end).
  auto curves_json = [](const std::vector<CurvePath>& paths) {
    nlohmann::json curves = nlohmann::json::array();
    for (const CurvePath& c : paths) {
      nlohmann::json pieces = nlohmann::json::array();
      for (const CurvePiece& p : c.pieces) {
        nlohmann::json q;
        if (p.straight) q["line"] = {p.end.x, p.end.y};
        else q["cubic"] = {{p.c1.x, p.c1.y}, {p.c2.x, p.c2.y}, {p.end.x, p.end.y}};
        if (p.corner) q["corner"] = true;
        pieces.push_back(q);
      }
      curves.push_back({{"start", {c.start.x, c.start.y}}, {"pieces", pieces}, {"closed", c.closed}, {"width", c.width}});
    }
    return curves;
  };
  if (!r.curves.empty()) j["curves"] = curves_json(r.curves);
  if (!r.outlines.empty()) {
    // The filled areas: closed outlines, filled by the even-odd rule (holes are outlines too).
    nlohmann::json fills = nlohmann::json::array();
    for (const auto& ring : r.outlines) {
      nlohmann::json pts = nlohmann::json::array();
      for (const Vec2& p : ring) pts.push_back({p.x, p.y});
      fills.push_back({{"points", pts}});
    }
    j["fills"] = {{"fill_rule", "evenodd"}, {"outlines", fills}};
    if (!r.outline_curves.empty()) j["fills"]["curves"] = curves_json(r.outline_curves);
  }
  j["cost"] = r.cost;
  j["normal_cost"] = r.normal_cost;
  j["tangential_cost"] = r.tangential_cost;
  j["total_mass"] = r.total_mass;
  out << j.dump(1) << '\n';
}

} // namespace otvec::detail
