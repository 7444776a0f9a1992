// The otvec command line's arguments: parsed, checked, planned into jobs.
#include "cli_options.h"

#include "help_text.h"

#include <CLI/CLI.hpp>

#include <algorithm>
#include <cmath>
#include <map>
#include <filesystem>
#include <ostream>
#include <sstream>

#ifndef OTVEC_VERSION
#define OTVEC_VERSION "unknown"
#endif

namespace otvec_cli {
namespace {

namespace fs = std::filesystem;

otvec::PixelRect parse_crop(const std::string& s) {
  otvec::PixelRect r;
  char c1, c2, c3;
  std::istringstream in(s);
  if (!(in >> r.x >> c1 >> r.y >> c2 >> r.width >> c3 >> r.height) || c1 != ',' || c2 != ',' || c3 != ',' ||
      !in.eof() || r.width <= 0 || r.height <= 0)
    throw Failure{kUsage, "--crop '" + printable(s, 40) + "': expected X,Y,W,H with W, H > 0"};
  return r;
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
  at_least_0("--curve-tolerance", s.curve_tolerance);
  at_least_0("--outline-tolerance", s.outline_tolerance);
  if (!(s.corner_angle >= 0 && s.corner_angle <= 180)) throw Failure{kUsage, "--corner-angle must be between 0 and 180 degrees"};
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
  if (s.width_classes < 0 || s.width_classes > 64) throw Failure{kUsage, "--width-classes must be between 0 and 64"};
  if (s.color != "keep") color("--color", s.color);
  if (!s.background.empty()) color("--background", s.background);
  if (!s.crop.empty()) parse_crop(s.crop);
  otvec::RasterOptions probe;
  set_polarity_and_threshold(false, false, s.threshold, probe);
}

// The options given that shape the result, as --name=value in the table's order (the same
// text for the same settings, however spelled): all but the inputs, outputs, report and progress.
std::string options_text(const CLI::App& app) {
  static const std::vector<std::string> skip{"output", "output-dir", "stats", "jobs", "threads", "quiet", "verbose"};
  std::string text;
  for (const CLI::Option* o : app.get_options()) {
    if (o->count() == 0 || o->get_lnames().empty()) continue;
    const std::string& name = o->get_lnames()[0];
    if (std::find(skip.begin(), skip.end(), name) != skip.end()) continue;
    text += (text.empty() ? "--" : " --") + name;
    if (o->get_expected_max() == 0) continue;
    std::string values;
    for (const std::string& r : o->results()) values += (values.empty() ? "" : ",") + r;
    text += "=" + printable(values, 200);
  }
  return text;
}

// Edits (insertions, deletions, substitutions) from a to b.
size_t edit_distance(const std::string& a, const std::string& b) {
  std::vector<size_t> row(b.size() + 1);
  for (size_t j = 0; j <= b.size(); ++j) row[j] = j;
  for (size_t i = 1; i <= a.size(); ++i) {
    size_t diag = row[0];
    row[0] = i;
    for (size_t j = 1; j <= b.size(); ++j) {
      const size_t up = row[j];
      row[j] = std::min({row[j] + 1, row[j - 1] + 1, diag + (a[i - 1] == b[j - 1] ? 0 : 1)});
      diag = up;
    }
  }
  return row[b.size()];
}

// "; did you mean --tolerance?" for the first argument that is no option's name but nearly one.
std::string suggestion(int argc, const char* const* argv) {
  const std::vector<std::string> names = option_names(false);
  for (int i = 1; i < argc; ++i) {
    std::string a = argv[i];
    if (a.size() < 3 || a.compare(0, 2, "--") != 0) continue;
    a = a.substr(2, a.find('=') == std::string::npos ? std::string::npos : a.find('=') - 2);
    if (std::find(names.begin(), names.end(), a) != names.end()) continue;
    std::string best;
    size_t best_d = 3;  // at most two edits away
    for (const std::string& n : names)
      if (const size_t d = edit_distance(a, n); d < best_d) best_d = d, best = n;
    if (!best.empty()) return "; did you mean --" + best + "?";
  }
  return "";
}

// The options, each bound to its field of `s`: the command line's and the Python module's.
void add_options(CLI::App& app, Settings& s) {
  app.add_option("INPUT", s.inputs, "images or point sets")->required();
  app.add_option("-o,--output", s.outputs, "output file (repeatable); format from the extension: .svg .pdf .ps .eps "
                                           ".png .txt .json .dxf; '-' writes to stdout, SVG unless -f says (default: INPUT stem .svg)");
  app.add_option("-f,--format", s.formats, "force the format (svg pdf ps eps png txt json dxf); with -O, the formats to write");
  app.add_option("-O,--output-dir", s.out_dir, "write DIR/<input stem>.<ext> for each input");

  auto* eng = "Engine";
  app.add_option("-n,--vertices", s.vertices, "target vertex count (default: stop by --tolerance)")->group(eng);
  app.add_option("--tolerance", s.tolerance, "max RMS normal transport distance per edge, input units (images: pixels); "
                                             "default 1 px for images (0.6 px on speckled pages); point sets: a fifth of the median distance "
                                             "to the 8th nearest point, or 6x the scatter across a densely sampled noisy line")->group(eng);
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
                                                                 "reaches relevance R (specks chained by short edges; default for images 200 on speckled pages, else 50, a group 20 px long "
                                                                 "lying on ink all along kept whatever its relevance; 0 for point sets)")->group(eng);
  app.add_option("--seed", s.seed, "seed of every random choice")->capture_default_str()->group(eng);
  app.add_option("--engine", s.engine, "otvec, or cgal for CGAL's Optimal_transportation_reconstruction_2")
      ->check(CLI::IsMember({"otvec", "cgal"}))->capture_default_str()->group(eng);
  app.add_option("--width-model", s.width_model, "images: auto contracts each stroke onto its centerline; band gives "
                                                 "edges a measure as wide as their ink; none is the thesis's model")
      ->check(CLI::IsMember({"auto", "band", "none"}))->capture_default_str()->group(eng);
  app.add_option("--tidy", s.tidy, "join ends that stop short of a stroke or of each other and paths that touch, "
                                   "merge junctions closer than a stroke width, keep one of doubled strokes, prune shorter spurs: "
                                   "auto (images), on, off")
      ->check(CLI::IsMember({"auto", "on", "off"}))->capture_default_str()->group(eng);
  app.add_option("--trace", s.trace, "images: auto traces the ink that is an area (much wider than the page's strokes: "
                                     "a silhouette, a logo, solid black) as filled outlines and the rest as centerlines; "
                                     "centerline: every stroke as its centerline; outline: every region's outline, as potrace")
      ->check(CLI::IsMember({"auto", "centerline", "outline"}))->capture_default_str()->group(eng);
  app.add_option("--outline-tolerance", s.outline_tolerance, "filled areas: RMS distance of their outlines from the ink's edge, input units (default a third of a pixel)")->group(eng);
  app.add_option("--curves", s.curves, "fit cubic Bezier curves to the ink, corners kept: auto draws them in SVG, PDF, "
                                       "PS, EPS and PNG and keeps polylines in the segment text and DXF; on: in every "
                                       "format (text and DXF flattened, or DXF SPLINEs with --dxf-splines); off: polylines")
      ->check(CLI::IsMember({"auto", "on", "off"}))->capture_default_str()->group(eng);
  app.add_option("--corner-angle", s.corner_angle, "curves: a vertex turning by more degrees is a corner")
      ->capture_default_str()->group(eng);
  app.add_option("--curve-tolerance", s.curve_tolerance, "curves: RMS distance of each piece from the ink (averaged along the stroke; no point over 1.25x), or the polyline's own where more, input units "
                                                         "(default 0.5 px for images, half the --tolerance for point sets)")->group(eng);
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
  app.add_option("--color", s.color, "stroke color #rrggbb, or keep: each line in its ink's colour")->capture_default_str()->group(ex);
  app.add_option("--background", s.background, "page color #rrggbb (default: transparent)")->group(ex);
  app.add_option("--dpi", s.dpi, "input pixels per inch: the drawing's real size (at 96, 1 px of the image is 1 px of "
                                 "the SVG and of the PNG, 0.75 pt of a PDF)")->capture_default_str()->group(ex);
  app.add_option("--units", s.units, "the SVG's page size in px (at 96 dpi), mm, in or pt; DXF coordinates in inches "
                                     "with in, else mm")
      ->check(CLI::IsMember({"px", "mm", "in", "pt"}))->capture_default_str()->group(ex);
  app.add_option("--join", s.join, "draw chains that meet at a junction as one stroke, the straightest pairs first "
                                   "(fewer pen lifts): auto (with round caps, where it changes nothing drawn), on, off")
      ->check(CLI::IsMember({"auto", "on", "off"}))->capture_default_str()->group(ex);
  app.add_option("--width-classes", s.width_classes, "with --stroke-width auto, gather the widths into at most N "
                                                     "classes, a layer each (0: every stroke its own width)")
      ->capture_default_str()->group(ex);
  app.add_flag("--debug-layer", s.debug_layer, "draw points, ghost edges, kept (green) and filtered (red) edges")->group(ex);
  app.add_flag("--dxf-splines", s.dxf_splines, "with --curves on, DXF curves as SPLINE entities (default: flattened LWPOLYLINEs)")->group(ex);
  app.add_flag("--dots", s.dots, "draw isolated vertices as dots (area proportional to mass)")->group(ex);
  app.add_option("--min-dot-mass", s.min_dot_mass, "with --dots, leave out lighter isolated vertices")->group(ex);

