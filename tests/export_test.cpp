// Exporters: polylines, SVG parsed back, PDF/PS/EPS/PNG, data formats, safe writing.
#include "image_helpers.h"
#include "otvec/errors.h"
#include "otvec/export.h"
#include "otvec/polylines.h"

#include <gtest/gtest.h>
#include <opencv2/imgcodecs.hpp>
#include <tinyxml2.h>

#include <nlohmann/json.hpp>

#include <cmath>
#include <filesystem>
#include <cstdio>
#include <fstream>
#include <functional>
#include <map>
#include <random>
#include <set>
#include <sstream>

using namespace otvec;
using namespace otvec::test;

namespace {

ResultEdge edge(int a, int b, double mass = 1) {
  ResultEdge e;
  e.a = a;
  e.b = b;
  e.mass = mass;
  return e;
}

// A closed square, an open polyline, a junction of three chains, and an isolated vertex.
Reconstruction known_result() {
  Reconstruction r;
  r.vertices = {{10, 10}, {30, 10}, {30, 30}, {10, 30},                // square 0-3
                {50, 10}, {60, 15.125}, {70, 10.0625},                // open polyline 4-6
                {100, 50}, {90, 40}, {85.5, 35}, {110, 40}, {100, 65}, // junction at 7
                {5, 60}};                                              // isolated 12
  r.vertex_mass.assign(r.vertices.size(), 0);
  r.vertex_mass[12] = 3;
  r.edges = {edge(0, 1), edge(1, 2), edge(2, 3), edge(3, 0), edge(4, 5), edge(5, 6),
             edge(7, 8), edge(8, 9), edge(7, 10), edge(7, 11)};
  r.isolated = {{{5, 60}, 3}};
  return r;
}

PointSet frame(double w, double h) {
  PointSet p;
  p.width = w;
  p.height = h;
  return p;
}

struct SvgPath {
  std::vector<Vec2> points;
  bool closed = false;
};

// Reads back every <path> of an SVG (M/L/Z commands only, as otvec writes them).
std::vector<SvgPath> parse_svg(const std::string& file, double& width, double& height) {
  tinyxml2::XMLDocument doc;
  EXPECT_EQ(doc.LoadFile(file.c_str()), tinyxml2::XML_SUCCESS);
  std::vector<SvgPath> out;
  const tinyxml2::XMLElement* svg = doc.FirstChildElement("svg");
  std::istringstream vb(svg->Attribute("viewBox"));
  double x0, y0;
  vb >> x0 >> y0 >> width >> height;
  // Document order: paths are written one per polyline, in order.
  std::function<void(const tinyxml2::XMLElement*)> visit = [&](const tinyxml2::XMLElement* e) {
    if (std::string(e->Name()) == "path") {
      SvgPath p;
      std::string text = e->Attribute("d");
      for (size_t i = text.size(); i-- > 0;)  // "M12 3 L4 5" as "M 12 3 L 4 5"
        if (std::isalpha(static_cast<unsigned char>(text[i]))) text.insert(i + 1, " ");
      std::istringstream d(text);
      std::string cmd;
      while (d >> cmd) {
        if (cmd == "Z") { p.closed = true; continue; }
        Vec2 v;
        d >> v.x >> v.y;
        p.points.push_back(v);
      }
      out.push_back(p);
    }
    for (const tinyxml2::XMLElement* c = e->FirstChildElement(); c; c = c->NextSiblingElement()) visit(c);
  };
  visit(svg);
  return out;
}

std::string head(const std::string& file, size_t n) {
  std::ifstream in(file, std::ios::binary);
  std::string s(n, '\0');
  in.read(s.data(), n);
  s.resize(in.gcount());
  return s;
}

bool same(Vec2 a, Vec2 b) { return std::abs(a.x - b.x) < 1e-3 && std::abs(a.y - b.y) < 1e-3; }

} // namespace

