// DXF R2000 (AC1015) with the whole structure strict readers expect: HEADER with units, CLASSES,
// the nine TABLES, the model and paper space BLOCKS, ENTITIES, and the OBJECTS of the layouts.
#include "export/data_writers.h"

#include "otvec/curves.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <iomanip>
#include <ostream>
#include <sstream>
#include <string>
#include <vector>

namespace otvec::detail {
namespace {

// Fixed handles of the structure; layers and entities follow from kFirstFree.
enum Handle : unsigned {
  kVportTable = 1, kLtypeTable, kLayerTable, kStyleTable, kViewTable, kUcsTable, kAppidTable, kDimstyleTable,
  kBlockRecordTable, kVportActive, kLtypeByBlock, kLtypeByLayer, kLtypeContinuous, kStyleStandard, kAppidAcad,
  kDimstyleStandard, kModelRecord, kPaperRecord, kModelBlock, kModelEnd, kPaperBlock, kPaperEnd, kRootDict,
  kGroupDict, kLayoutDict, kModelLayout, kPaperLayout, kPlotStyleDict, kPlotStyleNormal, kFirstFree = 0x40
};

// AutoCAD's standard lineweights, hundredths of a mm.
constexpr int kLineweights[] = {0, 5, 9, 13, 15, 18, 20, 25, 30, 35, 40, 50, 53, 60, 70, 80, 90, 100, 106, 120, 140, 158, 200, 211};

class Dxf {
public:
  explicit Dxf(std::ostream& out) : out_(out) { out_ << std::setprecision(12); }
  template <class T> void tag(int code, const T& value) { out_ << code << '\n' << value << '\n'; }
  void handle(int code, unsigned h) {
    char buf[16];
    std::snprintf(buf, sizeof buf, "%X", h);
    tag(code, buf);
  }
  void point(int code, double x, double y) {
    tag(code, x);
    tag(code + 10, y);
    tag(code + 20, 0.0);
  }
  void section(const char* name) { tag(0, "SECTION"), tag(2, name); }
  void endsec() { tag(0, "ENDSEC"); }
  void table(const char* name, unsigned h, size_t count) {
    tag(0, "TABLE"), tag(2, name), handle(5, h), handle(330, 0), tag(100, "AcDbSymbolTable"), tag(70, count);
  }
  void record(const char* type, unsigned h, unsigned owner, const char* subclass, const std::string& name) {
    tag(0, type), handle(std::string(type) == "DIMSTYLE" ? 105 : 5, h), handle(330, owner);
    tag(100, "AcDbSymbolTableRecord"), tag(100, subclass), tag(2, name), tag(70, 0);
  }
  unsigned next() { return free_++; }
  unsigned seed() const { return free_; }
  void reserve(unsigned n) { free_ += n; }

private:
  std::ostream& out_;
  unsigned free_ = kFirstFree;
};

void ltype(Dxf& d, unsigned h, const char* name, const char* text) {
  d.record("LTYPE", h, kLtypeTable, "AcDbLinetypeTableRecord", name);
  d.tag(3, text), d.tag(72, 65), d.tag(73, 0), d.tag(40, 0.0);
}

void layout(Dxf& d, unsigned h, const char* name, int tab, unsigned record, double w_mm, double h_mm) {
  d.tag(0, "LAYOUT"), d.handle(5, h), d.handle(330, kLayoutDict), d.tag(100, "AcDbPlotSettings");
  d.tag(1, ""), d.tag(2, "none_device"), d.tag(4, ""), d.tag(6, "");
  for (int c = 40; c <= 49; ++c) d.tag(c, 0.0);
  d.tag(140, 0.0), d.tag(141, 0.0), d.tag(142, 1.0), d.tag(143, 1.0), d.tag(70, tab == 0 ? 1024 : 0), d.tag(72, 1);
  d.tag(73, 0), d.tag(74, 5), d.tag(7, ""), d.tag(75, 16), d.tag(76, 0), d.tag(77, 2), d.tag(78, 300), d.tag(147, 1.0);
  d.tag(148, 0.0), d.tag(149, 0.0);
  d.tag(100, "AcDbLayout"), d.tag(1, name), d.tag(70, 1), d.tag(71, tab);
  d.tag(10, 0.0), d.tag(20, 0.0), d.tag(11, w_mm), d.tag(21, h_mm);
  d.point(12, 0, 0);
  d.point(14, 1e20, 1e20);
  d.point(15, -1e20, -1e20);
  d.tag(146, 0.0);
  d.point(13, 0, 0);
  d.point(16, 1, 0);
  d.point(17, 0, 1);
  d.tag(76, 1), d.handle(330, record);
}

int lineweight(double mm) {
  int best = 0;
  for (int w : kLineweights)
    if (std::abs(w - mm * 100) < std::abs(best - mm * 100)) best = w;
  return best;
}

} // namespace

void write_dxf(std::ostream& out, const ExportInput& in, bool curves, const ExportOptions& options) {
  const Reconstruction& r = in.result;
  // Images: y flipped so that drawings stand upright, in mm (or inches) at --dpi; point sets as they are.
  const bool image = in.input.has_frame();
  const bool inches = options.units == Units::In;
  const double k = image ? (inches ? 1.0 : 25.4) / options.dpi : 1.0;
  const double h = in.input.height;
  auto X = [&](double x) { return x * k; };
  auto Y = [&](double y) { return (image ? h - y : y) * k; };

  const PlotPaths paths = drawn_paths(Format::Dxf, in, options);
  std::vector<std::string> layers;
  if (paths.class_widths.size() <= 1) layers.push_back("lines");
  else for (size_t c = 0; c < paths.class_widths.size(); ++c) layers.push_back("width-" + std::to_string(c + 1));
  if (!r.isolated.empty()) layers.push_back("isolated");
  if (!r.outlines.empty()) layers.push_back("fills");

  // The entities first (their handles and the extents), into a buffer.
  std::ostringstream body;
  Dxf e(body);
  e.reserve(static_cast<unsigned>(layers.size()));
  double x0 = 1e300, y0 = 1e300, x1 = -1e300, y1 = -1e300;
  auto grow = [&](double x, double y) { x0 = std::min(x0, x), y0 = std::min(y0, y), x1 = std::max(x1, x), y1 = std::max(y1, y); };
  auto entity = [&](const char* type, const std::string& layer, const char* subclass, uint32_t rgb = 0, bool colored = false) {
    e.tag(0, type), e.handle(5, e.next()), e.handle(330, kModelRecord), e.tag(100, "AcDbEntity"), e.tag(8, layer);
    if (colored) e.tag(420, rgb);  // true colour, 0xRRGGBB
    e.tag(100, subclass);
  };
  for (size_t i = 0; i < paths.paths.size(); ++i) {
    const CurvePath& c = paths.paths[i];
    const std::string& layer = layers[paths.class_widths.size() <= 1 ? 0 : static_cast<size_t>(paths.width_class[i])];
    const bool colored = !paths.colors.empty();
    const uint32_t rgb = colored ? paths.colors[i] : 0;
    if (curves && options.dxf_splines) {
      // k cubic pieces: a cubic B-spline of 3k + 1 control points, every inner knot of
      // multiplicity 3 (a straight piece: control points a third of the way along).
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
      const size_t n = c.pieces.size();
      entity("SPLINE", layer, "AcDbSpline", rgb, colored);
      e.tag(210, 0.0), e.tag(220, 0.0), e.tag(230, 1.0), e.tag(70, c.closed ? 8 + 1 : 8), e.tag(71, 3), e.tag(72, 3 * n + 5);
      e.tag(73, ctrl.size()), e.tag(74, 0);
      for (size_t i = 0; i <= n; ++i)
        for (int m = 0; m < (i == 0 || i == n ? 4 : 3); ++m) e.tag(40, static_cast<double>(i));
      for (const Vec2& q : ctrl) e.point(10, X(q.x), Y(q.y)), grow(X(q.x), Y(q.y));
      continue;
    }
    std::vector<Vec2> pts;
    if (curves) {
      pts = flatten_curve(c, options.chord_error);
    } else {
      pts.push_back(c.start);
      for (const CurvePiece& p : c.pieces) pts.push_back(p.end);
    }
    if (c.closed && pts.size() > 2) pts.pop_back();  // (closed by the flag)
    entity("LWPOLYLINE", layer, "AcDbPolyline", rgb, colored);
    e.tag(90, pts.size()), e.tag(70, c.closed ? 1 : 0);
    for (const Vec2& q : pts) e.tag(10, X(q.x)), e.tag(20, Y(q.y)), grow(X(q.x), Y(q.y));
  }
  if (!r.outlines.empty()) {
    // The filled areas: each outline a closed LWPOLYLINE (what a cutter follows), and all of them
    // the boundary paths of one solid HATCH filled by odd parity (what an editor shows filled).
    std::vector<std::vector<Vec2>> rings;
    if (curves && !r.outline_curves.empty()) {
      for (const CurvePath& c : r.outline_curves) {
        std::vector<Vec2> pts = flatten_curve(c, options.chord_error);
        if (pts.size() > 2) pts.pop_back();
        rings.push_back(std::move(pts));
      }
    } else {
      rings = r.outlines;
    }
    for (const auto& ring : rings) {
      entity("LWPOLYLINE", "fills", "AcDbPolyline");
      e.tag(90, ring.size()), e.tag(70, 1);
      for (const Vec2& q : ring) e.tag(10, X(q.x)), e.tag(20, Y(q.y)), grow(X(q.x), Y(q.y));
    }
    entity("HATCH", "fills", "AcDbHatch");
    e.point(10, 0.0, 0.0), e.tag(210, 0.0), e.tag(220, 0.0), e.tag(230, 1.0);
    e.tag(2, "SOLID"), e.tag(70, 1), e.tag(71, 0), e.tag(91, rings.size());
    for (const auto& ring : rings) {
      e.tag(92, 2 + 1), e.tag(72, 0), e.tag(73, 1), e.tag(93, ring.size());  // an external polyline path, closed, no bulges
      for (const Vec2& q : ring) e.tag(10, X(q.x)), e.tag(20, Y(q.y));
      e.tag(97, 0);
    }
    e.tag(75, 0), e.tag(76, 1), e.tag(98, 0);  // odd parity, a predefined pattern, no seed points
  }
  for (const IsolatedVertex& v : r.isolated) {
    entity("POINT", "isolated", "AcDbPoint");
    e.point(10, X(v.position.x), Y(v.position.y));
    grow(X(v.position.x), Y(v.position.y));
  }
  if (image) grow(0, 0), grow(X(in.input.width), Y(0));
  if (!(x1 >= x0)) x0 = y0 = x1 = y1 = 0;

  const unsigned first_empty = e.next();  // the handles of the OBJECTS' empty dictionaries
  e.reserve(16);

  Dxf d(out);
  d.section("HEADER");
  d.tag(9, "$ACADVER"), d.tag(1, "AC1015");
  d.tag(9, "$HANDSEED"), d.handle(5, e.seed());
  d.tag(9, "$INSUNITS"), d.tag(70, image ? (inches ? 1 : 4) : 0);
  d.tag(9, "$MEASUREMENT"), d.tag(70, image && inches ? 0 : 1);
  d.tag(9, "$EXTMIN"), d.point(10, x0, y0);
  d.tag(9, "$EXTMAX"), d.point(10, x1, y1);
  d.tag(9, "$LIMMIN"), d.tag(10, x0), d.tag(20, y0);
  d.tag(9, "$LIMMAX"), d.tag(10, x1), d.tag(20, y1);
  d.endsec();
  d.section("CLASSES");
  d.endsec();

  d.section("TABLES");
  d.table("VPORT", kVportTable, 1);
  d.record("VPORT", kVportActive, kVportTable, "AcDbViewportTableRecord", "*Active");
  d.tag(10, 0.0), d.tag(20, 0.0), d.tag(11, 1.0), d.tag(21, 1.0), d.tag(12, (x0 + x1) / 2), d.tag(22, (y0 + y1) / 2);
  d.tag(13, 0.0), d.tag(23, 0.0), d.tag(14, 10.0), d.tag(24, 10.0), d.tag(15, 10.0), d.tag(25, 10.0);
  d.tag(16, 0.0), d.tag(26, 0.0), d.tag(36, 1.0), d.tag(17, 0.0), d.tag(27, 0.0), d.tag(37, 0.0);
  d.tag(40, std::max(y1 - y0, 1e-9) * 1.1), d.tag(41, std::max(x1 - x0, 1e-9) / std::max(y1 - y0, 1e-9)), d.tag(42, 50.0);
  d.tag(43, 0.0), d.tag(44, 0.0), d.tag(50, 0.0), d.tag(51, 0.0), d.tag(71, 0), d.tag(72, 100), d.tag(73, 1), d.tag(74, 3);
  d.tag(75, 0), d.tag(76, 0), d.tag(77, 0), d.tag(78, 0);
  d.tag(0, "ENDTAB");
  d.table("LTYPE", kLtypeTable, 3);
  ltype(d, kLtypeByBlock, "ByBlock", "");
  ltype(d, kLtypeByLayer, "ByLayer", "");
  ltype(d, kLtypeContinuous, "Continuous", "Solid line");
  d.tag(0, "ENDTAB");
  d.table("LAYER", kLayerTable, layers.size() + 1);
  auto layer = [&](unsigned hdl, const std::string& name, int weight) {
    d.record("LAYER", hdl, kLayerTable, "AcDbLayerTableRecord", name);
    d.tag(62, 7), d.tag(6, "Continuous"), d.tag(370, weight), d.handle(390, kPlotStyleNormal);
  };
  layer(kFirstFree - 1, "0", -3);
  for (size_t i = 0; i < layers.size(); ++i) {
    const bool lines = i < std::max<size_t>(paths.class_widths.size(), 1);
    const double w = lines && !paths.class_widths.empty() ? paths.class_widths[i] * k * (inches ? 25.4 : 1) : 0;
    layer(kFirstFree + static_cast<unsigned>(i), layers[i], image && lines ? lineweight(w) : -3);
  }
  d.tag(0, "ENDTAB");
  d.table("STYLE", kStyleTable, 1);
  d.record("STYLE", kStyleStandard, kStyleTable, "AcDbTextStyleTableRecord", "Standard");
  d.tag(40, 0.0), d.tag(41, 1.0), d.tag(50, 0.0), d.tag(71, 0), d.tag(42, 2.5), d.tag(3, "txt"), d.tag(4, "");
  d.tag(0, "ENDTAB");
  d.table("VIEW", kViewTable, 0);
  d.tag(0, "ENDTAB");
  d.table("UCS", kUcsTable, 0);
  d.tag(0, "ENDTAB");
  d.table("APPID", kAppidTable, 1);
  d.record("APPID", kAppidAcad, kAppidTable, "AcDbRegAppTableRecord", "ACAD");
  d.tag(0, "ENDTAB");
  d.table("DIMSTYLE", kDimstyleTable, 1);
  d.tag(100, "AcDbDimStyleTable"), d.tag(71, 0);
  d.record("DIMSTYLE", kDimstyleStandard, kDimstyleTable, "AcDbDimStyleTableRecord", "Standard");
  d.tag(0, "ENDTAB");
  d.table("BLOCK_RECORD", kBlockRecordTable, 2);
  d.record("BLOCK_RECORD", kModelRecord, kBlockRecordTable, "AcDbBlockTableRecord", "*Model_Space");
  d.handle(340, kModelLayout);
  d.record("BLOCK_RECORD", kPaperRecord, kBlockRecordTable, "AcDbBlockTableRecord", "*Paper_Space");
  d.handle(340, kPaperLayout);
  d.tag(0, "ENDTAB");
  d.endsec();

  d.section("BLOCKS");
  auto block = [&](unsigned begin, unsigned end, unsigned record, const char* name, bool paper) {
    d.tag(0, "BLOCK"), d.handle(5, begin), d.handle(330, record), d.tag(100, "AcDbEntity");
    if (paper) d.tag(67, 1);
    d.tag(8, "0"), d.tag(100, "AcDbBlockBegin"), d.tag(2, name), d.tag(70, 0), d.point(10, 0, 0), d.tag(3, name), d.tag(1, "");
    d.tag(0, "ENDBLK"), d.handle(5, end), d.handle(330, record), d.tag(100, "AcDbEntity");
    if (paper) d.tag(67, 1);
    d.tag(8, "0"), d.tag(100, "AcDbBlockEnd");
  };
  block(kModelBlock, kModelEnd, kModelRecord, "*Model_Space", false);
  block(kPaperBlock, kPaperEnd, kPaperRecord, "*Paper_Space", true);
  d.endsec();

  d.section("ENTITIES");
  out << body.str();
  d.endsec();

  d.section("OBJECTS");
  // The root dictionary with every entry a reader would otherwise make up (empty but the
  // layouts and the plot style the layers name).
  static const char* const kEmpty[] = {"ACAD_COLOR", "ACAD_GROUP", "ACAD_MATERIAL", "ACAD_MLEADERSTYLE", "ACAD_MLINESTYLE",
                                       "ACAD_PLOTSETTINGS", "ACAD_SCALELIST", "ACAD_TABLESTYLE", "ACAD_VISUALSTYLE"};
  d.tag(0, "DICTIONARY"), d.handle(5, kRootDict), d.handle(330, 0), d.tag(100, "AcDbDictionary"), d.tag(281, 1);
  for (size_t i = 0; i < std::size(kEmpty); ++i) {
    d.tag(3, kEmpty[i]), d.handle(350, std::string(kEmpty[i]) == "ACAD_GROUP" ? kGroupDict : first_empty + static_cast<unsigned>(i));
    if (std::string(kEmpty[i]) == "ACAD_GROUP") d.tag(3, "ACAD_LAYOUT"), d.handle(350, kLayoutDict);
    if (std::string(kEmpty[i]) == "ACAD_PLOTSETTINGS") d.tag(3, "ACAD_PLOTSTYLENAME"), d.handle(350, kPlotStyleDict);
  }
  for (size_t i = 0; i < std::size(kEmpty); ++i) {
    const unsigned hdl = std::string(kEmpty[i]) == "ACAD_GROUP" ? kGroupDict : first_empty + static_cast<unsigned>(i);
    d.tag(0, "DICTIONARY"), d.handle(5, hdl), d.handle(330, kRootDict), d.tag(100, "AcDbDictionary"), d.tag(281, 1);
  }
  d.tag(0, "DICTIONARY"), d.handle(5, kLayoutDict), d.handle(330, kRootDict), d.tag(100, "AcDbDictionary"), d.tag(281, 1);
  d.tag(3, "Model"), d.handle(350, kModelLayout), d.tag(3, "Layout1"), d.handle(350, kPaperLayout);
  d.tag(0, "ACDBDICTIONARYWDFLT"), d.handle(5, kPlotStyleDict), d.handle(330, kRootDict), d.tag(100, "AcDbDictionary");
  d.tag(281, 1), d.tag(3, "Normal"), d.handle(350, kPlotStyleNormal), d.tag(100, "AcDbDictionaryWithDefault");
  d.handle(340, kPlotStyleNormal);
  d.tag(0, "ACDBPLACEHOLDER"), d.handle(5, kPlotStyleNormal), d.handle(330, kPlotStyleDict);
  layout(d, kModelLayout, "Model", 0, kModelRecord, 420, 297);
  layout(d, kPaperLayout, "Layout1", 1, kPaperRecord, 420, 297);
  d.endsec();
  d.tag(0, "EOF");
}

} // namespace otvec::detail