  app.add_option("--stats", s.stats, "write statistics as JSON to FILE ('-': stderr)");
  app.add_flag("-q,--quiet", s.quiet, "no progress");
  app.add_flag("-v,--verbose", s.verbose, "details on stderr");
  app.add_option("-j,--jobs", s.jobs, "process N inputs in parallel (default: the number of cores)");
  app.add_option("--threads", s.threads, "threads per input for the engine (default: the cores left to each job); the result does not depend on it");
}

} // namespace

int parse_command_line(int argc, const char* const* argv, Command& command, std::ostream& out, std::ostream& err) {
  Settings& s = command.settings;
  CLI::App app{"otvec " OTVEC_VERSION ": vectorize line art and point sets by optimal-transport reconstruction.\n"
               "INPUT is an image (PNG, JPEG, TIFF, BMP, PGM/PPM, WebP) or a point set (.xy .xym .txt .csv:\n"
               "'x y [mass]' a line); '-' reads either from standard input.\n"
               "otvec compare IMAGE RESULT.svg... scores vector results against an image (otvec compare --help).",
               "otvec"};
  app.set_version_flag("--version", std::string("otvec ") + OTVEC_VERSION);
  app.footer("\nExamples:\n"
             "  otvec drawing.png                       writes drawing.svg beside it\n"
             "  otvec scan.jpg -o scan.pdf --dpi 300    a PDF at the scan's real size\n"
             "  otvec *.png -O out -f svg -f dxf -j 2   a folder of pages, two at a time\n"
             "  otvec plan.png -o plan.dxf --units in   DXF in inches, a layer a line width\n"
             "  otvec points.xy -n 200 -o shape.svg     a point set, 200 vertices\n"
             "  otvec - -f pdf -o - < page.png > page.pdf   from a pipe to a pipe\n"
             "\nExit codes: 0 done; 1 a usage error (nothing read or written); 2 an input could\n"
             "not be read or vectorized; 3 an output could not be written. With several inputs\n"
             "the batch goes on past a bad one and ends with the highest code.\n"
             "See also: man otvec, otvec compare --help.");
  add_options(app, s);

  try {
    app.parse(argc, argv);
  } catch (const CLI::CallForHelp&) {
    out << wrap_help(app.help());
    return kOk;
  } catch (const CLI::CallForVersion& e) {
    return app.exit(e, out, err);
  } catch (const CLI::ParseError& e) {
    err << "otvec: " << printable(e.what(), 300) << suggestion(argc, argv) << "\n(see otvec --help)\n";
    return kUsage;
  }
  try {
    check_values(app, s);
  } catch (const Failure& f) {
    err << "otvec: " << f.message << "\n";
    return f.code;
  }
  s.options_text = options_text(app);

  // Plan the jobs: which files each input writes.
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
      if (fs::exists(s.out_dir, ec) && !fs::is_directory(s.out_dir, ec))
        throw Failure{kOutput, "-O '" + printable(s.out_dir, 200) + "': a file has that name, not a folder"};
    }
    std::map<std::string, std::string> writer;  // each output file, and the input that writes it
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
          if (!f) throw Failure{kUsage, "-o '" + printable(o, 200) + "': unknown extension; use -f FORMAT"};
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
      // Two inputs of one stem in -O would write the same files, the second over the first.
      for (const auto& [path, format] : job.outputs) {
        if (path == "-") continue;
        auto [it, fresh] = writer.emplace(fs::path(path).lexically_normal().string(), in);
        if (!fresh && it->second != in)
          throw Failure{kUsage, "'" + printable(it->second, 200) + "' and '" + printable(in, 200) + "' would both write '" +
                                    printable(path, 200) + "': rename one, or run them apart"};
      }
      command.jobs.push_back(job);
    }
  } catch (const Failure& f) {
    err << "otvec: " << f.message << "\n";
    return f.code;
  }
  return -1;
}

