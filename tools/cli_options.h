#pragma once
// The otvec command line's arguments: what they say (Settings), checked, and the files each
// input writes (Job). Parsing reads no input and writes no file.
#include "cli_common.h"
#include "otvec/export.h"
#include "otvec/vectorize.h"

#include <cstdint>
#include <iosfwd>
#include <string>
#include <utility>
#include <vector>

namespace otvec_cli {

//! The arguments, as given (a negative number: not given, the library's default).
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
  std::string trace = "auto";
  double outline_tolerance = -1;
  std::string curves = "off";
  double corner_angle = otvec::CurveOptions{}.corner_angle;
  double curve_tolerance = -1;
  bool dxf_splines = false;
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
  double dpi = 96;
  std::string units = "px";
  std::string join = "auto";
  int width_classes = 4;
  bool debug_layer = false;
  bool dots = false;
  double min_dot_mass = -1;
  // reporting
  std::string stats;
  bool quiet = false;
  bool verbose = false;
  int jobs = 0;
  unsigned threads = 0;
  // the options that shape the result, as given (no input, output or report named): for the SVG's metadata
  std::string options_text;
};

//! One input and the files it writes ("-": standard output).
struct Job {
  std::string input;
  std::vector<std::pair<std::string, otvec::Format>> outputs;  // "-" is stdout
};

//! What the command line asks for.
struct Command {
  Settings settings;
  std::vector<Job> jobs;
};

//! \brief Parses and checks the arguments and plans the jobs. Help and version go to `out`,
//! errors to `err`. Returns -1 to go on with `command`, else the exit code to end with.
int parse_command_line(int argc, const char* const* argv, Command& command, std::ostream& out, std::ostream& err);

//! \brief Parses and checks options alone, as the command line takes them (no input named,
//! no output planned): for a caller that takes the command line's options by name.
//! \throw Failure with kUsage and the command line's message
Settings parse_settings(const std::vector<std::string>& args);

//! The long names of every option ("tolerance", "no-invert", ...), or of the flags alone (options without a value).
std::vector<std::string> option_names(bool flags_only = false);

//! The pipeline's options for these settings (the engine's progress and the stage messages
//! are the caller's).
otvec::VectorizeOptions vectorize_options(const Settings& s);

//! The exporters' options for these settings.
otvec::ExportOptions export_options(const Settings& s);

} // namespace otvec_cli
