// The pipeline and its defaults: input -> points -> reconstruction -> clean-up.
#include "otvec/vectorize.h"

#include "pipeline/ink_colours.h"
#include "pipeline/point_scale.h"
#include "outline/boundary_loops.h"
#include "outline/fill_regions.h"
#include "raster/page_distance.h"
#include "raster/stroke_width.h"

#include "otvec/errors.h"
#include "otvec/memory_limit.h"
#include "otvec/outlines.h"

#include <opencv2/imgproc.hpp>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <filesystem>

namespace otvec {
namespace {

using Clock = std::chrono::steady_clock;
double seconds_between(Clock::time_point a, Clock::time_point b) { return std::chrono::duration<double>(b - a).count(); }

// Peak memory of the engine per input point (otvec-bench reports it), rounded up.
constexpr double kEngineBytesPerPoint = 400;

// A speckled page: over 8% of the ink in specks (blobs no longer than twice their width).
constexpr double kSpeckledFraction = 0.08;
// Above this share of the ink in no line (isolated vertices, filtered edges), a warning says so.
constexpr double kLeftOutWarning = 0.25;
// Images stop by a tolerance of 1 px, and 0.6 px on speckled pages, where a tighter fit keeps
// specks from being drawn into the lines.
constexpr double kImageTolerance = 1.0, kSpeckledTolerance = 0.6;
// Groups of edges none of which reaches this relevance are specks chained by short edges.
constexpr double kImageComponentRelevance = 50, kSpeckledComponentRelevance = 200;
// ... the stronger component rule only where specks are this share of the ink (salt and pepper):
// below it, small text and dotted lines are more of the small groups than noise is.
constexpr double kHeavySpeckFraction = 0.25;
// A group of edges under the component relevance is a line all the same (a faint contour among
// specks) where at least this share of it lies on ink and it is this many pixels long.
constexpr double kOnInkShare = 0.95, kOnInkLength = 20;
// Point sets stop by a tolerance of this many times their spacing (the median distance from a
// point to its 8th nearest), or where they have none (most points on others) this share of their
// diagonal; but where their lines' scatter is over a sixth of the spacing (points dense across a
// noisy line, which that tolerance would leave a band of triangles), kNoiseTolerance times the
// scatter.
constexpr double kSpacingTolerance = 0.2, kPointSetTolerance = 0.004;
constexpr double kNoiseTolerance = 6;
// Without a tolerance given, the tangential one is this many times the normal one.
constexpr double kTangentialPerNormal = 3;
// Curves keep within this distance of the polylines: on images in pixels, on point sets as a
// share of the engine's tolerance.
constexpr double kImageCurveTolerance = 0.5, kCurvePerTolerance = 0.5;

// Outlines keep within this RMS distance of the ink's boundary, pixels.
constexpr double kOutlineTolerance = 0.5;
// A loop enclosing less than this many square pixels (a speck or a pinhole of one or two pixels, as
// potrace's default "turd size") is left out.
constexpr double kMinOutlineArea = 2;

void say(const VectorizeOptions& o, const std::string& what) {
  if (o.stage) o.stage(what);
}

// The filled areas of an image: their regions' boundaries, simplified; their points leave `out.input`.
struct Fills {
  std::vector<std::vector<Vec2>> loops;     // the boundaries, as traced on the pixels
  std::vector<std::vector<Vec2>> outlines;  // ... simplified
  double mass = 0;                          // the points taken out
};

Fills trace_fills(VectorizeResult& out, const InkMask& mask, const VectorizeOptions& opt) {
  Fills f;
  if (!out.image || mask.width <= 0 || opt.trace == TraceMode::Centerline || opt.raster.mode != RasterMode::Gray) return f;
  if (opt.trace == TraceMode::Auto) {
    // Most pages: no stroke wide enough anywhere (the front end measured each pixel's).
    double widest = 0;
    for (const WeightedPoint& p : out.input.points) widest = std::max(widest, p.width);
    if (widest < (detail::narrowest_area_width() - 1) * mask.unit) return f;
  }
  say(opt, "finding filled areas");
  const detail::FillRegions regions = detail::fill_regions(mask, opt.trace == TraceMode::Outline);
  out.fill_regions = regions.regions;
  if (regions.regions == 0) return f;
  // With curves, slits and pinholes a pixel wide (between the strands of a brushed tail) are
  // closed: a curve cannot run up and down a slit narrower than its tolerance without crossing.
  std::vector<uint8_t> closed = regions.fill;
  if (opt.curves) {
    cv::Mat m(mask.height, mask.width, CV_8U, closed.data());
    cv::morphologyEx(m, m, cv::MORPH_CLOSE, cv::getStructuringElement(cv::MORPH_RECT, {3, 3}), {-1, -1}, 1,
                     cv::BORDER_CONSTANT, cv::Scalar(0));
  }
  f.loops = detail::boundary_loops(closed, mask.width, mask.height, mask.unit);
  // Specks and pinholes of a pixel or two are no outline.
  auto tiny = [&](const std::vector<Vec2>& loop) { return std::abs(detail::loop_area(loop)) < kMinOutlineArea * mask.unit * mask.unit; };
  f.loops.erase(std::remove_if(f.loops.begin(), f.loops.end(), tiny), f.loops.end());
  {
    // Specks are a share of the strokes' ink, not of the areas' (a filled disc is a blob no longer
    // than twice its width).
    cv::Mat strokes(mask.height, mask.width, CV_8U);
    for (int y = 0; y < mask.height; ++y)
      for (int x = 0; x < mask.width; ++x) {
        const size_t i = static_cast<size_t>(y) * mask.width + x;
        strokes.at<uint8_t>(y, x) = mask.ink[i] && !regions.fill[i] ? 255 : 0;
      }
    out.speck_fraction = detail::speck_fraction(strokes, detail::page_distance(strokes));
  }
  std::vector<WeightedPoint>& pts = out.input.points;
  const double total = out.input.total_mass();
  auto in_fill = [&](const WeightedPoint& p) {
    const double cx = std::floor(p.x / mask.unit), cy = std::floor(p.y / mask.unit);
    return cx >= 0 && cy >= 0 && cx < mask.width && cy < mask.height &&
           regions.fill[static_cast<size_t>(cy) * mask.width + static_cast<size_t>(cx)];
  };
  for (const WeightedPoint& p : pts)
    if (in_fill(p)) f.mass += p.mass;
  pts.erase(std::remove_if(pts.begin(), pts.end(), in_fill), pts.end());
  out.fill_share = total > 0 ? f.mass / total : 0;
  ReconstructOptions eo;
  eo.seed = opt.engine.seed;
  eo.threads = opt.engine.threads;
  eo.tolerance = (opt.outline_tolerance > 0 ? opt.outline_tolerance : kOutlineTolerance * mask.unit);
  eo.tangential_tolerance = kTangentialPerNormal * eo.tolerance;
  say(opt, std::to_string(f.loops.size()) + " outlines of " + std::to_string(regions.regions) + " filled areas");
  f.outlines = simplify_outlines(f.loops, eo);
  return f;
}

VectorizeResult run(VectorizeResult out, InkMask mask, const VectorizeOptions& opt, const std::string& name,
                    Clock::time_point start) {
  const auto read = Clock::now();
  out.seconds_load = seconds_between(start, read);
  const Fills fills = trace_fills(out, mask, opt);
  const auto loaded = Clock::now();
  out.seconds_outlines = seconds_between(read, loaded);
  const std::vector<WeightedPoint>& points = out.input.points;
  const double limit = opt.max_memory > 0 ? static_cast<double>(opt.max_memory) : static_cast<double>(default_memory_limit());
  const double need = points.size() * kEngineBytesPerPoint;
  if (need > limit)
    throw InvalidInput(name + ": " + std::to_string(points.size()) + " points need about " +
                       std::to_string(static_cast<long>(need / 1048576)) + " MB, over the limit of " +
                       std::to_string(static_cast<long>(limit / 1048576)) +
                       " MB; use --max-points, --scale or a higher --max-memory");

  // The engine's stop rule and measure, with the defaults of a tool that "just works".
  ReconstructOptions& eo = out.engine;
  eo = opt.engine;
  const bool speckled = out.speck_fraction > kSpeckledFraction;
  double x0 = 1e300, y0 = 1e300, x1 = -1e300, y1 = -1e300;
  for (const auto& p : points) x0 = std::min(x0, p.x), x1 = std::max(x1, p.x), y0 = std::min(y0, p.y), y1 = std::max(y1, p.y);
  const double diag = std::hypot(x1 - x0, y1 - y0);
  const bool by_tolerance = eo.target_vertices == 0;
  // A point set's own scale: the tolerance of a set given none (and of its curves).
  auto point_set_tolerance = [&] {
    const detail::PointScale scale = detail::point_scale(points);
    if (!(scale.spacing > 0)) return std::max(1e-300, kPointSetTolerance * diag);
    return scale.spacing < kNoiseTolerance * scale.noise ? kNoiseTolerance * scale.noise : kSpacingTolerance * scale.spacing;
  };
  if (opt.tolerance >= 0) eo.tolerance = opt.tolerance;
  else if (by_tolerance) eo.tolerance = out.image ? (speckled ? kSpeckledTolerance : kImageTolerance) : point_set_tolerance();
  if (opt.tangential_tolerance >= 0) eo.tangential_tolerance = opt.tangential_tolerance;
  else if (by_tolerance) eo.tangential_tolerance = kTangentialPerNormal * eo.tolerance;
  if (opt.width == InkWidth::Band) eo.width_model = WidthModel::Prior;
  if (opt.max_width > 0) {
    eo.width_model = WidthModel::Free;
    eo.max_width = opt.max_width;
  }
  eo.component_relevance = opt.component_relevance >= 0 ? opt.component_relevance
                           : out.image ? (out.speck_fraction > kHeavySpeckFraction ? kSpeckledComponentRelevance : kImageComponentRelevance)
                                       : 0;
  // The on-ink rule reads the mask, which lives only in this function: out.engine drops the rule
  // once the engine has run.
  const bool on_ink_components = out.image && mask.width > 0 && eo.component_relevance > 0 && !eo.keep_component;
  if (on_ink_components) {
    eo.keep_component = [&mask](const std::vector<std::pair<Vec2, Vec2>>& segments) {
      double length = 0;
      size_t on = 0, all = 0;
      for (const auto& [a, b] : segments) {
        const double l = std::hypot(b.x - a.x, b.y - a.y);
        length += l;
        const int n = std::max(1, static_cast<int>(std::ceil(2 * l / mask.unit)));  // every half pixel
        for (int k = 0; k < n; ++k) {
          const double t = (k + 0.5) / n;
          on += mask.covers(a.x + t * (b.x - a.x), a.y + t * (b.y - a.y)) ? 1 : 0;
        }
        all += static_cast<size_t>(n);
      }
      return length >= kOnInkLength * mask.unit && static_cast<double>(on) >= kOnInkShare * static_cast<double>(all);
    };
  }
  if (points.empty() && fills.mass > 0) {
    // All the ink is in filled areas (or specks too small to outline): no stroke to reconstruct.
    out.reconstruction = {};
    for (size_t i = 0; i < eo.levels.size(); ++i) out.reconstruction.levels.emplace_back();
  } else {
    say(opt, std::to_string(points.size()) + " points, reconstructing");
    try {
      out.reconstruction = opt.reconstruct ? opt.reconstruct(points, eo) : reconstruct(points, eo);
    } catch (const InvalidInput& e) {
      throw InvalidInput(name + ": " + e.what());
    }
  }
  if (on_ink_components) eo.keep_component = nullptr;
  const auto reconstructed = Clock::now();
  out.seconds_reconstruct = seconds_between(loaded, reconstructed);

  // Structure at the scale of the strokes (images): ends that stop short of a stroke join it,
  // junctions closer than a stroke width become one, spurs shorter than one go.
  out.tidied = opt.tidy == TidyMode::On || (opt.tidy == TidyMode::Auto && out.image);
  if (out.tidied) {
    TidyOptions to = opt.tidy_options;
    to.min_width = out.image ? 1.0 : 0.0;
    std::span<const WeightedPoint> ink;
    if (out.image) ink = points;
    std::function<bool(double, double)> on_ink;
    std::function<double(double, double)> darkness;
    if (mask.width > 0) {
      on_ink = [&mask](double x, double y) { return mask.covers(x, y); };
      darkness = [&mask](double x, double y) { return mask.darkness(x, y); };
    }
    out.tidy = tidy(out.reconstruction.result, to, ink, on_ink, darkness);
    for (auto& level : out.reconstruction.levels) tidy(level, to, ink, on_ink, darkness);
  }
  const auto tidied = Clock::now();
  out.seconds_tidy = seconds_between(reconstructed, tidied);
  if (opt.curves) {
    CurveOptions co;
    co.corner_angle = opt.corner_angle;
    const double engine_tolerance = eo.tolerance > 0 ? eo.tolerance : point_set_tolerance();
    co.tolerance = opt.curve_tolerance >= 0 ? opt.curve_tolerance
                   : out.image                ? kImageCurveTolerance
                                              : kCurvePerTolerance * engine_tolerance;
    fit_curves(out.reconstruction.result, co, points);
    for (auto& level : out.reconstruction.levels) fit_curves(level, co, points);
    if (!fills.outlines.empty()) {
      out.reconstruction.result.outline_curves = fit_outline_curves(fills.outlines, co, fills.loops);
      for (auto& level : out.reconstruction.levels) level.outline_curves = out.reconstruction.result.outline_curves;
    }
  }
  out.reconstruction.result.outlines = fills.outlines;
  for (auto& level : out.reconstruction.levels) level.outlines = fills.outlines;
  out.seconds_curves = seconds_between(tidied, Clock::now());
  if (!out.colour.empty()) {
    detail::colour_edges(out.reconstruction.result, out.colour);
    for (auto& level : out.reconstruction.levels) detail::colour_edges(level, out.colour);
  }
  // Nothing left out silently: the share of the ink that ends in no drawn line.
  const Reconstruction& r = out.reconstruction.result;
  double left = 0;
  for (const IsolatedVertex& v : r.isolated) left += v.mass;
  for (const ResultEdge& e : r.filtered_edges) left += e.mass;
  const double total = out.input.total_mass() + fills.mass;
  out.ink_left_out = total > 0 ? std::min(1.0, left / total) : 0;
  if (out.image && out.ink_left_out > kLeftOutWarning)
    out.warnings.push_back(name + ": " + std::to_string(static_cast<int>(std::lround(100 * out.ink_left_out))) +
                           "% of the ink is in no line (specks and faint edges left out); for small text or dotted "
                           "lines try --component-relevance 0, and --dots to draw what is left out");
  return out;
}

VectorizeResult from_raster(RasterPoints rp) {
  VectorizeResult out;
  out.input = std::move(rp.points);
  out.image = true;
  out.threshold = rp.threshold;
  out.inverted = rp.inverted;
  out.ink_pixels = rp.kept_pixels;
  out.speck_fraction = rp.speck_fraction;
  out.warnings = std::move(rp.warnings);
  out.colour = std::move(rp.colour);
  return out;
}

RasterOptions raster_for(const VectorizeOptions& opt) {
  RasterOptions ro = opt.raster;
  ro.stroke_widths = opt.width != InkWidth::None;
  ro.contract = opt.width == InkWidth::Contract;
  if (opt.max_memory > 0) ro.max_memory = opt.max_memory;
  return ro;
}

} // namespace

RasterOptions default_raster_options() {
  RasterOptions o;
  o.threshold_kind = ThresholdKind::Otsu;
  o.background_radius = 30;
  o.stroke_widths = o.contract = true;
  // Large pages: contraction piles each stroke's pixels onto its ridge; merging those within a
  // quarter pixel divides the engine's points by a few times. Smaller inputs are left exact.
  o.merge_cell = 0.25;
  o.merge_min_points = 200000;
  return o;
}

bool looks_like_point_set(const std::string& path) {
  std::string ext = std::filesystem::path(path).extension().string();
  for (auto& c : ext) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
  return ext == ".xy" || ext == ".xym" || ext == ".txt" || ext == ".csv";
}

VectorizeResult vectorize_file(const std::string& path, const VectorizeOptions& opt) {
  const auto start = Clock::now();
  if (looks_like_point_set(path) && !file_starts_as_image(path)) {
    VectorizeResult out;
    out.input = read_point_set_file(path, opt.max_points, opt.engine.seed);
    return run(std::move(out), {}, opt, path, start);
  }
  say(opt, "reading image");
  RasterPoints rp = read_image_points(path, raster_for(opt));
  InkMask mask = std::move(rp.mask);
  return run(from_raster(std::move(rp)), std::move(mask), opt, path, start);
}

VectorizeResult vectorize_pixels(const PixelView& pixels, const VectorizeOptions& opt, const std::string& name) {
  const auto start = Clock::now();
  say(opt, "reading image");
  RasterPoints rp = pixel_points(pixels, name, raster_for(opt));
  InkMask mask = std::move(rp.mask);
  return run(from_raster(std::move(rp)), std::move(mask), opt, name, start);
}

VectorizeResult vectorize_image_bytes(const std::vector<uint8_t>& bytes, const VectorizeOptions& opt, const std::string& name) {
  const auto start = Clock::now();
  say(opt, "reading image");
  RasterPoints rp = decode_image_points(bytes, name, raster_for(opt));
  InkMask mask = std::move(rp.mask);
  return run(from_raster(std::move(rp)), std::move(mask), opt, name, start);
}

VectorizeResult vectorize_raster(RasterPoints rp, const VectorizeOptions& opt, const std::string& name) {
  InkMask mask = std::move(rp.mask);
  return run(from_raster(std::move(rp)), std::move(mask), opt, name, Clock::now());
}

VectorizeResult vectorize_points(PointSet points, const VectorizeOptions& opt, const std::string& name) {
  VectorizeResult out;
  out.input = std::move(points);
  return run(std::move(out), {}, opt, name, Clock::now());
}

} // namespace otvec