otvec::VectorizeOptions vectorize_options(const Settings& s) {
  otvec::VectorizeOptions v;
  otvec::RasterOptions& o = v.raster;
  o.mode = s.mode == "gradient" ? otvec::RasterMode::Gradient : otvec::RasterMode::Gray;
  set_polarity_and_threshold(s.invert, s.no_invert, s.threshold, o);
  o.binary = s.binary;
  o.keep_colour = s.color == "keep";
  o.blur = s.blur;
  o.scharr = s.scharr;
  o.background_radius = s.flatten;
  o.max_points = s.max_points;
  if (s.merge_cell >= 0) {
    o.merge_cell = s.merge_cell;
    o.merge_min_points = 0;
  }
  o.seed = s.seed;
  if (!s.crop.empty()) o.crop = parse_crop(s.crop);
  o.scale = s.scale;
  o.max_pixels = s.max_pixels;
  v.max_memory = s.max_memory_mb > 0 ? static_cast<uint64_t>(std::min(s.max_memory_mb, 1.7e13) * 1048576.0) : 0;
  v.width = s.width_model == "none" ? otvec::InkWidth::None
            : s.width_model == "band" ? otvec::InkWidth::Band
                                      : otvec::InkWidth::Contract;
  v.tolerance = s.tolerance;
  v.tangential_tolerance = s.tangential_tolerance;
  v.component_relevance = s.component_relevance;
  v.max_width = s.max_width > 0 ? s.max_width : 0;
  v.tidy = s.tidy == "on" ? otvec::TidyMode::On : s.tidy == "off" ? otvec::TidyMode::Off : otvec::TidyMode::Auto;
  v.max_points = s.max_points;
  v.trace = s.trace == "centerline" ? otvec::TraceMode::Centerline : s.trace == "outline" ? otvec::TraceMode::Outline : otvec::TraceMode::Auto;
  v.outline_tolerance = s.outline_tolerance;
  v.curves = s.curves != "off";
  v.corner_angle = s.corner_angle;
  v.curve_tolerance = s.curve_tolerance;
  otvec::ReconstructOptions& eo = v.engine;
  eo.target_vertices = static_cast<size_t>(s.vertices);
  eo.levels = s.levels;
  eo.relocation_steps = s.relocation;
  eo.sample_size = s.sample;
  eo.init_points = s.init_points;
  eo.init_cell = s.init_cell;
  eo.seed = s.seed;
  eo.threads = s.threads;
  eo.keep_triangulation = s.debug_layer;
  eo.relevance = s.relevance >= 0 ? s.relevance : 0;
  return v;
}

