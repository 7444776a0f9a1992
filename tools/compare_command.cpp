// `otvec compare IMAGE [RESULT.svg ...]`: measures vector results, whoever made them, against
// the image they trace: raster fidelity of the rendered ink, simplicity of the file, and the
// transport cost of the image's points onto the drawn lines. Can run otvec and potrace itself.
#include "compare_command.h"

#include "help_text.h"

#include "cli_common.h"

#include "otvec/atomic_file.h"
#include "otvec/drawing_cost.h"
#include "otvec/errors.h"
#include "otvec/ink_compare.h"
#include "otvec/raster.h"
#include "otvec/svg_read.h"

#include <CLI/CLI.hpp>
#include <nlohmann/json.hpp>
#include <cairo.h>
#include <opencv2/imgproc.hpp>

#include <dirent.h>
#include <spawn.h>
#include <sys/wait.h>
#include <unistd.h>

#include <array>
#include <chrono>
#include <csignal>
#include <cstring>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <iomanip>
#include <iostream>
#include <map>
#include <numeric>
#include <optional>
#include <sstream>

extern char** environ;

namespace fs = std::filesystem;

namespace {

using namespace otvec_cli;

struct Options {
  std::string image;
  std::vector<std::string> results;
  double radius = 2;
  std::vector<std::string> run{"otvec"};
  std::vector<std::string> times;
  std::string json;
  std::string overlay;
  std::string keep;
  std::string otvec_args;
  // front end, as for vectorizing
  std::string mode = "gray";
  bool invert = false;
  bool no_invert = false;
  std::string threshold = "otsu";
  double flatten = 30;
  double blur = 0;
};

struct Row {
  std::string name;     // what the table calls it
  std::string file;     // the SVG
  std::optional<double> seconds;
  otvec::InkScores ink;
  otvec::SvgDrawing drawing;
  otvec::DrawingCost cost;
  otvec::InkMask rendered;
};

otvec::RasterOptions front_end(const Options& o) {
  otvec::RasterOptions r;
  r.mode = o.mode == "gradient" ? otvec::RasterMode::Gradient : otvec::RasterMode::Gray;
  otvec_cli::set_polarity_and_threshold(o.invert, o.no_invert, o.threshold, r);
  r.blur = o.blur;
  r.background_radius = o.flatten;
  return r;
}

// A program on PATH, if there is one.
std::optional<std::string> find_program(const std::string& name) {
  const char* path = std::getenv("PATH");
  if (!path) return std::nullopt;
  std::stringstream dirs(path);
  for (std::string dir; std::getline(dirs, dir, ':');) {
    if (dir.empty()) continue;
    const fs::path p = fs::path(dir) / name;
    if (access(p.c_str(), X_OK) == 0 && !fs::is_directory(p)) return p.string();
  }
  return std::nullopt;
}

// Runs a program to completion; its exit status (127 when it could not start).
int run_program(const std::vector<std::string>& args) {
  std::vector<char*> argv;
  for (const auto& a : args) argv.push_back(const_cast<char*>(a.c_str()));
  argv.push_back(nullptr);
  pid_t pid = 0;
  if (posix_spawn(&pid, argv[0], nullptr, nullptr, argv.data(), environ) != 0) return 127;
  int status = 0;
  if (waitpid(pid, &status, 0) < 0) return 127;
  return WIFEXITED(status) ? WEXITSTATUS(status) : WIFSIGNALED(status) ? 128 + WTERMSIG(status) : 128;
}

// How a run ended, for a message: "exit 3" or "killed by signal 11 (Segmentation fault)".
std::string ending(int status) {
  if (status > 128 && status < 128 + 65)
    return "killed by signal " + std::to_string(status - 128) + " (" + strsignal(status - 128) + ")";
  return "exit " + std::to_string(status);
}

// The scratch folder of --run, removed on every way out: a return, an exception, Ctrl-C.
std::array<char, 4096> g_scratch{};
void on_signal(int sig) {
  if (g_scratch[0]) {
    // (async-signal-safe: the folder holds only files, each removed by name by the walk below)
    if (DIR* d = opendir(g_scratch.data())) {
      const int fd = dirfd(d);
      while (dirent* e = readdir(d))
        if (e->d_name[0] != '.' || (e->d_name[1] && (e->d_name[1] != '.' || e->d_name[2]))) unlinkat(fd, e->d_name, 0);
      closedir(d);
    }
    rmdir(g_scratch.data());
  }
  otvec::remove_partial_outputs();
  std::signal(sig, SIG_DFL);
  std::raise(sig);
}
struct Scratch {
  fs::path path;
  ~Scratch() {
    if (path.empty()) return;
    g_scratch[0] = 0;
    std::error_code ec;
    fs::remove_all(path, ec);
  }
};

std::vector<std::string> split_words(const std::string& s) {
  std::vector<std::string> out;
  std::istringstream in(s);
  for (std::string w; in >> w;) out.push_back(w);
  return out;
}

std::string self_path(const char* argv0) {
  std::error_code ec;
  const fs::path p = fs::read_symlink("/proc/self/exe", ec);
  return ec ? std::string(argv0) : p.string();
}

// Writes through an exclusive temporary file renamed into place: no partial file on failure,
// and no file but `path` touched.
void write_file(const std::string& path, const std::string& bytes) {
  try {
    otvec::write_file_atomically(path, bytes);
  } catch (const otvec::IoError& e) {
    throw Failure{kOutput, e.what()};
  }
}

cairo_status_t append(void* closure, const unsigned char* data, unsigned int length) {
  static_cast<std::string*>(closure)->append(reinterpret_cast<const char*>(data), length);
  return CAIRO_STATUS_SUCCESS;
}

std::string fixed(double v, int digits) {
  if (!std::isfinite(v)) return "inf";
  std::ostringstream s;
  s << std::fixed << std::setprecision(digits) << v;
  return s.str();
}

nlohmann::ordered_json finite_or_null(double v) { return std::isfinite(v) ? nlohmann::ordered_json(v) : nullptr; }

void print_table(const std::vector<Row>& rows, double radius, double total_mass, std::ostream& out) {
  const std::vector<std::string> head{"result", "F@" + fixed(radius, 0) + "px", "precision", "recall", "IoU", "chamfer",
                                      "p95", "hausdorff", "paths", "nodes", "controls", "KB", "W2 cost", "RMS px", "seconds"};
  std::vector<std::vector<std::string>> cells{head};
  for (const Row& r : rows) {
    cells.push_back({r.name, fixed(r.ink.f, 3), fixed(r.ink.precision, 3), fixed(r.ink.recall, 3), fixed(r.ink.iou, 3),
                     fixed(r.ink.chamfer, 2), fixed(r.ink.chamfer_p95, 2), fixed(r.ink.hausdorff, 1),
                     std::to_string(r.drawing.paths), std::to_string(r.drawing.nodes), std::to_string(r.drawing.controls),
                     fixed(r.drawing.bytes / 1024.0, 1), fixed(r.cost.cost, 2),
                     fixed(r.cost.cost / std::sqrt(total_mass), 2), r.seconds ? fixed(*r.seconds, 3) : "-"});
  }
  std::vector<size_t> w(head.size(), 0);
  for (const auto& row : cells)
    for (size_t i = 0; i < row.size(); ++i) w[i] = std::max(w[i], row[i].size());
  for (size_t k = 0; k < cells.size(); ++k) {
    for (size_t i = 0; i < cells[k].size(); ++i) {
      if (i == 0) out << std::left << std::setw(static_cast<int>(w[i])) << cells[k][i];
      else out << "  " << std::right << std::setw(static_cast<int>(w[i])) << cells[k][i];
    }
    out << "\n";
    if (k == 0) out << std::string(std::accumulate(w.begin(), w.end(), size_t{0}) + 2 * (w.size() - 1), '-') << "\n";
  }
}

// The image in light gray, each result's ink in its own color, and a legend.
std::string overlay_png(const otvec::InkMask& image_ink, const std::vector<Row>& rows) {
  static const cv::Scalar palette[] = {{40, 40, 220}, {200, 90, 20}, {40, 160, 40}, {0, 140, 255}, {160, 40, 160}, {140, 140, 0}};
  cv::Mat canvas(image_ink.height, image_ink.width, CV_8UC3, cv::Scalar(255, 255, 255));
  for (int y = 0; y < canvas.rows; ++y)
    for (int x = 0; x < canvas.cols; ++x)
      if (image_ink.ink[static_cast<size_t>(y) * image_ink.width + x]) canvas.at<cv::Vec3b>(y, x) = {205, 205, 205};
  for (size_t k = 0; k < rows.size(); ++k) {
    const cv::Scalar c = palette[k % std::size(palette)];
    const double a = rows.size() > 1 ? 0.6 : 0.85;
    for (int y = 0; y < canvas.rows; ++y)
      for (int x = 0; x < canvas.cols; ++x)
        if (rows[k].rendered.ink[static_cast<size_t>(y) * image_ink.width + x]) {
          cv::Vec3b& p = canvas.at<cv::Vec3b>(y, x);
          for (int ch = 0; ch < 3; ++ch) p[ch] = cv::saturate_cast<uint8_t>((1 - a) * p[ch] + a * c[ch]);
        }
  }
  // Legend, top left.
  const double scale = std::clamp(canvas.cols / 900.0, 0.4, 1.2);
  const int line = static_cast<int>(24 * scale) + 4, pad = 6;
  int text_w = 0;
  for (const Row& r : rows) {
    int base = 0;
    text_w = std::max(text_w, cv::getTextSize(r.name, cv::FONT_HERSHEY_SIMPLEX, scale * 0.6, 1, &base).width);
  }
  const cv::Rect box(pad, pad, std::min(canvas.cols - pad, text_w + line + 3 * pad), std::min(canvas.rows - pad, static_cast<int>(rows.size()) * line + pad));
  if (box.width > 0 && box.height > 0) {
    cv::rectangle(canvas, box, cv::Scalar(255, 255, 255), cv::FILLED);
    cv::rectangle(canvas, box, cv::Scalar(120, 120, 120), 1);
  }
  for (size_t k = 0; k < rows.size(); ++k) {
    const int y = pad + static_cast<int>(k) * line + pad;
    cv::rectangle(canvas, cv::Rect(2 * pad, y, line - pad, line - pad), palette[k % std::size(palette)], cv::FILLED);
    cv::putText(canvas, rows[k].name, cv::Point(2 * pad + line, y + line - pad - 2), cv::FONT_HERSHEY_SIMPLEX,
                scale * 0.6, cv::Scalar(0, 0, 0), 1, cv::LINE_AA);
  }
  // Written by cairo (whose RGB24 pixels are OpenCV's BGR bytes and one spare, on little-endian
  // machines): the command line does not load OpenCV's image codecs.
  cv::Mat bgrx;
  cv::cvtColor(canvas, bgrx, cv::COLOR_BGR2BGRA);
  cairo_surface_t* surface = cairo_image_surface_create_for_data(bgrx.data, CAIRO_FORMAT_RGB24, bgrx.cols, bgrx.rows,
                                                                 static_cast<int>(bgrx.step));
  std::string bytes;
  const bool ok = cairo_surface_write_to_png_stream(surface, append, &bytes) == CAIRO_STATUS_SUCCESS;
  cairo_surface_destroy(surface);
  if (!ok) throw Failure{kOutput, "cannot make the overlay PNG"};
  return bytes;
}

// A PBM (P4) of the image's ink for potrace (ink black).
bool write_pbm(const std::string& path, const otvec::InkMask& ink) {
  std::ofstream out(path, std::ios::binary);
  out << "P4\n" << ink.width << " " << ink.height << "\n";
  std::vector<char> row((ink.width + 7) / 8);
  for (int y = 0; y < ink.height; ++y) {
    std::fill(row.begin(), row.end(), 0);
    for (int x = 0; x < ink.width; ++x)
      if (ink.ink[static_cast<size_t>(y) * ink.width + x]) row[x / 8] = static_cast<char>(row[x / 8] | (0x80 >> (x % 8)));
    out.write(row.data(), static_cast<std::streamsize>(row.size()));
  }
  return static_cast<bool>(out.flush());
}

int compare(const Options& o, const char* argv0) {
  if (!(o.radius >= 0)) throw Failure{kUsage, "--radius must be >= 0"};
  std::map<std::string, double> given_times;
  for (const std::string& t : o.times) {
    const size_t eq = t.rfind('=');
    char* end = nullptr;
    const double v = eq == std::string::npos ? -1 : std::strtod(t.c_str() + eq + 1, &end);
    if (eq == std::string::npos || eq == 0 || end == t.c_str() + eq + 1 || *end || !(v >= 0))
      throw Failure{kUsage, "--time '" + t + "': expected NAME=SECONDS"};
    given_times[t.substr(0, eq)] = v;
  }
  std::vector<std::string> tools;
  for (const std::string& t : o.run) {
    if (t == "none") { tools.clear(); continue; }
    if (t != "otvec" && t != "potrace") throw Failure{kUsage, "--run '" + t + "': known tools are otvec, potrace (or none)"};
    if (std::find(tools.begin(), tools.end(), t) == tools.end()) tools.push_back(t);
  }
  for (const std::string& r : o.results)
    if (!fs::exists(r)) throw Failure{kBadInput, "cannot open '" + r + "': no such file"};

  // The image's ink (every kept pixel), and its points as vectorizing sees them.
  otvec::RasterOptions ro = front_end(o);
  otvec::RasterPoints pixels;
  otvec::RasterPoints points;
  try {
    pixels = otvec::read_image_points(o.image, ro);
    ro.stroke_widths = ro.contract = true;
    points = otvec::read_image_points(o.image, ro);
  } catch (const otvec::IoError& e) {
    throw Failure{kBadInput, e.what()};
  } catch (const otvec::InvalidInput& e) {
    throw Failure{kBadInput, o.image + ": " + e.what()};
  }
  const int width = static_cast<int>(pixels.points.width), height = static_cast<int>(pixels.points.height);
  otvec::InkMask image_ink{width, height, std::vector<uint8_t>(static_cast<size_t>(width) * height, 0)};
  for (const auto& p : pixels.points.points)
    image_ink.ink[static_cast<size_t>(p.y - 0.5) * width + static_cast<size_t>(p.x - 0.5)] = 1;
  double total_mass = 0;
  for (const auto& p : points.points.points) total_mass += p.mass;

  // The tools to run, into a scratch folder (or --keep).
  struct Input {
    std::string name, file;
    std::optional<double> seconds;
  };
  std::vector<Input> inputs;
  for (const std::string& r : o.results) inputs.push_back({fs::path(r).filename().string(), r, std::nullopt});
  Scratch scratch_folder;
  fs::path scratch;
  if (!tools.empty()) {
    if (!o.keep.empty()) {
      std::error_code ec;
      fs::create_directories(o.keep, ec);
      if (!fs::is_directory(o.keep)) throw Failure{kOutput, "--keep '" + o.keep + "': cannot make the folder"};
      scratch = o.keep;
    } else {
      std::string tmpl = (fs::temp_directory_path() / "otvec-compare-XXXXXX").string();
      if (!mkdtemp(tmpl.data())) throw Failure{kOutput, "cannot make a temporary folder"};
      scratch = scratch_folder.path = tmpl;
      std::snprintf(g_scratch.data(), g_scratch.size(), "%s", tmpl.c_str());
    }
  }
  const std::string stem = fs::path(o.image).stem().string();
  for (const std::string& tool : tools) {
    using Clock = std::chrono::steady_clock;
    const std::string out = (scratch / (stem + "." + tool + ".svg")).string();
    std::vector<std::string> cmd;
    if (tool == "otvec") {
      cmd = {self_path(argv0), o.image, "-o", out, "--quiet", "--mode", o.mode, "--threshold", o.threshold,
             "--flatten", std::to_string(o.flatten)};
      if (o.blur > 0) cmd.insert(cmd.end(), {"--blur", std::to_string(o.blur)});
      if (o.invert) cmd.push_back("--invert");
      if (o.no_invert) cmd.push_back("--no-invert");
      for (auto& w : split_words(o.otvec_args)) cmd.push_back(w);
    } else {
      const auto potrace = find_program("potrace");
      if (!potrace) {
        std::cerr << "otvec compare: potrace is not installed; skipped (Debian: apt-get install potrace)\n";
        continue;
      }
      const std::string pbm = (scratch / (stem + ".pbm")).string();
      if (!write_pbm(pbm, image_ink)) throw Failure{kOutput, "cannot write '" + pbm + "'"};
      cmd = {*potrace, "-s", "-o", out, pbm};
    }
    const auto t0 = Clock::now();
    const int status = run_program(cmd);
    const double seconds = std::chrono::duration<double>(Clock::now() - t0).count();
    if (status != 0 || !fs::exists(out)) {
      std::cerr << "otvec compare: " << tool << " failed on '" << o.image << "' (" << ending(status) << "); skipped\n";
      continue;
    }
    inputs.push_back({tool, out, seconds});
  }

  std::vector<Row> rows;
  for (const auto& [name, file, seconds] : inputs) {
    Row r;
    r.name = name;
    r.file = file;
    r.seconds = seconds;
    try {
      r.rendered = otvec::render_svg_ink(file, width, height);
      r.drawing = otvec::read_svg_drawing(file, width, height);
    } catch (const std::exception& e) {
      throw Failure{kBadInput, e.what()};
    }
    r.ink = otvec::compare_ink(image_ink, r.rendered, o.radius);
    std::vector<std::vector<otvec::Vec2>> lines;
    for (const auto& pl : r.drawing.polylines) lines.push_back(pl.points);
    r.cost = otvec::drawing_transport_cost(points.points.points, lines, r.drawing.dots);
    for (const auto& key : {name, file, fs::path(file).stem().string()})
      if (auto it = given_times.find(key); it != given_times.end()) r.seconds = it->second;
    rows.push_back(std::move(r));
  }
  if (!scratch.empty() && o.keep.empty()) {
    std::error_code ec;
    fs::remove_all(scratch, ec);
  }
  if (rows.empty()) throw Failure{kUsage, "nothing to compare: give SVG files, or --run otvec/potrace"};

  const bool json_to_stdout = o.json == "-";
  std::cout.flush();
  print_table(rows, o.radius, total_mass, json_to_stdout ? std::cerr : std::cout);
  if (!o.json.empty()) {
    nlohmann::ordered_json j;
    j["image"] = o.image;
    j["width"] = width;
    j["height"] = height;
    j["radius"] = o.radius;
    j["ink_pixels"] = image_ink.count();
    j["points"] = points.points.points.size();
    j["total_mass"] = total_mass;
    for (const Row& r : rows) {
      nlohmann::ordered_json e;
      e["name"] = r.name;
      e["file"] = r.file;
      e["f"] = r.ink.f;
      e["precision"] = r.ink.precision;
      e["recall"] = r.ink.recall;
      e["iou"] = r.ink.iou;
      e["chamfer"] = finite_or_null(r.ink.chamfer);
      e["chamfer_p95"] = finite_or_null(r.ink.chamfer_p95);
      e["hausdorff"] = finite_or_null(r.ink.hausdorff);
      e["result_pixels"] = r.ink.result_pixels;
      e["paths"] = r.drawing.paths;
      e["nodes"] = r.drawing.nodes;
      e["controls"] = r.drawing.controls;
      e["bytes"] = r.drawing.bytes;
      e["transport_cost"] = finite_or_null(r.cost.cost);
      e["normal_cost"] = finite_or_null(r.cost.normal_cost);
      e["tangential_cost"] = finite_or_null(r.cost.tangential_cost);
      e["rms_distance"] = finite_or_null(r.cost.cost / std::sqrt(total_mass));
      e["seconds"] = r.seconds ? nlohmann::ordered_json(*r.seconds) : nlohmann::ordered_json(nullptr);
      j["results"].push_back(e);
    }
    const std::string text = j.dump(2) + "\n";
    if (json_to_stdout) {
      std::cout << text;
    } else {
      write_file(o.json, text);
    }
  }
  if (!o.overlay.empty()) {
    std::string ext = fs::path(o.overlay).extension().string();
    for (auto& c : ext) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
    if (ext != ".png") throw Failure{kUsage, "--overlay '" + o.overlay + "': the overlay is a .png file"};
    write_file(o.overlay, overlay_png(image_ink, rows));
  }
  return kOk;
}

} // namespace