// Polylines: the square is one closed chain, the open one is one chain, the junction ends chains.
TEST(Export, ChainsEdgesIntoPolylines) {
  const Reconstruction r = known_result();
  const std::vector<Polyline> ps = chain_polylines(r);
  ASSERT_EQ(ps.size(), 5u);  // square, open polyline, and three chains out of the junction
  int closed = 0;
  for (const Polyline& p : ps) {
    closed += p.closed;
    if (p.closed) {
      EXPECT_EQ(p.vertices.size(), 4u);
    }
  }
  EXPECT_EQ(closed, 1);
}

// On random planar graphs, the polylines cover every edge exactly once, with consecutive vertices.
TEST(Export, PolylinesCoverEveryEdgeOnce) {
  std::mt19937 rng(3);
  for (int trial = 0; trial < 50; ++trial) {
    Reconstruction r;
    const int n = 5 + trial % 20;
    for (int i = 0; i < n; ++i) r.vertices.push_back({double(i), double(i * i % 7)});
    r.vertex_mass.assign(n, 0);
    std::set<std::pair<int, int>> seen;
    for (int k = 0; k < 2 * n; ++k) {
      int a = rng() % n, b = rng() % n;
      if (a == b) continue;
      if (a > b) std::swap(a, b);
      if (seen.insert({a, b}).second) r.edges.push_back(edge(a, b));
    }
    std::vector<int> used(r.edges.size(), 0);
    for (const Polyline& p : chain_polylines(r)) {
      const size_t ne = p.edges.size();
      ASSERT_EQ(p.vertices.size(), p.closed ? ne : ne + 1);
      for (size_t i = 0; i < ne; ++i) {
        const ResultEdge& e = r.edges[p.edges[i]];
        const int u = p.vertices[i], w = p.vertices[(i + 1) % p.vertices.size()];
        EXPECT_TRUE((e.a == u && e.b == w) || (e.a == w && e.b == u));
        used[p.edges[i]]++;
      }
    }
    for (int u : used) EXPECT_EQ(u, 1);
  }
}

// The known result in SVG: without joins and reordering, one path per polyline in chain order,
// the closed flag, coordinates to 1e-3; with them (the default), every edge drawn exactly once.
TEST(Export, SvgHasOnePathPerPolyline) {
  TempDir dir;
  const Reconstruction r = known_result();
  const PointSet f = frame(120, 80);
  ExportOptions o;
  o.join = JoinMode::Off;
  o.order = false;
  write_result(dir.path("r.svg"), Format::Svg, {r, f, "known"}, o);
  double w, h;
  const std::vector<SvgPath> paths = parse_svg(dir.path("r.svg"), w, h);
  EXPECT_EQ(w, 120);
  EXPECT_EQ(h, 80);
  const std::vector<Polyline> ps = chain_polylines(r);
  ASSERT_EQ(paths.size(), ps.size());
  for (size_t i = 0; i < ps.size(); ++i) {
    EXPECT_EQ(paths[i].closed, ps[i].closed);
    ASSERT_EQ(paths[i].points.size(), ps[i].vertices.size());
    for (size_t k = 0; k < ps[i].vertices.size(); ++k) EXPECT_TRUE(same(paths[i].points[k], r.vertices[ps[i].vertices[k]]));
  }
  write_result(dir.path("j.svg"), Format::Svg, {r, f, "known"}, ExportOptions{});
  const std::vector<SvgPath> joined = parse_svg(dir.path("j.svg"), w, h);
  EXPECT_LT(joined.size(), ps.size());  // the open chains through the junction joined
  std::vector<int> drawn(r.edges.size(), 0);
  for (const SvgPath& p : joined)
    for (size_t k = 0; k + (p.closed ? 0 : 1) < p.points.size(); ++k) {
      const Vec2 a = p.points[k], b = p.points[(k + 1) % p.points.size()];
      for (size_t e = 0; e < r.edges.size(); ++e) {
        const Vec2 u = r.vertices[r.edges[e].a], v = r.vertices[r.edges[e].b];
        if ((same(a, u) && same(b, v)) || (same(a, v) && same(b, u))) ++drawn[e];
      }
    }
  for (int d : drawn) EXPECT_EQ(d, 1);
  // Isolated vertices as dots when asked, in their own layer.
  o.draw_isolated = true;
  write_result(dir.path("d.svg"), Format::Svg, {r, f, "known"}, o);
  tinyxml2::XMLDocument doc;
  doc.LoadFile(dir.path("d.svg").c_str());
  const tinyxml2::XMLElement* g = doc.FirstChildElement("svg")->FirstChildElement("g");
  while (g && std::string(g->Attribute("id")) != "dots") g = g->NextSiblingElement("g");
  ASSERT_NE(g, nullptr);
  const tinyxml2::XMLElement* c = g->FirstChildElement("circle");
  ASSERT_NE(c, nullptr);
  EXPECT_DOUBLE_EQ(c->DoubleAttribute("cx"), 5);
}

