// otvec-bench: otvec's engine against CGAL's Optimal_transportation_reconstruction_2, side by
// side in one run, on inputs it generates itself (seeded). Each run is a child process, so that
// its peak memory can be measured on its own; otvec and CGAL alternate, medians are reported.
//
//   otvec-bench [--sizes 440,800,...] [--shapes star,skyline,cross,drawing] [--reps 3]
//               [--target 200] [--sample 15] [--cgal-max-points 20000] [--cgal-max-seconds 120]
//               [--exhaustive] [--page] [--json FILE]
#include "otvec/vectorize.h"
#include "otvec/cgal_baseline.h"
#include "otvec/raster.h"
#include "otvec/reconstruct.h"
#include "otvec/tidy.h"
#include "otvec/export.h"

#include <CGAL/Delaunay_triangulation_2.h>
#include <CGAL/Exact_predicates_inexact_constructions_kernel.h>
#include <CLI/CLI.hpp>
#include <nlohmann/json.hpp>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

#include <sys/resource.h>
#include <sys/utsname.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <map>
#include <random>
#include <string>
#include <thread>
#include <vector>

namespace {

using Clock = std::chrono::steady_clock;
using otvec::WeightedPoint;

double seconds_since(Clock::time_point t0) { return std::chrono::duration<double>(Clock::now() - t0).count(); }

// --- Inputs ---------------------------------------------------------------------------------

std::vector<WeightedPoint> on_polyline(const std::vector<std::pair<double, double>>& c, bool closed, size_t n,
                                       double noise, std::mt19937_64& rng) {
  std::vector<double> len;
  double total = 0;
  const size_t ns = closed ? c.size() : c.size() - 1;
  for (size_t i = 0; i < ns; ++i) {
    const auto a = c[i], b = c[(i + 1) % c.size()];
    len.push_back(std::hypot(b.first - a.first, b.second - a.second));
    total += len.back();
  }
  std::uniform_real_distribution<double> u(0, total);
  std::normal_distribution<double> g(0, noise);
  std::vector<WeightedPoint> out;
  out.reserve(n);
  for (size_t k = 0; k < n; ++k) {
    double s = u(rng);
    size_t i = 0;
    while (i + 1 < ns && s > len[i]) s -= len[i++];
    const auto a = c[i], b = c[(i + 1) % c.size()];
    const double t = s / len[i];
    out.push_back({a.first + t * (b.first - a.first) + g(rng), a.second + t * (b.second - a.second) + g(rng), 1.0, 0});
  }
  return out;
}

// A noisy five-point star outline in a 100 x 100 box.
std::vector<WeightedPoint> star(size_t n, std::mt19937_64& rng) {
  std::vector<std::pair<double, double>> c;
  for (int i = 0; i < 10; ++i) {
    const double a = M_PI / 2 + i * M_PI / 5, r = i % 2 ? 20 : 50;
    c.push_back({50 + r * std::cos(a), 50 + r * std::sin(a)});
  }
  return on_polyline(c, true, n, 0.5, rng);
}

// A noisy skyline with 10% uniform outliers.
std::vector<WeightedPoint> skyline(size_t n, std::mt19937_64& rng) {
  std::vector<std::pair<double, double>> c = {{0, 0},   {0, 40},  {15, 40}, {15, 60}, {35, 60}, {35, 25},
                                              {55, 25}, {55, 80}, {70, 80}, {70, 45}, {100, 45}, {100, 0}};
  std::vector<WeightedPoint> pts = on_polyline(c, false, n - n / 10, 0.4, rng);
  std::uniform_real_distribution<double> ux(-5, 105), uy(-5, 85);
  for (size_t i = 0; i < n / 10; ++i) pts.push_back({ux(rng), uy(rng), 1.0, 0});
  return pts;
}

// Two pairs of crossing noisy lines.
std::vector<WeightedPoint> cross(size_t n, std::mt19937_64& rng) {
  std::vector<WeightedPoint> pts;
  const std::vector<std::vector<std::pair<double, double>>> lines = {
      {{0, 0}, {100, 100}}, {{0, 100}, {100, 0}}, {{0, 50}, {100, 55}}, {{45, 0}, {50, 100}}};
  for (const auto& l : lines) {
    auto p = on_polyline(l, false, n / lines.size(), 0.4, rng);
    pts.insert(pts.end(), p.begin(), p.end());
  }
  return pts;
}

// A line-art page: random polylines 3 px wide, drawn with OpenCV, sized so that the ink is about
// n pixels.
cv::Mat drawing_image(size_t n, std::mt19937_64& rng) {
  const int w = std::max(64, static_cast<int>(std::sqrt(static_cast<double>(n) * 40)));
  const int h = w * 3 / 4;
  cv::Mat img(h, w, CV_8UC1, cv::Scalar(255));
  std::uniform_int_distribution<int> ux(0, w - 1), uy(0, h - 1);
  size_t ink = 0;
  while (ink < n) {
    std::vector<cv::Point> pl;
    for (int k = 0; k < 4; ++k) pl.push_back({ux(rng), uy(rng)});
    cv::polylines(img, std::vector<std::vector<cv::Point>>{pl}, false, cv::Scalar(0), 3, cv::LINE_AA);
    ink = static_cast<size_t>(cv::countNonZero(img < 128));
  }
  return img;
}

otvec::RasterOptions raster_defaults() {
  otvec::RasterOptions ro;
  ro.threshold_kind = otvec::ThresholdKind::Otsu;
  ro.stroke_widths = ro.contract = true;
  return ro;
}

std::vector<WeightedPoint> drawing(size_t n, std::mt19937_64& rng) {
  std::vector<uint8_t> png;
  cv::imencode(".png", drawing_image(n, rng), png);
  return otvec::decode_image_points(png, "drawing", raster_defaults()).points.points;
}

std::vector<WeightedPoint> make_input(const std::string& shape, size_t n, uint64_t seed) {
  std::mt19937_64 rng(seed);
  if (shape == "star") return star(n, rng);
  if (shape == "skyline") return skyline(n, rng);
  if (shape == "cross") return cross(n, rng);
  return drawing(n, rng);
}

// --- Runs -------------------------------------------------------------------------------------

struct Run {
  bool ok = false;
  double seconds = 0;
  double cost = 0;
  size_t edges = 0;
  size_t vertices = 0;
  double peak_mb = 0;  // peak resident memory added by the run
};

long rss_kb() {
  std::ifstream in("/proc/self/statm");
  long pages = 0, resident = 0;
  in >> pages >> resident;
  return resident * (sysconf(_SC_PAGESIZE) / 1024);
}

// The peak resident memory since the process began or its peak was last reset (VmHWM).
long peak_rss_kb() {
  std::ifstream in("/proc/self/status");
  std::string line;
  while (std::getline(in, line))
    if (line.rfind("VmHWM:", 0) == 0) return std::atol(line.c_str() + 6);
  rusage ru{};
  getrusage(RUSAGE_SELF, &ru);
  return ru.ru_maxrss;
}

// Runs one reconstruction in a child process (killed after `timeout` seconds).
Run run_child(const std::vector<WeightedPoint>& pts, const otvec::ReconstructOptions& o, bool cgal, double timeout) {
  int fd[2];
  if (pipe(fd) != 0) return {};
  const pid_t pid = fork();
  if (pid == 0) {
    close(fd[0]);
    // The child's peak starts as the parent's (Linux copies the high-water mark at fork): reset
    // it to the memory resident now, so that the peak is this run's own.
    if (std::ofstream clear("/proc/self/clear_refs"); clear) clear << "5";
    const long base = rss_kb();
    Run r;
    const auto t0 = Clock::now();
    const otvec::ReconstructResult res = cgal ? otvec::reconstruct_with_cgal(pts, o) : otvec::reconstruct(pts, o);
    r.seconds = seconds_since(t0);
    r.cost = res.result.cost;
    r.edges = res.result.edges.size();
    r.vertices = res.result.vertices.size();
    r.peak_mb = std::max(0L, peak_rss_kb() - base) / 1024.0;
    r.ok = true;
    if (write(fd[1], &r, sizeof r) != sizeof r) _exit(1);
    _exit(0);
  }
  close(fd[1]);
  Run r;
  const auto t0 = Clock::now();
  int status = 0;
  for (;;) {
    const pid_t w = waitpid(pid, &status, WNOHANG);
    if (w == pid) break;
    if (seconds_since(t0) > timeout) {
      kill(pid, SIGKILL);
      waitpid(pid, &status, 0);
      close(fd[0]);
      return {};
    }
    std::this_thread::sleep_for(std::chrono::milliseconds(5));
  }
  if (read(fd[0], &r, sizeof r) != sizeof r) r = {};
  close(fd[0]);
  return r;
}

// What a run of the page gives.
struct PageRun {
  bool ok = false;
  double seconds = 0, curve_seconds = 0;  // the whole run, and its curve stage
  double peak_mb = 0;                     // the run's own peak resident memory (above what it inherits)
  size_t kept = 0, points = 0, edges = 0;
};

// `otvec page.png -o page.svg`: the library's pipeline with its defaults, from the PNG file to
// the SVG file (with `curves`: `--curves on`).
PageRun run_page(const std::string& png, const std::string& svg, bool curves) {
  PageRun out;
  const auto t0 = Clock::now();
  otvec::VectorizeOptions o;
  o.curves = curves;
  const otvec::VectorizeResult v = otvec::vectorize_file(png, o);
  otvec::ExportOptions xo;
  xo.auto_width = true;  // the command line's --stroke-width auto
  otvec::write_result(svg, otvec::Format::Svg, {v.reconstruction.result, v.input, png}, xo);
  out.seconds = seconds_since(t0);
  out.curve_seconds = v.seconds_curves;
  out.kept = v.ink_pixels;
  out.points = v.input.points.size();
  out.edges = v.reconstruction.result.edges.size();
  out.ok = true;
  return out;
}

// run_page in a child process: its memory is new to it, as for the command line (in one process
// a second run reuses the first one's and takes about a tenth less).
PageRun run_page_child(const std::string& png, const std::string& svg, bool curves = false) {
  int fd[2];
  if (pipe(fd) != 0) return {};
  const pid_t pid = fork();
  if (pid == 0) {
    close(fd[0]);
    if (std::ofstream clear("/proc/self/clear_refs"); clear) clear << "5";  // the peak: this run's, as in run_child
    const long base = rss_kb();
    PageRun r = run_page(png, svg, curves);
    r.peak_mb = std::max(0L, peak_rss_kb() - base) / 1024.0;
    if (write(fd[1], &r, sizeof r) != sizeof r) _exit(1);
    _exit(0);
  }
  close(fd[1]);
  PageRun r;
  int status = 0;
  waitpid(pid, &status, 0);
  if (read(fd[0], &r, sizeof r) != sizeof r) r = {};
  close(fd[0]);
  return r;
}

// potrace (if on the PATH) on the same page, PBM to SVG at its defaults: the fastest of `reps`
// runs, each its own process; NAN when it is not installed or fails.
double potrace_seconds(const std::string& pbm, const std::string& svg, int reps) {
  double best = NAN;
  for (int r = 0; r < std::max(1, reps); ++r) {
    const auto t0 = Clock::now();
    const pid_t pid = fork();
    if (pid == 0) {
      execlp("potrace", "potrace", "-s", "-o", svg.c_str(), pbm.c_str(), static_cast<char*>(nullptr));
      _exit(127);
    }
    int status = 0;
    if (pid < 0 || waitpid(pid, &status, 0) != pid || !WIFEXITED(status) || WEXITSTATUS(status) != 0) return NAN;
    const double t = seconds_since(t0);
    best = std::isnan(best) ? t : std::min(best, t);
  }
  return best;
}

double delaunay_seconds(const std::vector<WeightedPoint>& pts) {
  using K = CGAL::Exact_predicates_inexact_constructions_kernel;
  std::vector<K::Point_2> p;
  p.reserve(pts.size());
  for (const WeightedPoint& q : pts) p.push_back({q.x, q.y});
  const auto t0 = Clock::now();
  CGAL::Delaunay_triangulation_2<K> dt;
  dt.insert(p.begin(), p.end());
  return seconds_since(t0);
}

// The fastest of three: the floor as the page line measures it.
double fastest_delaunay_seconds(const std::vector<WeightedPoint>& pts) {
  double best = delaunay_seconds(pts);
  for (int k = 0; k < 2; ++k) best = std::min(best, delaunay_seconds(pts));
  return best;
}

double median(std::vector<double> v) {
  if (v.empty()) return NAN;
  std::sort(v.begin(), v.end());
  return v.size() % 2 ? v[v.size() / 2] : 0.5 * (v[v.size() / 2 - 1] + v[v.size() / 2]);
}

std::string machine() {
  utsname u{};
  uname(&u);
  std::string cpu = "unknown cpu";
  std::ifstream in("/proc/cpuinfo");
  for (std::string line; std::getline(in, line);)
    if (line.rfind("model name", 0) == 0) {
      cpu = line.substr(line.find(':') + 2);
      break;
    }
  return cpu + ", " + std::to_string(std::thread::hardware_concurrency()) + " cores, " + u.sysname + " " + u.release;
}

} // namespace

