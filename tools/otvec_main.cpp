// otvec: the command line. Maps arguments onto the library's options, runs the pipeline
// input -> points -> reconstruction -> exporters for each input, and reports.
//
// Exit codes: 0 success, 1 usage error, 2 bad input, 3 output failure.
#include "cli_common.h"
#include "compare_command.h"
#include "otvec/cgal_baseline.h"
#include "otvec/errors.h"
#include "otvec/export.h"
#include "otvec/memory_limit.h"
#include "otvec/point_set.h"
#include "otvec/polylines.h"
#include "otvec/raster.h"
#include "otvec/reconstruct.h"
#include "otvec/tidy.h"

#include <CLI/CLI.hpp>
#include <nlohmann/json.hpp>

#include <unistd.h>

#include <algorithm>
#include <atomic>
#include <random>
#include <chrono>
#include <cmath>
#include <cerrno>
#include <csignal>
#include <cstring>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <mutex>
#include <sstream>
#include <thread>

#ifndef OTVEC_VERSION
#define OTVEC_VERSION "unknown"
#endif

namespace fs = std::filesystem;
using Clock = std::chrono::steady_clock;

namespace {

using namespace otvec_cli;

// Peak memory of the engine per input point, measured by otvec-bench (339 MB at 10^6 points),
// rounded up.
constexpr double kEngineBytesPerPoint = 400;

struct Settings {
  std::vector<std::string> inputs;
  std::vector<std::string> outputs;
  std::vector<std::string> formats;
  std::string out_dir;
  // engine
  long long vertices = 0;
  double tolerance = -1;
  double tangential_tolerance = -1;
  std::vector<size_t> levels;
  size_t relocation = 100;
  size_t sample = 10;
  size_t init_points = 0;
  double init_cell = 0;
  double merge_cell = -1;
  double relevance = -1;
  double component_relevance = -1;
  uint64_t seed = 1;
  std::string engine = "otvec";
  std::string width_model = "auto";
  double max_width = -1;
  std::string tidy = "auto";
  // front end
  std::string mode = "gray";
  bool invert = false;
  bool no_invert = false;
  std::string threshold = "otsu";
  bool binary = false;
  double blur = 0;
  bool scharr = false;
  double flatten = 30;
  size_t max_points = 0;
  std::string crop;
  double scale = 1;
  uint64_t max_pixels = otvec::RasterOptions{}.max_pixels;
  double max_memory_mb = 0;
  // exporter
  std::string stroke_width = "auto";
  std::string color = "#000000";
  std::string background;
  double dpi = 72;
  bool debug_layer = false;
  bool dots = false;
  double min_dot_mass = -1;
  // reporting
  std::string stats;
  bool quiet = false;
  bool verbose = false;
  int jobs = 0;
  unsigned threads = 0;
};

std::mutex g_err_mutex;
void say(const std::string& s) {
  std::lock_guard<std::mutex> lock(g_err_mutex);
  std::cerr << s << std::flush;
}

bool is_point_set_name(const std::string& path) {
  if (path == "-") return true;
  std::string ext = fs::path(path).extension().string();
  for (auto& c : ext) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
  return ext == ".xy" || ext == ".xym" || ext == ".txt" || ext == ".csv";
}

otvec::PixelRect parse_crop(const std::string& s) {
  otvec::PixelRect r;
  char c1, c2, c3;
  std::istringstream in(s);
  if (!(in >> r.x >> c1 >> r.y >> c2 >> r.width >> c3 >> r.height) || c1 != ',' || c2 != ',' || c3 != ',' ||
      !in.eof() || r.width <= 0 || r.height <= 0)
    throw Failure{kUsage, "--crop '" + printable(s, 40) + "': expected X,Y,W,H with W, H > 0"};
  return r;
}

otvec::RasterOptions raster_options(const Settings& s) {
  otvec::RasterOptions o;
  o.mode = s.mode == "gradient" ? otvec::RasterMode::Gradient : otvec::RasterMode::Gray;
  otvec_cli::set_polarity_and_threshold(s.invert, s.no_invert, s.threshold, o);
  o.binary = s.binary;
  o.blur = s.blur;
  o.scharr = s.scharr;
  o.background_radius = s.flatten;
  o.max_points = s.max_points;
  o.stroke_widths = s.width_model != "none";
  o.contract = s.width_model == "auto";
  // Large pages: contraction piles each stroke's pixels onto its ridge; merging those within a
  // quarter pixel divides the engine's points by about 3.5 on the benchmark page (simplify
  // 10.4 -> 6.8 s, its cost 1087 -> 1080). Smaller inputs are left exact.
  o.merge_cell = s.merge_cell >= 0 ? s.merge_cell : 0.25;
  o.merge_min_points = s.merge_cell >= 0 ? 0 : 200000;
  o.seed = s.seed;
  if (!s.crop.empty()) o.crop = parse_crop(s.crop);
  o.scale = s.scale;
  o.max_pixels = s.max_pixels;
  o.max_memory = s.max_memory_mb > 0 ? static_cast<uint64_t>(std::min(s.max_memory_mb, 1.7e13) * 1048576.0) : 0;
  return o;
}

// The progress bar on stderr: stage names, then collapses done / to do, rate and ETA.
struct Progress {
  bool enabled = false;
  std::string name;
  Clock::time_point start;
  void stage(const std::string& what) const {
    if (enabled) say("\r\033[K" + name + ": " + what + "\n");
  }
  void bar(size_t done, size_t todo) const {
    if (!enabled || todo == 0) return;
    const double t = std::chrono::duration<double>(Clock::now() - start).count();
    const double rate = t > 0 ? done / t : 0;
    const double eta = rate > 0 ? (todo - std::min(done, todo)) / rate : 0;
    const int width = 30;
    const int fill = static_cast<int>(width * std::min(1.0, double(done) / todo));
    char line[256];
    std::snprintf(line, sizeof line, "\r\033[K%s: simplify [%s%s] %zu/%zu  %.0f/s  ETA %.0fs", name.c_str(),
                  std::string(fill, '#').c_str(), std::string(width - fill, ' ').c_str(), done, todo, rate, eta);
    say(line);
  }
};

// Writes all of `bytes` to standard output, checked (a closed pipe or a full disk is an error).
void write_stdout(const std::string& bytes) {
  std::cout.flush();
  size_t done = 0;
  while (done < bytes.size()) {
    const ssize_t n = ::write(1, bytes.data() + done, bytes.size() - done);
    if (n < 0 && errno == EINTR) continue;
    if (n <= 0) throw Failure{kOutput, std::string("cannot write to standard output: ") + std::strerror(n < 0 ? errno : EIO)};
    done += static_cast<size_t>(n);
  }
}

std::string with_level(const std::string& path, size_t level) {
  fs::path p(path);
  return (p.parent_path() / (p.stem().string() + "-" + std::to_string(level) + p.extension().string())).string();
}

struct Job {
  std::string input;
  std::vector<std::pair<std::string, otvec::Format>> outputs;  // "-" is stdout
};

nlohmann::ordered_json run_one(const Settings& s, const Job& job, bool show_bar) {
  const auto t0 = Clock::now();
  Progress progress;
  progress.enabled = show_bar;
  progress.name = job.input == "-" ? "stdin" : job.input;
  // 1. Input -> points.
  otvec::PointSet input;
  bool image = false;
  double threshold_used = 0, speck_fraction = 0;
  bool inverted = false;
  size_t ink_pixels = 0;
  otvec::InkMask mask;
  try {
    if (job.input == "-") {
      input = otvec::read_point_set(std::cin, "stdin", s.max_points, s.seed);
    } else if (is_point_set_name(job.input)) {
      input = otvec::read_point_set_file(job.input, s.max_points, s.seed);
    } else {
      progress.stage("reading image");
      otvec::RasterPoints rp = otvec::read_image_points(job.input, raster_options(s));
      input = std::move(rp.points);
      threshold_used = rp.threshold;
      inverted = rp.inverted;
      speck_fraction = rp.speck_fraction;
      ink_pixels = rp.kept_pixels;
      mask = std::move(rp.mask);
      image = true;
      for (const std::string& w : rp.warnings) say("otvec: warning: " + w + "\n");
    }
  } catch (const otvec::IoError& e) {
    throw Failure{kBadInput, e.what()};
  } catch (const otvec::InvalidInput& e) {
    throw Failure{kBadInput, e.what()};
  }
  const auto t1 = Clock::now();
  // The engine needs about kEngineBytesPerPoint per point (measured by otvec-bench at 10^6
  // points); refuse clearly rather than be killed.
  const double limit_mb = s.max_memory_mb > 0 ? s.max_memory_mb : otvec::default_memory_limit() / 1048576.0;
  const double need_mb = input.points.size() * kEngineBytesPerPoint / 1048576.0;
  if (need_mb > limit_mb)
    throw Failure{kBadInput, progress.name + ": " + std::to_string(input.points.size()) + " points need about " +
                                 std::to_string(static_cast<long>(need_mb)) + " MB, over the limit of " +
                                 std::to_string(static_cast<long>(limit_mb)) +
                                 " MB; use --max-points, --scale or a higher --max-memory"};

  // 2. Engine options, with the defaults of a tool that "just works".
  otvec::ReconstructOptions eo;
  eo.target_vertices = static_cast<size_t>(s.vertices);
  eo.levels = s.levels;
  eo.relocation_steps = s.relocation;
  eo.sample_size = s.sample;
  eo.init_points = s.init_points;
  eo.init_cell = s.init_cell;
  eo.seed = s.seed;
  eo.threads = s.threads;
  eo.keep_triangulation = s.debug_layer;
  double diag = 0;
  {
    double x0 = 1e300, y0 = 1e300, x1 = -1e300, y1 = -1e300;
    for (const auto& p : input.points) { x0 = std::min(x0, p.x); x1 = std::max(x1, p.x); y0 = std::min(y0, p.y); y1 = std::max(y1, p.y); }
    diag = std::hypot(x1 - x0, y1 - y0);
  }
  if (s.tolerance >= 0) eo.tolerance = s.tolerance;
  else if (s.vertices == 0) eo.tolerance = image ? image_tolerance(speck_fraction) : std::max(1e-300, 0.004 * diag);
  if (s.tangential_tolerance >= 0) eo.tangential_tolerance = s.tangential_tolerance;
  else if (s.vertices == 0) eo.tangential_tolerance = 3 * eo.tolerance;
  // Width: "auto" contracts the ink onto its centerline in the front end (the engine then sees
  // thin curves) and reports each edge's stroke width; "band" gives edges a band measure as wide
  // as their ink instead; "none" is the thesis's model on the raw pixels.
  if (s.width_model == "band") eo.width_model = otvec::WidthModel::Prior;
  if (s.max_width > 0) {
    eo.width_model = otvec::WidthModel::Free;
    eo.max_width = s.max_width;
  }
  eo.relevance = s.relevance >= 0 ? s.relevance : 0;
  // Specks chain into short, weak edges: drop groups of edges with no relevant edge.
  eo.component_relevance = s.component_relevance >= 0 ? s.component_relevance
                                                      : (image ? image_component_relevance(speck_fraction) : 0);
  if (show_bar) eo.progress = [&](size_t done, size_t todo) { progress.bar(done, todo); };
  progress.start = Clock::now();
  progress.stage(std::to_string(input.points.size()) + " points, reconstructing with " + s.engine);

  otvec::ReconstructResult res;
  try {
    res = s.engine == "cgal" ? otvec::reconstruct_with_cgal(input.points, eo) : otvec::reconstruct(input.points, eo);
  } catch (const otvec::InvalidInput& e) {
    throw Failure{kBadInput, progress.name + ": " + e.what()};
  }
  if (show_bar) say("\n");
  const auto t_tidy = Clock::now();
  // Structure at the scale of the strokes (images): ends that stop short of a stroke join it,
  // junctions closer than a stroke width become one, spurs shorter than one go.
  // For images, edges that cut across a curve of the ink are split at it.
  otvec::TidyStats tidied;
  const bool tidy = s.tidy == "on" || (s.tidy == "auto" && image);
  if (tidy) {
    otvec::TidyOptions to;
    to.min_width = image ? 1.0 : 0.0;
    std::span<const otvec::WeightedPoint> ink;
    if (image) ink = input.points;
    std::function<bool(double, double)> on_ink;
    std::function<double(double, double)> darkness;
    if (mask.width > 0) {
      on_ink = [&mask](double x, double y) { return mask.covers(x, y); };
      darkness = [&mask](double x, double y) { return mask.darkness(x, y); };
    }
    tidied = otvec::tidy_structure(res.result, to, ink, on_ink, darkness);
    for (auto& level : res.levels) otvec::tidy_structure(level, to, ink, on_ink, darkness);
  }
  const auto t2 = Clock::now();

  // 3. Exporters.
  otvec::ExportOptions xo;
  xo.auto_width = s.stroke_width == "auto";
  if (!xo.auto_width) {
    try {
      xo.stroke_width = std::stod(s.stroke_width);
    } catch (const std::exception&) {
      throw Failure{kUsage, "--stroke-width '" + s.stroke_width + "': expected a number or auto"};
    }
  }
  xo.color = s.color;
  xo.background = s.background;
  xo.dpi = s.dpi;
  xo.debug_layer = s.debug_layer;
  xo.draw_isolated = s.dots;
  xo.min_isolated_mass = s.min_dot_mass >= 0 ? s.min_dot_mass : 0;
  auto write_all = [&](const otvec::Reconstruction& r, size_t level) {
    otvec::ExportInput in{r, input, job.input};
    for (const auto& [path, format] : job.outputs) {
      try {
        if (path == "-") {
          write_stdout(otvec::result_bytes(format, in, xo));
        } else {
          otvec::write_result(level ? with_level(path, level) : path, format, in, xo);
        }
      } catch (const otvec::IoError& e) {
        throw Failure{kOutput, e.what()};
      } catch (const otvec::InvalidInput& e) {
        throw Failure{kUsage, e.what()};
      } catch (const std::runtime_error& e) {
        throw Failure{kOutput, (path == "-" ? std::string("standard output") : path) + ": " + e.what()};
      }
    }
  };
  progress.stage("writing");
  write_all(res.result, 0);
  for (size_t i = 0; i < res.levels.size(); ++i) write_all(res.levels[i], s.levels[i]);
  const auto t3 = Clock::now();

  auto secs = [](Clock::time_point a, Clock::time_point b) { return std::chrono::duration<double>(b - a).count(); };
  const otvec::Reconstruction& r = res.result;
  nlohmann::ordered_json j;
  j["input"] = job.input;
  j["points"] = input.points.size();
  if (image) j["ink_pixels"] = ink_pixels;  // before contracted points within a cell merged
  j["total_mass"] = input.total_mass();
  j["vertices"] = r.vertices.size();
  j["edges"] = r.edges.size();
  j["isolated_vertices"] = r.isolated.size();
  j["polylines"] = otvec::chain_polylines(r).size();
  j["cost"] = r.cost;
  j["normal_cost"] = r.normal_cost;
  j["tangential_cost"] = r.tangential_cost;
  j["complete"] = r.complete;
  if (image) j["speck_fraction"] = speck_fraction;
  if (image) j["inverted"] = inverted;  // light ink on a dark page
  j["seconds"] = {{"load", secs(t0, t1)},
                  {"triangulate", res.stats.seconds_triangulate},
                  {"simplify", res.stats.seconds_simplify},
                  {"exhaustive", res.stats.seconds_exhaustive},
                  {"extract", res.stats.seconds_extract},
                  {"reconstruct", secs(t1, t_tidy)},
                  {"tidy", secs(t_tidy, t2)},
                  {"export", secs(t2, t3)},
                  {"total", secs(t0, t3)}};
  j["engine"] = s.engine;
  j["collapses"] = res.stats.collapses;
  j["initial_vertices"] = res.stats.initial_vertices;
  j["exhaustive_from"] = res.stats.exhaustive_from;
  j["flips"] = res.stats.flips;
  j["relocations"] = res.stats.relocations;
  j["blocked_collapses"] = res.stats.blocked;
  j["tolerance_rejections"] = res.stats.tolerance_rejections;
  j["known_failures"] = res.stats.known_failures;
  j["simulations"] = res.stats.simulations;
  j["pruned_by_bounds"] = res.stats.pruned;
  if (tidy) j["tidy"] = {{"hooks", tidied.hooks}, {"snapped", tidied.snapped}, {"light", tidied.light}, {"bridged", tidied.bridged}, {"crossed", tidied.crossed}, {"merged", tidied.merged}, {"undoubled", tidied.undoubled}, {"strays", tidied.strays}, {"loops", tidied.loops}, {"rungs", tidied.rungs}, {"pruned", tidied.pruned}, {"forks", tidied.forks}, {"straightened", tidied.straightened}, {"unfolded", tidied.unfolded}, {"specks", tidied.specks}, {"rounded", tidied.rounded}, {"settled", tidied.settled}, {"curved", tidied.curved}};
  nlohmann::ordered_json levels = nlohmann::ordered_json::array();
  for (size_t i = 0; i < res.levels.size(); ++i)
    levels.push_back({{"level", s.levels[i]}, {"vertices", res.levels[i].vertices.size()},
                      {"edges", res.levels[i].edges.size()}, {"cost", res.levels[i].cost}});
  if (!res.levels.empty()) j["levels"] = levels;
  j["options"] = {{"vertices", eo.target_vertices}, {"tolerance", eo.tolerance}, {"sample", eo.sample_size},
                  {"relocation", eo.relocation_steps}, {"init_points", eo.init_points}, {"relevance", eo.relevance},
                  {"seed", eo.seed}, {"max_width", eo.max_width}, {"mode", s.mode}, {"threshold", s.threshold},
                  {"threshold_used", threshold_used}, {"max_points", s.max_points}, {"scale", s.scale}};
  if (s.verbose)
    say(progress.name + ": " + std::to_string(input.points.size()) + " points -> " + std::to_string(r.vertices.size()) +
        " vertices, " + std::to_string(r.edges.size()) + " edges, cost " + std::to_string(r.cost) + ", " +
        std::to_string(secs(t0, t3)) + " s" + (inverted ? " (read as light ink on a dark page; --no-invert if not)" : "") + "\n");
  return j;
}

// Every value checked before any work: a usage error is found in the arguments, not after
// the reconstruction (--color red), and no value is silently replaced by a default (NaN).
void check_values(const CLI::App& app, const Settings& s) {
  auto given = [&](const char* name) { return app.count(name) > 0; };
  auto at_least_0 = [&](const char* name, double v) {
    if (given(name) && !(v >= 0 && std::isfinite(v))) throw Failure{kUsage, std::string(name) + " must be a finite number >= 0"};
  };
  at_least_0("--tolerance", s.tolerance);
  at_least_0("--tangential-tolerance", s.tangential_tolerance);
  at_least_0("--merge-cell", s.merge_cell);
  at_least_0("--relevance", s.relevance);
  at_least_0("--component-relevance", s.component_relevance);
  at_least_0("--max-width", s.max_width);
  at_least_0("--min-dot-mass", s.min_dot_mass);
  at_least_0("--blur", s.blur);
  at_least_0("--flatten", s.flatten);
  if (given("--init-cell") && !(std::isfinite(s.init_cell) && (s.init_cell >= 0 || s.init_cell == -1)))
    throw Failure{kUsage, "--init-cell must be a finite number >= 0, or -1"};
  if (!(s.scale > 0 && s.scale <= 1)) throw Failure{kUsage, "--scale must be in (0, 1]"};
  if (!(s.dpi > 0 && std::isfinite(s.dpi))) throw Failure{kUsage, "--dpi must be a finite number > 0"};
  if (given("--max-memory") && !(s.max_memory_mb > 0 && std::isfinite(s.max_memory_mb)))
    throw Failure{kUsage, "--max-memory must be a number of MB > 0"};
  constexpr unsigned kMaxThreads = 256;
  if (s.threads > kMaxThreads) throw Failure{kUsage, "--threads must be at most " + std::to_string(kMaxThreads)};
  if (s.jobs < 0 || s.jobs > static_cast<int>(kMaxThreads))
    throw Failure{kUsage, "-j/--jobs must be between 0 and " + std::to_string(kMaxThreads)};
  if (s.stroke_width != "auto") {
    size_t used = 0;
    double w = -1;
    try {
      w = std::stod(s.stroke_width, &used);
    } catch (const std::exception&) {
    }
    if (used != s.stroke_width.size() || !(w > 0 && std::isfinite(w)))
      throw Failure{kUsage, "--stroke-width '" + printable(s.stroke_width, 40) + "': expected a number > 0 or auto"};
  }
  auto color = [](const char* name, const std::string& c) {
    if (c.size() != 7 || c[0] != '#' || c.find_first_not_of("0123456789abcdefABCDEF", 1) != std::string::npos)
      throw Failure{kUsage, std::string(name) + " '" + printable(c, 40) + "': expected #rrggbb"};
  };
  color("--color", s.color);
  if (!s.background.empty()) color("--background", s.background);
  if (!s.crop.empty()) parse_crop(s.crop);
  otvec::RasterOptions probe;
  set_polarity_and_threshold(false, false, s.threshold, probe);
}

void on_signal(int sig) {
  otvec::remove_partial_outputs();
  std::signal(sig, SIG_DFL);
  std::raise(sig);
}

} // namespace