// PDF, PS, EPS and PNG: valid files of the image's size, ink where the edges are.
TEST(Export, CairoFormatsHaveThePageSize) {
  TempDir dir;
  const Reconstruction r = known_result();
  const PointSet f = frame(120, 80);
  ExportOptions o;
  o.stroke_width = 2;
  for (Format fmt : {Format::Pdf, Format::Ps, Format::Eps, Format::Png})
    write_result(dir.path("r." + format_extension(fmt)), fmt, {r, f, "known"}, o);
  EXPECT_EQ(head(dir.path("r.pdf"), 4), "%PDF");
  EXPECT_EQ(head(dir.path("r.ps"), 4), "%!PS");
  EXPECT_EQ(head(dir.path("r.eps"), 4), "%!PS");
  if (std::system("command -v pdfinfo >/dev/null 2>&1") == 0) {
    const std::string cmd = "pdfinfo " + dir.path("r.pdf") + " > " + dir.path("info.txt");
    ASSERT_EQ(std::system(cmd.c_str()), 0);
    std::ifstream in(dir.path("info.txt"));
    std::string line, size;
    while (std::getline(in, line))
      if (line.rfind("Page size:", 0) == 0) size = line;
    EXPECT_NE(size.find("90 x 60 pts"), std::string::npos) << size;  // 120 x 80 px at 96 dpi
  }
  cv::Mat png = cv::imread(dir.path("r.png"), cv::IMREAD_GRAYSCALE);
  ASSERT_EQ(png.cols, 120);
  ASSERT_EQ(png.rows, 80);
  EXPECT_LT(png.at<uint8_t>(10, 20), 100);  // on the square's top side
  EXPECT_LT(png.at<uint8_t>(20, 30), 100);  // on its right side
  EXPECT_GT(png.at<uint8_t>(20, 20), 200);  // inside it
}

// cairo's limit is the page's size in its own units: a 40,000 px wide page is refused as PNG
// (and as PDF at 96 dpi, 30,000 pt, it is drawn), and written as SVG.
TEST(Export, OnlyCairoPagesHaveCairosLimit) {
  TempDir dir;
  const Reconstruction r = known_result();
  const PointSet f = frame(40000, 80);
  EXPECT_THROW(write_result(dir.path("r.png"), Format::Png, {r, f, "wide"}, {}), InvalidInput);
  EXPECT_FALSE(std::filesystem::exists(dir.path("r.png")));
  EXPECT_NO_THROW(write_result(dir.path("r.pdf"), Format::Pdf, {r, f, "wide"}, {}));
  EXPECT_NO_THROW(write_result(dir.path("r.svg"), Format::Svg, {r, f, "wide"}, {}));
  ExportOptions at72;
  at72.dpi = 72;
  EXPECT_THROW(write_result(dir.path("s.pdf"), Format::Pdf, {r, f, "wide"}, at72), InvalidInput);
}