int compare_main(int argc, char** argv) {
  Options o;
  CLI::App app{"otvec compare: measure vector results against the image they trace.\n"
               "Each SVG is rendered at the image's size (librsvg) and its ink compared with the image's ink\n"
               "(the same front end as vectorizing); its paths and nodes are counted; and the W2 transport\n"
               "cost of the image's points onto its drawn lines is computed, as otvec's engine measures it.",
               "otvec compare"};
  app.add_option("IMAGE", o.image, "the image the results trace")->required();
  app.add_option("RESULT", o.results, "SVG files to measure (any tool's)");
  app.add_option("-r,--radius", o.radius, "tolerance of precision and recall, pixels")->capture_default_str();
  app.add_option("--run", o.run, "run these tools on the image and include them: otvec, potrace, or none")
      ->capture_default_str();
  app.add_option("--otvec-args", o.otvec_args, "extra options for the otvec run, e.g. \"--tolerance 2\"");
  app.add_option("--time", o.times, "seconds a result took, NAME=SECONDS (NAME: the file or its stem)");
  app.add_option("--json", o.json, "write the figures as JSON to FILE ('-': stdout, the table then goes to stderr)");
  app.add_option("--overlay", o.overlay, "draw the image in light gray and each result in its own color into FILE.png");
  app.add_option("--keep", o.keep, "keep the SVGs of --run in this folder");
  app.add_option("--mode", o.mode, "gray or gradient, as for vectorizing")->check(CLI::IsMember({"gray", "gradient"}))->capture_default_str();
  app.add_flag("--invert", o.invert, "light ink on a dark background (default: detected)");
  app.add_flag("--no-invert", o.no_invert, "dark ink on a light background (default: detected)");
  app.add_option("--threshold", o.threshold, "ink threshold in [0, 1], otsu, or none")->capture_default_str();
  app.add_option("--flatten", o.flatten, "gray mode: flatten uneven light over R pixels (0: off)")->capture_default_str();
  app.add_option("--blur", o.blur, "gradient mode: Gaussian blur sigma in pixels");
  try {
    app.parse(argc, argv);
  } catch (const CLI::CallForHelp&) {
    std::cout << wrap_help(app.help());
    return kOk;
  } catch (const CLI::ParseError& e) {
    std::cerr << "otvec compare: " << e.what() << "\n(see otvec compare --help)\n";
    return kUsage;
  }
  std::signal(SIGINT, on_signal);
  std::signal(SIGTERM, on_signal);
  try {
    return compare(o, argv[0]);
  } catch (const Failure& f) {
    std::cerr << "otvec compare: " << f.message << "\n";
    return f.code;
  } catch (const std::exception& e) {
    std::cerr << "otvec compare: " << e.what() << "\n";
    return kBadInput;
  }
}
