// Plain segments, JSON and DXF writers.
#include "export/data_writers.h"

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

void write_segments(std::ostream& out, const Reconstruction& r) {
  out << std::setprecision(10);
  for (const ResultEdge& e : r.edges) {
    const Vec2 a = r.vertices[e.a], b = r.vertices[e.b];
    out << a.x << ' ' << a.y << ' ' << b.x << ' ' << b.y << '\n';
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
  j["cost"] = r.cost;
  j["normal_cost"] = r.normal_cost;
  j["tangential_cost"] = r.tangential_cost;
  j["total_mass"] = r.total_mass;
  out << j.dump(1) << '\n';
}

void write_dxf(std::ostream& out, const ExportInput& in) {
  const Reconstruction& r = in.result;
  const bool flip = in.input.has_frame();
  const double h = in.input.height;
  out << std::setprecision(12);
  out << "0\nSECTION\n2\nHEADER\n9\n$ACADVER\n1\nAC1015\n9\n$INSUNITS\n70\n0\n0\nENDSEC\n";
  out << "0\nSECTION\n2\nENTITIES\n";
  int handle = 0x100;
  for (const Polyline& p : chain_polylines(r)) {
    out << "0\nLWPOLYLINE\n5\n" << std::hex << std::uppercase << handle++ << std::dec << "\n100\nAcDbEntity\n8\n0\n"
        << "100\nAcDbPolyline\n90\n" << p.vertices.size() << "\n70\n" << (p.closed ? 1 : 0) << '\n';
    for (int v : p.vertices) {
      const Vec2 q = r.vertices[v];
      out << "10\n" << q.x << "\n20\n" << (flip ? h - q.y : q.y) << '\n';
    }
  }
  for (const IsolatedVertex& v : r.isolated) {
    out << "0\nPOINT\n5\n" << std::hex << std::uppercase << handle++ << std::dec << "\n100\nAcDbEntity\n8\nisolated\n"
        << "100\nAcDbPoint\n10\n" << v.position.x << "\n20\n" << (flip ? h - v.position.y : v.position.y) << "\n30\n0\n";
  }
  out << "0\nENDSEC\n0\nEOF\n";
}

} // namespace otvec::detail