// Segments text, JSON and DXF carry the edges.
TEST(Export, DataFormats) {
  TempDir dir;
  const Reconstruction r = known_result();
  const PointSet f = frame(120, 80);
  write_result(dir.path("r.txt"), Format::Txt, {r, f, "known"}, {});
  write_result(dir.path("r.json"), Format::Json, {r, f, "known"}, {});
  ExportOptions apart;
  apart.join = JoinMode::Off;
  write_result(dir.path("r.dxf"), Format::Dxf, {r, f, "known"}, apart);
  std::ifstream txt(dir.path("r.txt"));
  int lines = 0;
  double x1, y1, x2, y2;
  while (txt >> x1 >> y1 >> x2 >> y2) ++lines;
  EXPECT_EQ(lines, 10);
  const nlohmann::json j = nlohmann::json::parse(std::ifstream(dir.path("r.json")));
  EXPECT_EQ(j["edges"].size(), 10u);
  EXPECT_EQ(j["vertices"].size(), 13u);
  EXPECT_EQ(j["isolated_vertices"].size(), 1u);
  EXPECT_EQ(j["polylines"].size(), 5u);
  std::ifstream dxf(dir.path("r.dxf"));
  std::string s((std::istreambuf_iterator<char>(dxf)), std::istreambuf_iterator<char>());
  size_t count = 0;
  for (size_t p = s.find("LWPOLYLINE"); p != std::string::npos; p = s.find("LWPOLYLINE", p + 1)) ++count;
  EXPECT_EQ(count, 5u);
  EXPECT_NE(s.find("EOF"), std::string::npos);
}

// The auto stroke width of a band of known width: within 20%.
TEST(Export, AutoWidthOfABand) {
  // A band of width 8 around y = 0 between x = 0 and 100: points evenly spread across it.
  Reconstruction r;
  r.vertices = {{0, 0}, {100, 0}};
  ResultEdge e = edge(0, 1, 0);
  const int n = 400;
  for (int i = 0; i < n; ++i) {
    const double d = -4 + 8.0 * (i + 0.5) / n;
    e.mass += 1;
    e.normal += d * d;
  }
  r.edges = {e};
  const std::vector<Polyline> ps = chain_polylines(r);
  EXPECT_NEAR(polyline_width(r, ps[0]), 8, 0.2 * 8);
  r.edges[0].width = 6;  // an edge that carries its width
  EXPECT_DOUBLE_EQ(polyline_width(r, chain_polylines(r)[0]), 6);
}

// Writing into a missing or read-only folder throws with the path and leaves nothing behind.
TEST(Export, FailedWritesLeaveNoFile) {
  TempDir dir;
  const Reconstruction r = known_result();
  const PointSet f = frame(120, 80);
  for (Format fmt : {Format::Svg, Format::Pdf, Format::Png, Format::Json}) {
    const std::string missing = dir.path("nope/r." + format_extension(fmt));
    try {
      write_result(missing, fmt, {r, f, "known"}, {});
      FAIL() << "no error";
    } catch (const IoError& e) {
      EXPECT_NE(std::string(e.what()).find(missing), std::string::npos);
    }
  }
  std::filesystem::create_directory(dir.path("ro"));
  std::filesystem::permissions(dir.path("ro"), std::filesystem::perms::owner_read | std::filesystem::perms::owner_exec);
  const bool root_ignores_permissions = [&] {
    std::ofstream probe(dir.path("ro/probe"));
    return static_cast<bool>(probe);
  }();
  if (!root_ignores_permissions) {
    for (Format fmt : {Format::Svg, Format::Pdf, Format::Png, Format::Dxf}) {
      const std::string p = dir.path("ro/r." + format_extension(fmt));
      EXPECT_THROW(write_result(p, fmt, {r, f, "known"}, {}), IoError);
    }
    EXPECT_TRUE(std::filesystem::is_empty(dir.path("ro")));
  }
  // A folder as the output path.
  EXPECT_THROW(write_result(dir.path("ro"), Format::Svg, {r, f, "known"}, {}), IoError);
  // An existing file is replaced whole.
  { std::ofstream(dir.path("old.svg")) << "old"; }
  write_result(dir.path("old.svg"), Format::Svg, {r, f, "known"}, {});
  EXPECT_EQ(head(dir.path("old.svg"), 5), "<?xml");
  for (const auto& entry : std::filesystem::directory_iterator(dir.dir()))
    EXPECT_EQ(entry.path().filename().string().find(".otvec-"), std::string::npos) << entry.path();
}