int main(int argc, char** argv) {
  CLI::App app{"otvec-bench: otvec's engine against CGAL's package, side by side"};
  std::vector<size_t> sizes = {440, 800, 1200, 3000, 5000, 8000, 20000, 50000, 200000, 1000000};
  std::vector<std::string> shapes = {"star", "skyline", "cross", "drawing"};
  int reps = 3;
  size_t target = 200, sample = 15, cgal_max_points = 20000;
  double cgal_max_seconds = 120, otvec_max_seconds = 600;
  bool exhaustive = false, page = false, all_points = false;
  std::string json_path;
  uint64_t seed = 1;
  app.add_option("--sizes", sizes, "input sizes (points)")->delimiter(',');
  app.add_option("--shapes", shapes, "star, skyline, cross, drawing")->delimiter(',');
  app.add_option("--reps", reps, "repetitions per run (medians reported)");
  app.add_option("--target", target, "target vertex count");
  app.add_option("--sample", sample, "multiple-choice sample size for both engines");
  app.add_flag("--exhaustive", exhaustive, "exhaustive queues (sample size 0) for both engines");
  app.add_option("--cgal-max-points", cgal_max_points, "skip CGAL above this many points");
  app.add_option("--cgal-max-seconds", cgal_max_seconds, "give up a CGAL run after this long");
  app.add_option("--otvec-max-seconds", otvec_max_seconds, "give up an otvec run after this long");
  app.add_flag("--all-points", all_points, "otvec builds its first triangulation from all points (no automatic subset, Sec. 3.6.1)");
  app.add_flag("--page", page, "also time a 4000 x 3000 line-art page end to end (PNG to SVG), beside potrace and the Delaunay of its points and of its ink pixels");
  app.add_option("--json", json_path, "also write the rows as JSON");
  app.add_option("--seed", seed, "seed of the generated inputs");
  CLI11_PARSE(app, argc, argv);
  if (exhaustive) sample = 0;

  std::printf("otvec-bench on %s\n", machine().c_str());
  std::printf("target %zu vertices, sample %zu (%s), medians of %d\n\n", target, sample,
              sample ? "multiple choice" : "exhaustive", reps);
  std::printf("%-8s %8s %6s %9s %9s %8s %10s %11s %7s %6s %8s %8s %7s\n", "shape", "points", "target", "otvec_s",
              "cgal_s", "speedup", "otvec_cost", "cgal_cost", "cost_r", "edges", "otvec_MB", "cgal_MB", "xDelny");
  nlohmann::ordered_json rows = nlohmann::ordered_json::array();
  std::map<std::string, std::vector<std::pair<double, double>>> growth;  // shape -> (log n, log s), n >= 20000
  for (const std::string& shape : shapes) {
    for (size_t n : sizes) {
      const std::vector<WeightedPoint> pts = make_input(shape, n, seed);
      otvec::ReconstructOptions o;
      o.target_vertices = target;
      o.sample_size = sample;
      o.seed = seed;
      if (all_points) o.init_per_vertex = 0;
      const bool with_cgal = pts.size() <= cgal_max_points;
      std::vector<double> ts, tc, cs, cc, ms, mc;
      size_t edges = 0, cgal_vertices = 0;
      for (int r = 0; r < reps; ++r) {
        const Run a = run_child(pts, o, false, otvec_max_seconds);
        if (a.ok) { ts.push_back(a.seconds); cs.push_back(a.cost); ms.push_back(a.peak_mb); edges = a.edges; }
        if (with_cgal) {
          const Run b = run_child(pts, o, true, cgal_max_seconds);
          if (b.ok) { tc.push_back(b.seconds); cc.push_back(b.cost); mc.push_back(b.peak_mb); cgal_vertices = b.vertices; }
        }
      }
      const double dt = delaunay_seconds(pts);
      const double t_ours = median(ts), t_cgal = median(tc);
      const double c_ours = median(cs), c_cgal = median(cc);
      auto num = [](double v, const char* fmt) {
        if (!std::isfinite(v)) return std::string("-");
        char b[32];
        std::snprintf(b, sizeof b, fmt, v);
        return std::string(b);
      };
      // CGAL's package can stall above its target on degenerate (grid-like) points: its cost is
      // then that of a finer result, marked with '*'.
      const bool stalled = !tc.empty() && cgal_vertices > target;
      std::printf("%-8s %8zu %6zu %9s %9s %8s %10s %10s%1s %7s %6zu %8s %8s %7s\n", shape.c_str(), pts.size(), target,
                  num(t_ours, "%.3f").c_str(), num(t_cgal, "%.3f").c_str(), num(t_cgal / t_ours, "%.1fx").c_str(),
                  num(c_ours, "%.4g").c_str(), num(c_cgal, "%.4g").c_str(), stalled ? "*" : "",
                  num(c_ours / c_cgal, "%.3f").c_str(), edges,
                  num(median(ms), "%.1f").c_str(), num(median(mc), "%.1f").c_str(), num(t_ours / dt, "%.1f").c_str());
      std::fflush(stdout);
      rows.push_back({{"shape", shape}, {"points", pts.size()}, {"target", target}, {"sample", sample},
                      {"otvec_seconds", t_ours}, {"cgal_seconds", with_cgal ? t_cgal : NAN},
                      {"speedup", t_cgal / t_ours}, {"otvec_cost", c_ours}, {"cgal_cost", c_cgal},
                      {"cost_ratio", c_ours / c_cgal}, {"cgal_vertices", cgal_vertices}, {"edges", edges}, {"otvec_peak_mb", median(ms)},
                      {"cgal_peak_mb", median(mc)}, {"delaunay_seconds", dt}, {"otvec_over_delaunay", t_ours / dt},
                      {"otvec_bytes_per_point", median(ms) * 1048576.0 / pts.size()}});
      if (pts.size() >= 20000 && std::isfinite(t_ours)) growth[shape].push_back({std::log(double(pts.size())), std::log(t_ours)});
    }
  }
  for (const auto& [shape, pts] : growth) {
    if (pts.size() < 2) continue;
    // Least-squares slope of log time against log n over n >= 20,000.
    double sx = 0, sy = 0, sxx = 0, sxy = 0;
    for (auto [x, y] : pts) { sx += x; sy += y; sxx += x * x; sxy += x * y; }
    const double k = pts.size();
    const double slope = (k * sxy - sx * sy) / (k * sxx - sx * sx);
    std::printf("%s: fitted growth exponent of otvec's time for n >= 20,000: %.2f (n log n over 2e4..1e6 fits about 1.1)\n",
                shape.c_str(), slope);
  }
  if (page) {
    // End to end: a 4000 x 3000 line-art page, PNG file to SVG file.
    std::mt19937_64 rng(seed);
    cv::Mat img(3000, 4000, CV_8UC1, cv::Scalar(255));
    std::uniform_int_distribution<int> ux(0, 3999), uy(0, 2999);
    for (int k = 0; k < 40; ++k) {
      std::vector<cv::Point> pl;
      for (int j = 0; j < 4; ++j) pl.push_back({ux(rng), uy(rng)});
      cv::polylines(img, std::vector<std::vector<cv::Point>>{pl}, false, cv::Scalar(0), 3, cv::LINE_AA);
    }
    const std::string dir = std::filesystem::temp_directory_path().string();
    const std::string png = dir + "/otvec-bench-page.png", svg = dir + "/otvec-bench-page.svg";
    cv::imwrite(png, img);
    // `reps` runs, each in a process of its own (the machine's speed drifts): the median, and
    // the fastest and the slowest.
    std::vector<double> times;
    PageRun last;
    for (int r = 0; r < std::max(1, reps); ++r) {
      last = run_page_child(png, svg);
      if (!last.ok) {
        std::fprintf(stderr, "otvec-bench: the page run failed\n");
        std::filesystem::remove(png);
        std::filesystem::remove(svg);
        return 1;
      }
      times.push_back(last.seconds);
    }
    // The floors as the rows measure them: in this process, on memory new to it, as otvec's runs
    // get theirs (after a page run here it would find that run's page faults paid); the fastest
    // of three. Of the points the engine gets, and of every ink pixel (any method that looks at
    // each of them).
    const std::vector<WeightedPoint> page_points = otvec::read_image_points(png, otvec::default_raster_options()).points.points;
    const double dt = fastest_delaunay_seconds(page_points);
    otvec::RasterOptions pixels_only = otvec::default_raster_options();
    pixels_only.contract = pixels_only.stroke_widths = false;
    pixels_only.merge_cell = 0;
    const std::vector<WeightedPoint> ink_pixels = otvec::read_image_points(png, pixels_only).points.points;
    const double dp = fastest_delaunay_seconds(ink_pixels);
    // potrace on the same ink (the PNG's dark half as a bitmap).
    const std::string pbm = dir + "/otvec-bench-page.pbm", psvg = dir + "/otvec-bench-page-potrace.svg";
    cv::imwrite(pbm, img >= 128);
    const double tp = potrace_seconds(pbm, psvg, 3);
    std::filesystem::remove(pbm);
    std::filesystem::remove(psvg);
    const double total = median(times);
    std::printf("\npage 4000 x 3000, %zu ink pixels, %zu points after merging: PNG to SVG in %.2f s (median of %zu runs, "
                "%.2f-%.2f), %.0f MB; %zu edges\n", last.kept, last.points, total,
                times.size(), *std::min_element(times.begin(), times.end()), *std::max_element(times.begin(), times.end()),
                last.peak_mb, last.edges);
    std::printf("  Delaunay of its points %.2f s (ratio %.1f), of its ink pixels %.2f s (ratio %.1f)", dt, total / dt, dp,
                total / dp);
    if (std::isnan(tp)) std::printf("; potrace not found\n");
    else std::printf("; potrace (PBM to SVG) %.3f s (ratio %.1f)\n", tp, total / tp);
    // The curve stage's share of a run with --curves on.
    const PageRun curved = run_page_child(png, svg, true);
    if (curved.ok)
      std::printf("with --curves on: %.2f s, of which the curve stage %.3f s (%.1f%%)\n", curved.seconds,
                  curved.curve_seconds, 100 * curved.curve_seconds / curved.seconds);
    std::filesystem::remove(png);
    std::filesystem::remove(svg);
  }
  if (!json_path.empty()) {
    std::ofstream out(json_path);
    out << rows.dump(1) << '\n';
  }
  return 0;
}