otvec::ExportOptions export_options(const Settings& s) {
  otvec::ExportOptions xo;
  xo.auto_width = s.stroke_width == "auto";
  if (!xo.auto_width) xo.stroke_width = std::stod(s.stroke_width);  // (checked by parse_command_line)
  xo.keep_color = s.color == "keep";
  xo.color = xo.keep_color ? "#000000" : s.color;
  xo.background = s.background;
  xo.dpi = s.dpi;
  xo.debug_layer = s.debug_layer;
  xo.draw_isolated = s.dots;
  xo.min_isolated_mass = s.min_dot_mass >= 0 ? s.min_dot_mass : 0;
  xo.curves = s.curves == "on" ? otvec::CurveUse::On : s.curves == "off" ? otvec::CurveUse::Off : otvec::CurveUse::Auto;
  xo.dxf_splines = s.dxf_splines;
  xo.units = s.units == "mm" ? otvec::Units::Mm : s.units == "in" ? otvec::Units::In : s.units == "pt" ? otvec::Units::Pt : otvec::Units::Px;
  xo.join = s.join == "on" ? otvec::JoinMode::On : s.join == "off" ? otvec::JoinMode::Off : otvec::JoinMode::Auto;
  xo.width_classes = s.width_classes;
  return xo;
}

Settings parse_settings(const std::vector<std::string>& args) {
  Command command;
  Settings& s = command.settings;
  CLI::App app{"otvec", "otvec"};
  add_options(app, s);
  std::vector<std::string> reversed(args.rbegin(), args.rend());
  reversed.push_back("-");  // an input, which the options need not name
  try {
    app.parse(reversed);
  } catch (const CLI::ParseError& e) {
    throw Failure{kUsage, printable(e.what(), 300)};
  }
  check_values(app, s);
  s.inputs.clear();
  s.options_text = options_text(app);
  return s;
}

std::vector<std::string> option_names(bool flags_only) {
  Settings s;
  CLI::App app{"otvec", "otvec"};
  add_options(app, s);
  std::vector<std::string> names;
  for (const CLI::Option* o : app.get_options())
    if (!flags_only || o->get_expected_max() == 0)
      for (const std::string& n : o->get_lnames()) names.push_back(n);
  return names;
}

} // namespace otvec_cli