int main(int argc, char** argv) {
  if (argc > 1 && std::string(argv[1]) == "compare") return compare_main(argc - 1, argv + 1);
  Settings s;
  CLI::App app{"otvec " OTVEC_VERSION ": vectorize line art and point sets by optimal-transport reconstruction.\n"
               "INPUT is an image (PNG, JPEG, TIFF, BMP, PGM/PPM, WebP) or a point set (.xy .xym .txt .csv:\n"
               "'x y [mass]' a line; '-' reads one from standard input).\n"
               "otvec compare IMAGE RESULT.svg... scores vector results against an image (otvec compare --help).",
               "otvec"};
  app.set_version_flag("--version", std::string("otvec ") + OTVEC_VERSION);
  app.add_option("INPUT", s.inputs, "images or point sets")->required();
  app.add_option("-o,--output", s.outputs, "output file (repeatable); format from the extension: .svg .pdf .ps .eps "
                                           ".png .txt .json .dxf; '-' writes SVG to stdout (default: INPUT stem .svg)");
  app.add_option("-f,--format", s.formats, "force the format (svg pdf ps eps png txt json dxf); with -O, the formats to write");
  app.add_option("-O,--output-dir", s.out_dir, "write DIR/<input stem>.<ext> for each input");

  auto* eng = "Engine";
  app.add_option("-n,--vertices", s.vertices, "target vertex count (default: stop by --tolerance)")->group(eng);
  app.add_option("--tolerance", s.tolerance, "max RMS normal transport distance per edge, input units (images: pixels); "
                                             "default 1 px for images (0.6 px on speckled pages), 0.4% of the diagonal for point sets")->group(eng);
  app.add_option("--tangential-tolerance", s.tangential_tolerance, "max RMS tangential transport distance per edge "
                                                                   "(default: 3x --tolerance when stopping by tolerance)")->group(eng);
  app.add_option("--levels", s.levels, "also write these vertex counts, e.g. 2000,500,100 (level in the file name)")
      ->delimiter(',')->group(eng);
  app.add_option("--relocation", s.relocation, "relocate vertices during the last N collapses")->capture_default_str()->group(eng);
  app.add_option("--sample", s.sample, "multiple-choice sample size (0: exhaustive queue)")->capture_default_str()->group(eng);
  app.add_option("--init-cell", s.init_cell, "build the first triangulation from one point per grid cell of side C (2C where a straight run crosses the cell), all points keeping their mass (default: 4x --tolerance when stopping by tolerance on more than 200,000 distinct points; -1: all points)")->group(eng);
  app.add_option("--init-points", s.init_points, "build the first triangulation from N random points, all keeping their mass (default: all points; with -n on a large input, 20 per vertex, at least 20,000)")->group(eng);
  app.add_option("--relevance", s.relevance, "drop edges whose relevance is below R (default 0: keep all)")->group(eng);
  app.add_option("--component-relevance", s.component_relevance, "drop connected groups of edges none of which "
                                                                 "reaches relevance R (specks chained by short edges; default for images 200 on speckled pages, else 50; 0 for point sets)")->group(eng);
  app.add_option("--seed", s.seed, "seed of every random choice")->capture_default_str()->group(eng);
  app.add_option("--engine", s.engine, "otvec, or cgal for CGAL's Optimal_transportation_reconstruction_2")
      ->check(CLI::IsMember({"otvec", "cgal"}))->capture_default_str()->group(eng);
  app.add_option("--width-model", s.width_model, "images: auto contracts each stroke onto its centerline; band gives "
                                                 "edges a measure as wide as their ink; none is the thesis's model")
      ->check(CLI::IsMember({"auto", "band", "none"}))->capture_default_str()->group(eng);
  app.add_option("--tidy", s.tidy, "join ends that stop short of a stroke or of each other and paths that touch, "
                                   "merge junctions closer than a stroke width, keep one of doubled strokes, prune shorter spurs and hooks: "
                                   "auto (images), on, off")
      ->check(CLI::IsMember({"auto", "on", "off"}))->capture_default_str()->group(eng);
  app.add_option("--max-width", s.max_width, "give edges a band measure of the optimal width up to W (point sets)")->group(eng);

  auto* fe = "Front end";
  app.add_option("--mode", s.mode, "gray: ink darkness; gradient: gradient magnitude (photos)")
      ->check(CLI::IsMember({"gray", "gradient"}))->capture_default_str()->group(fe);
  app.add_flag("--invert", s.invert, "light ink on a dark background (default: detected)")->group(fe);
  app.add_flag("--no-invert", s.no_invert, "dark ink on a light background (default: detected)")->group(fe)
      ->excludes("--invert");
  app.add_option("--threshold", s.threshold, "drop pixels whose mass is below T in [0, 1], otsu, or none")->capture_default_str()->group(fe);
  app.add_flag("--binary", s.binary, "kept pixels get mass 1")->group(fe);
  app.add_option("--blur", s.blur, "gradient mode: Gaussian blur sigma in pixels")->group(fe);
  app.add_flag("--scharr", s.scharr, "gradient mode: Scharr instead of Sobel")->group(fe);
  app.add_option("--flatten", s.flatten, "gray mode: measure ink against the page estimated over a radius of R pixels "
                                         "(uneven light, paper tone; 0: off)")->capture_default_str()->group(fe);
  app.add_option("--merge-cell", s.merge_cell, "merge the points contracted within one cell of side C pixels into one "
                                               "(default: 0.25 on images of more than 200,000 ink pixels; 0: off)")
      ->group(fe);
  app.add_option("--max-points", s.max_points, "keep a seeded random subset of at most N points")->group(fe);
  app.add_option("--crop", s.crop, "read only the rectangle X,Y,W,H of the image (which tone is ink is still detected on the whole image)")->group(fe);
  app.add_option("--scale", s.scale, "downscale the image by F in (0, 1]")->capture_default_str()->group(fe);
  app.add_option("--max-pixels", s.max_pixels, "refuse images with more pixels (decompression bombs)")->capture_default_str()->group(fe);
  app.add_option("--max-memory", s.max_memory_mb, "refuse inputs the engine would need more MB for "
                                                  "(images: about 16 bytes a pixel to read; the engine about 400 bytes a point; default: half the memory, "
                                                  "or of the cgroup's or ulimit's limit)")->group(fe);

  auto* ex = "Exporter";
  app.add_option("--stroke-width", s.stroke_width, "line width in input units, or auto (each line as wide as its ink)")
      ->capture_default_str()->group(ex);
  app.add_option("--color", s.color, "stroke color #rrggbb")->capture_default_str()->group(ex);
  app.add_option("--background", s.background, "page color #rrggbb (default: transparent)")->group(ex);
  app.add_option("--dpi", s.dpi, "input units per inch (1 px = 72/dpi pt)")->capture_default_str()->group(ex);
  app.add_flag("--debug-layer", s.debug_layer, "draw points, ghost edges, kept (green) and filtered (red) edges")->group(ex);
  app.add_flag("--dots", s.dots, "draw isolated vertices as dots (area proportional to mass)")->group(ex);
  app.add_option("--min-dot-mass", s.min_dot_mass, "with --dots, leave out lighter isolated vertices")->group(ex);

  app.add_option("--stats", s.stats, "write statistics as JSON to FILE ('-': stderr)");
  app.add_flag("-q,--quiet", s.quiet, "no progress");
  app.add_flag("-v,--verbose", s.verbose, "details on stderr");
  app.add_option("-j,--jobs", s.jobs, "process N inputs in parallel (default: the number of cores)");
  app.add_option("--threads", s.threads, "threads per input for the engine (default: the cores left to each job); the result does not depend on it");

  try {
    app.parse(argc, argv);
  } catch (const CLI::CallForHelp& e) {
    return app.exit(e);
  } catch (const CLI::CallForVersion& e) {
    return app.exit(e);
  } catch (const CLI::ParseError& e) {
    std::cerr << "otvec: " << printable(e.what(), 300) << "\n(see otvec --help)\n";
    return kUsage;
  }
  try {
    check_values(app, s);
  } catch (const Failure& f) {
    std::cerr << "otvec: " << f.message << "\n";
    return f.code;
  }
  std::signal(SIGINT, on_signal);
  std::signal(SIGTERM, on_signal);

  // Plan the jobs: which files each input writes.
  std::vector<Job> jobs;
  try {
    std::vector<otvec::Format> forced;
    for (const std::string& f : s.formats) {
      auto fmt = otvec::format_from_name(f);
      if (!fmt) throw Failure{kUsage, "-f '" + printable(f, 40) + "': unknown format (svg pdf ps eps png txt json dxf)"};
      forced.push_back(*fmt);
    }
    if (s.vertices < 0) throw Failure{kUsage, "-n/--vertices must be >= 0 (0: stop by --tolerance)"};
    if (s.inputs.size() > 1 && !s.outputs.empty())
      throw Failure{kUsage, "several inputs: use -O DIR (and -f FORMAT) instead of -o"};
    if (s.vertices == 0 && !s.levels.empty())
      for (size_t l : s.levels)
        if (l == 0) throw Failure{kUsage, "--levels: counts must be > 0"};
    if (!s.out_dir.empty()) {
      std::error_code ec;
      if (!fs::is_directory(s.out_dir, ec)) throw Failure{kOutput, "-O '" + s.out_dir + "': no such folder"};
    }
    for (const std::string& in : s.inputs) {
      Job job{in, {}};
      if (!s.out_dir.empty()) {
        if (forced.empty()) forced.push_back(otvec::Format::Svg);
        const std::string stem = in == "-" ? "stdin" : fs::path(in).stem().string();
        for (otvec::Format f : forced)
          job.outputs.push_back({(fs::path(s.out_dir) / (stem + "." + otvec::format_extension(f))).string(), f});
      } else if (!s.outputs.empty()) {
        for (const std::string& o : s.outputs) {
          if (o == "-") { job.outputs.push_back({o, forced.empty() ? otvec::Format::Svg : forced[0]}); continue; }
          std::optional<otvec::Format> f = forced.empty() ? otvec::format_from_path(o) : std::optional(forced[0]);
          if (!f) throw Failure{kUsage, "-o '" + o + "': unknown extension; use -f FORMAT"};
          job.outputs.push_back({o, *f});
        }
      } else {
        const otvec::Format f = forced.empty() ? otvec::Format::Svg : forced[0];
        const std::string base = in == "-" ? "stdin" : (fs::path(in).parent_path() / fs::path(in).stem()).string();
        job.outputs.push_back({base + "." + otvec::format_extension(f), f});
      }
      // Writing the result over the input (otvec img.png -f png) would lose the input.
      for (const auto& [path, format] : job.outputs) {
        std::error_code ec;
        if (path != "-" && in != "-" && fs::equivalent(in, path, ec))
          throw Failure{kUsage, "the output '" + path + "' is the input '" + in + "': name another with -o or -O"};
      }
      jobs.push_back(job);
    }
  } catch (const Failure& f) {
    std::cerr << "otvec: " << f.message << "\n";
    return f.code;
  }

  const unsigned cores = std::max(1u, std::thread::hardware_concurrency());
  const size_t workers = std::min(jobs.size(), static_cast<size_t>(s.jobs > 0 ? s.jobs : static_cast<int>(cores)));
  if (s.threads == 0) s.threads = std::max<unsigned>(1, cores / static_cast<unsigned>(std::max<size_t>(1, workers)));
  const bool tty = isatty(2) && !s.quiet;
  std::vector<nlohmann::ordered_json> stats(jobs.size());
  std::vector<int> codes(jobs.size(), kOk);
  std::atomic<size_t> next{0};
  auto worker = [&]() {
    for (size_t i; (i = next++) < jobs.size();) {
      try {
        stats[i] = run_one(s, jobs[i], tty && workers == 1);
      } catch (const Failure& f) {
        codes[i] = f.code;
        say("otvec: " + printable(f.message) + "\n");
      } catch (const std::bad_alloc&) {
        codes[i] = kBadInput;
        say("otvec: " + printable(jobs[i].input) + ": out of memory (try --max-points, --scale or a smaller input)\n");
      } catch (const std::exception& e) {
        codes[i] = kBadInput;
        say("otvec: " + printable(jobs[i].input + ": " + e.what()) + "\n");
      }
    }
  };
  std::vector<std::thread> pool;
  for (size_t w = 1; w < workers; ++w) pool.emplace_back(worker);
  worker();
  for (auto& t : pool) t.join();

  int code = kOk;
  for (int c : codes) code = std::max(code, c);
  if (!s.stats.empty()) {
    nlohmann::ordered_json out;
    if (jobs.size() == 1) out = stats[0];
    else for (auto& j : stats) out.push_back(j);
    const std::string text = out.dump(2) + "\n";
    if (s.stats == "-") {
      std::cerr << text;
    } else {
      try {
        otvec::write_file_atomically(s.stats, text);
      } catch (const otvec::IoError& e) {
        std::cerr << "otvec: " << e.what() << "\n";
        return kOutput;
      }
    }
  }
  return code;
}
