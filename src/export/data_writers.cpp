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
  if (curves) {
    for (const CurvePath& c : r.curves) {
      const std::vector<Vec2> p = flatten_curve(c, chord_error);
      for (size_t i = 1; i < p.size(); ++i) out << p[i - 1].x << ' ' << p[i - 1].y << ' ' << p[i].x << ' ' << p[i].y << '\n';
    }
    return;
  }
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
  if (!r.curves.empty()) {
    // Each path: its start, then pieces of [c1, c2, end] (a straight piece: "line", end).
    nlohmann::json curves = nlohmann::json::array();
    for (const CurvePath& c : r.curves) {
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
    j["curves"] = curves;
  }
  j["cost"] = r.cost;
  j["normal_cost"] = r.normal_cost;
  j["tangential_cost"] = r.tangential_cost;
  j["total_mass"] = r.total_mass;
  out << j.dump(1) << '\n';
}

void write_dxf(std::ostream& out, const ExportInput& in, bool curves, const ExportOptions& options) {
  const Reconstruction& r = in.result;
  const bool flip = in.input.has_frame();
  const double h = in.input.height;
  auto y_of = [&](double y) { return flip ? h - y : y; };
  out << std::setprecision(12);
  out << "0\nSECTION\n2\nHEADER\n9\n$ACADVER\n1\nAC1015\n9\n$INSUNITS\n70\n0\n0\nENDSEC\n";
  out << "0\nSECTION\n2\nENTITIES\n";
  int handle = 0x100;
  auto lwpolyline = [&](const std::vector<Vec2>& points, bool closed) {
    out << "0\nLWPOLYLINE\n5\n" << std::hex << std::uppercase << handle++ << std::dec << "\n100\nAcDbEntity\n8\n0\n"
        << "100\nAcDbPolyline\n90\n" << points.size() << "\n70\n" << (closed ? 1 : 0) << '\n';
    for (const Vec2& q : points) out << "10\n" << q.x << "\n20\n" << y_of(q.y) << '\n';
  };
  if (curves && options.dxf_splines) {
    // A path of k cubic pieces is a cubic B-spline with 3k + 1 control points and every inner
    // knot of multiplicity 3 (a straight piece: control points a third of the way along).
    for (const CurvePath& c : r.curves) {
      std::vector<Vec2> ctrl{c.start};
      Vec2 at = c.start;
      for (const CurvePiece& p : c.pieces) {
        if (p.straight) {
          ctrl.push_back({at.x + (p.end.x - at.x) / 3, at.y + (p.end.y - at.y) / 3});
          ctrl.push_back({at.x + 2 * (p.end.x - at.x) / 3, at.y + 2 * (p.end.y - at.y) / 3});
        } else {
          ctrl.push_back(p.c1);
          ctrl.push_back(p.c2);
        }
        ctrl.push_back(p.end);
        at = p.end;
      }
      const size_t k = c.pieces.size();
      out << "0\nSPLINE\n5\n" << std::hex << std::uppercase << handle++ << std::dec << "\n100\nAcDbEntity\n8\n0\n"
          << "100\nAcDbSpline\n210\n0\n220\n0\n230\n1\n70\n" << (c.closed ? 8 + 1 : 8) << "\n71\n3\n72\n" << 3 * k + 5
          << "\n73\n" << ctrl.size() << "\n74\n0\n";
      for (size_t i = 0; i <= k; ++i)
        for (int m = 0; m < (i == 0 || i == k ? 4 : 3); ++m) out << "40\n" << i << '\n';
      for (const Vec2& q : ctrl) out << "10\n" << q.x << "\n20\n" << y_of(q.y) << "\n30\n0\n";
    }
  } else if (curves) {
    for (const CurvePath& c : r.curves) {
      std::vector<Vec2> points = flatten_curve(c, options.chord_error);
      if (c.closed && points.size() > 1) points.pop_back();  // (closed by the flag)
      lwpolyline(points, c.closed);
    }
  } else {
    for (const Polyline& p : chain_polylines(r)) {
      std::vector<Vec2> points;
      for (int v : p.vertices) points.push_back(r.vertices[v]);
      lwpolyline(points, p.closed);
    }
  }
  for (const IsolatedVertex& v : r.isolated) {
    out << "0\nPOINT\n5\n" << std::hex << std::uppercase << handle++ << std::dec << "\n100\nAcDbEntity\n8\nisolated\n"
        << "100\nAcDbPoint\n10\n" << v.position.x << "\n20\n" << y_of(v.position.y) << "\n30\n0\n";
  }
  out << "0\nENDSEC\n0\nEOF\n";
}

} // namespace otvec::detail
