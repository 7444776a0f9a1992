// _otvec: the pipeline (vectorize.h) for Python. Options are the command line's, parsed and
// checked by its own code (tools/cli_options.h), so names, defaults and messages are the same;
// results are exported by the same exporters, so the bytes are the CLI's.
#include "cli_options.h"
#include "cli_stats.h"
#include "otvec/cgal_baseline.h"
#include "otvec/errors.h"
#include "otvec/export.h"
#include "otvec/polylines.h"
#include "otvec/vectorize.h"

#include <pybind11/numpy.h>
#include <pybind11/pybind11.h>
#include <pybind11/stl.h>

#include <array>
#include <chrono>
#include <cmath>
#include <memory>
#include <set>

namespace py = pybind11;
using otvec_cli::Failure;
using otvec_cli::Settings;

namespace {

using Clock = std::chrono::steady_clock;

// Thrown from the pipeline's callbacks when Python has a signal to handle (Ctrl-C).
struct Interrupted {};

// Options only the command line has (files, reporting, parallel inputs).
const std::set<std::string> kCliOnly = {"output", "format", "output-dir", "stats", "quiet", "verbose", "jobs", "version", "help"};

const std::set<std::string>& module_options() {
  static const std::set<std::string> names = [] {
    std::set<std::string> out;
    for (const std::string& n : otvec_cli::option_names())
      if (!kCliOnly.count(n)) out.insert(n);
    return out;
  }();
  return names;
}

// Keyword arguments -> the command line's arguments: tolerance=0.5 -> --tolerance=0.5,
// invert=True -> --invert=true, levels=[200, 50] -> --levels=200,50; None: not given.
std::vector<std::string> to_arguments(const py::dict& kwargs, const char* function) {
  std::vector<std::string> args;
  for (auto [key, value] : kwargs) {
    std::string name = py::str(key);
    for (char& c : name)
      if (c == '_') c = '-';
    if (!module_options().count(name))
      throw py::type_error(std::string(function) + "() got an unexpected keyword argument '" + std::string(py::str(key)) + "'");
    if (value.is_none()) continue;
    std::string text;
    if (py::isinstance<py::bool_>(value)) {
      text = value.cast<bool>() ? "true" : "false";
    } else if (py::isinstance<py::list>(value) || py::isinstance<py::tuple>(value)) {
      for (auto item : value) {
        if (!text.empty()) text += ',';
        text += std::string(py::str(item));
      }
    } else {
      text = py::str(value);
    }
    args.push_back("--" + name + "=" + text);
  }
  return args;
}

// One run: the settings it had, the input's name, and what the pipeline made.
struct Run {
  Settings settings;
  std::string name;
  otvec::VectorizeResult v;
};

// A result: the run's main reconstruction (level -1) or one of its --levels.
class Result {
 public:
  Result(std::shared_ptr<const Run> run, int level) : run_(std::move(run)), level_(level) {}

  const otvec::Reconstruction& rec() const {
    return level_ < 0 ? run_->v.reconstruction.result : run_->v.reconstruction.levels[static_cast<size_t>(level_)];
  }

  py::list outlines() const {
    py::list out;
    for (const auto& ring : rec().outlines) {
      py::array_t<double> a({ring.size(), size_t{2}});
      auto m = a.mutable_unchecked<2>();
      for (size_t i = 0; i < ring.size(); ++i) m(i, 0) = ring[i].x, m(i, 1) = ring[i].y;
      out.append(a);
    }
    return out;
  }

  py::list polylines() const {
    const otvec::Reconstruction& r = rec();
    py::list out;
    for (const otvec::Polyline& p : otvec::chain_polylines(r)) {
      const size_t n = p.vertices.size() + (p.closed ? 1 : 0);
      py::array_t<double> a({n, size_t{2}});
      auto m = a.mutable_unchecked<2>();
      for (size_t i = 0; i < n; ++i) {
        const otvec::Vec2& q = r.vertices[static_cast<size_t>(p.vertices[i % p.vertices.size()])];
        m(i, 0) = q.x;
        m(i, 1) = q.y;
      }
      out.append(a);
    }
    return out;
  }
  // Each path as (pieces, 4, 2): start, control points, end of each cubic (a straight piece's
  // control points are its ends).
  py::list curves() const {
    py::list out;
    for (const otvec::CurvePath& c : rec().curves) {
      py::array_t<double> a({c.pieces.size(), size_t{4}, size_t{2}});
      auto m = a.mutable_unchecked<3>();
      otvec::Vec2 at = c.start;
      for (size_t i = 0; i < c.pieces.size(); ++i) {
        const otvec::CurvePiece& p = c.pieces[i];
        const otvec::Vec2 q[4] = {at, p.straight ? at : p.c1, p.straight ? p.end : p.c2, p.end};
        for (int k = 0; k < 4; ++k) m(i, k, 0) = q[k].x, m(i, k, 1) = q[k].y;
        at = p.end;
      }
      out.append(a);
    }
    return out;
  }
  std::vector<std::vector<bool>> curve_corners() const {
    std::vector<std::vector<bool>> out;
    for (const otvec::CurvePath& c : rec().curves) {
      std::vector<bool> k;
      for (const otvec::CurvePiece& p : c.pieces) k.push_back(p.corner);
      out.push_back(k);
    }
    return out;
  }
  std::vector<double> widths() const {
    const otvec::Reconstruction& r = rec();
    std::vector<double> out;
    for (const otvec::Polyline& p : otvec::chain_polylines(r)) out.push_back(otvec::polyline_width(r, p));
    return out;
  }
  std::vector<bool> closed() const {
    std::vector<bool> out;
    for (const otvec::Polyline& p : otvec::chain_polylines(rec())) out.push_back(p.closed);
    return out;
  }
  py::array_t<double> vertices() const {
    return table<double, 2>(rec().vertices, [](const otvec::Vec2& v) { return std::array{v.x, v.y}; });
  }
  py::array_t<int64_t> edges() const {
    return table<int64_t, 2>(rec().edges, [](const otvec::ResultEdge& e) { return std::array<int64_t, 2>{e.a, e.b}; });
  }
  py::array_t<double> isolated() const {
    return table<double, 3>(rec().isolated,
                            [](const otvec::IsolatedVertex& v) { return std::array{v.position.x, v.position.y, v.mass}; });
  }
  double cost() const { return rec().cost; }
  double normal_cost() const { return rec().normal_cost; }
  double tangential_cost() const { return rec().tangential_cost; }
  std::vector<std::string> warnings() const { return run_->v.warnings; }
  std::string stats_json() const {
    const otvec::VectorizeResult& v = run_->v;
    const double total = v.seconds_load + v.seconds_reconstruct + v.seconds_tidy + v.seconds_curves;
    return otvec_cli::stats_json(run_->settings, run_->name, v, 0, total).dump(2);
  }
  std::vector<Result> levels() const {
    std::vector<Result> out;
    if (level_ < 0)
      for (size_t i = 0; i < run_->v.reconstruction.levels.size(); ++i) out.emplace_back(run_, static_cast<int>(i));
    return out;
  }
  std::vector<size_t> level_counts() const { return level_ < 0 ? run_->settings.levels : std::vector<size_t>{}; }

  py::bytes to_bytes(const std::string& format) const { return py::bytes(to_text(format)); }
  // The bytes the exporters write, made without the GIL.
  std::string to_text(const std::string& format) const {
    const otvec::Format f = parse_format(format);
    py::gil_scoped_release release;
    return otvec::result_bytes(f, input(), otvec_cli::export_options(run_->settings));
  }
  // Written through a temporary file renamed into place: a failure leaves no file.
  void save(const std::string& path, const std::string& format) const {
    otvec::Format f;
    if (format.empty()) {
      auto by_name = otvec::format_from_path(path);
      if (!by_name) throw py::value_error("'" + path + "': unknown extension; pass format= (svg pdf ps eps png txt json dxf)");
      f = *by_name;
    } else {
      f = parse_format(format);
    }
    py::gil_scoped_release release;
    otvec::write_result(path, f, input(), otvec_cli::export_options(run_->settings));
  }
  std::string repr() const {
    const otvec::Reconstruction& r = rec();
    return "<otvec.Result '" + run_->name + "': " + std::to_string(r.vertices.size()) + " vertices, " +
           std::to_string(r.edges.size()) + " edges, " + std::to_string(r.isolated.size()) + " isolated>";
  }

 private:
  // An (n, N) array, row i the N values `row` gives for items[i].
  template <class T, size_t N, class Items, class Row>
  static py::array_t<T> table(const Items& items, Row row) {
    py::array_t<T> a({items.size(), N});
    auto m = a.template mutable_unchecked<2>();
    for (size_t i = 0; i < items.size(); ++i) {
      const auto values = row(items[i]);
      for (size_t k = 0; k < N; ++k) m(i, k) = values[k];
    }
    return a;
  }

  otvec::ExportInput input() const { return otvec::ExportInput{rec(), run_->v.input, run_->name, run_->settings.options_text}; }
  static otvec::Format parse_format(const std::string& name) {
    auto f = otvec::format_from_name(name);
    if (!f) throw py::value_error("format '" + name + "': unknown (svg pdf ps eps png txt json dxf)");
    return *f;
  }

  std::shared_ptr<const Run> run_;
  int level_;
};

// Runs `call` on the pipeline's options for `args`, without the GIL; Ctrl-C (a Python signal)
// stops it between steps and raises KeyboardInterrupt; errors raise ValueError with the
// command line's message.
template <class Call>
Result run_pipeline(const std::vector<std::string>& args, const std::string& name, Call call) {
  auto run = std::make_shared<Run>();
  try {
    run->settings = otvec_cli::parse_settings(args);
  } catch (const Failure& f) {
    throw py::value_error(f.message);
  }
  run->name = name;
  otvec::VectorizeOptions vo = otvec_cli::vectorize_options(run->settings);
  if (run->settings.engine == "cgal") vo.reconstruct = otvec::reconstruct_with_cgal;
  Clock::time_point last = Clock::now();
  auto check_signals = [&last] {
    const auto now = Clock::now();
    if (now - last < std::chrono::milliseconds(50)) return;
    last = now;
    py::gil_scoped_acquire gil;
    if (PyErr_CheckSignals() != 0) throw Interrupted{};
  };
  vo.engine.progress = [&](size_t, size_t) { check_signals(); };
  vo.stage = [&](const std::string&) { check_signals(); };
  try {
    py::gil_scoped_release release;
    run->v = call(vo);
  } catch (const Interrupted&) {
    throw py::error_already_set();
  } catch (const Failure& f) {
    throw py::value_error(f.message);
  } catch (const otvec::IoError& e) {
    throw py::value_error(e.what());
  } catch (const otvec::InvalidInput& e) {
    throw py::value_error(e.what());
  }
  return Result(run, -1);
}

Result vectorize_path(const std::string& path, const py::dict& kwargs) {
  return run_pipeline(to_arguments(kwargs, "vectorize"), path,
                      [&](const otvec::VectorizeOptions& vo) { return otvec::vectorize_file(path, vo); });
}

Result vectorize_encoded(const py::bytes& data, const std::string& name, const py::dict& kwargs) {
  const std::vector<std::string> args = to_arguments(kwargs, "vectorize");
  const std::string_view view = data;
  const std::vector<uint8_t> bytes(view.begin(), view.end());
  return run_pipeline(args, name, [&](const otvec::VectorizeOptions& vo) { return otvec::vectorize_image_bytes(bytes, vo, name); });
}

Result vectorize_array(const py::array& image, const std::string& name, const py::dict& kwargs) {
  const std::vector<std::string> args = to_arguments(kwargs, "vectorize");
  int bits = 0;
  if (image.dtype().is(py::dtype::of<uint8_t>())) bits = 8;
  else if (image.dtype().is(py::dtype::of<uint16_t>())) bits = 16;
  else throw py::value_error(name + ": expected uint8 or uint16 pixels, not " + std::string(py::str(image.dtype())));
  if (image.ndim() != 2 && !(image.ndim() == 3 && image.shape(2) >= 1 && image.shape(2) <= 4))
    throw py::value_error(name + ": expected an array of shape (height, width) or (height, width, 1-4 channels)");
  const py::array pixels = py::array::ensure(image, py::array::c_style);
  otvec::PixelView view;
  view.data = pixels.data();
  view.height = static_cast<int>(pixels.shape(0));
  view.width = static_cast<int>(pixels.shape(1));
  view.channels = pixels.ndim() == 3 ? static_cast<int>(pixels.shape(2)) : 1;
  view.bits = bits;
  if (pixels.shape(0) > INT32_MAX || pixels.shape(1) > INT32_MAX) throw py::value_error(name + ": the image is too large");
  return run_pipeline(args, name, [&](const otvec::VectorizeOptions& vo) { return otvec::vectorize_pixels(view, vo, name); });
}

Result reconstruct_points(const py::array_t<double, py::array::c_style | py::array::forcecast>& points,
                          const std::optional<py::array_t<double, py::array::c_style | py::array::forcecast>>& masses,
                          const std::string& name, const py::dict& kwargs) {
  const std::vector<std::string> args = to_arguments(kwargs, "reconstruct");
  if (points.ndim() != 2 || points.shape(1) != 2) throw py::value_error(name + ": expected points of shape (n, 2)");
  const size_t n = static_cast<size_t>(points.shape(0));
  if (n == 0) throw py::value_error("cannot read '" + name + "': no points in it");
  if (masses && (masses->ndim() != 1 || static_cast<size_t>(masses->shape(0)) != n))
    throw py::value_error(name + ": expected one mass a point, of shape (" + std::to_string(n) + ",)");
  Settings probe;
  try {
    probe = otvec_cli::parse_settings(args);
  } catch (const Failure& f) {
    throw py::value_error(f.message);
  }
  otvec::PointReservoir kept(probe.max_points, probe.seed);  // the subset the CLI keeps of a file
  auto p = points.unchecked<2>();
  for (size_t i = 0; i < n; ++i) {
    otvec::WeightedPoint w;
    w.x = p(i, 0);
    w.y = p(i, 1);
    if (masses) w.mass = masses->at(i);
    if (!std::isfinite(w.x) || !std::isfinite(w.y))
      throw py::value_error("cannot read '" + name + "': point " + std::to_string(i) + " is not finite");
    if (!(w.mass > 0 && std::isfinite(w.mass)))
      throw py::value_error("cannot read '" + name + "': the mass of point " + std::to_string(i) + " is not a finite number > 0");
    kept.offer(w);
  }
  otvec::PointSet set;
  set.points = kept.take();
  return run_pipeline(args, name, [&](const otvec::VectorizeOptions& vo) { return otvec::vectorize_points(std::move(set), vo, name); });
}

} // namespace

PYBIND11_MODULE(_otvec, m) {
  m.doc() = "otvec's pipeline: images and point sets to line art (use the otvec package)";
  m.attr("__version__") = OTVEC_VERSION_STRING;
  m.def("option_names", [] { return std::vector<std::string>(module_options().begin(), module_options().end()); },
        "The options vectorize() and reconstruct() take (the command line's, '-' as '_').");
  m.def("flag_names", [] {
    std::vector<std::string> out;
    for (const std::string& n : otvec_cli::option_names(true))
      if (module_options().count(n)) out.push_back(n);
    return out;
  }, "The options that are flags (no value).");
  m.def("check_options", [](const py::dict& kwargs) {
    try {
      otvec_cli::parse_settings(to_arguments(kwargs, "vectorize"));
    } catch (const Failure& f) {
      throw py::value_error(f.message);
    }
  }, py::arg("options"), "Raises TypeError or ValueError as vectorize() would for these options.");
  m.def("vectorize_path", &vectorize_path, py::arg("path"), py::arg("options"));
  m.def("vectorize_encoded", &vectorize_encoded, py::arg("data"), py::arg("name"), py::arg("options"));
  m.def("vectorize_array", &vectorize_array, py::arg("image"), py::arg("name"), py::arg("options"));
  m.def("reconstruct_points", &reconstruct_points, py::arg("points"), py::arg("masses"), py::arg("name"), py::arg("options"));

  py::class_<Result>(m, "Result", "What otvec made of one input: polylines, widths, isolated vertices, costs, stats.")
      .def_property_readonly("polylines", &Result::polylines,
                             "list of (k, 2) float arrays, one a chain of edges (a closed one ends at its first point)")
      .def_property_readonly("widths", &Result::widths, "the stroke width of each polyline, input units")
      .def_property_readonly("curves", &Result::curves,
                             "the polylines as cubic Bezier pieces: one (k, 4, 2) array a polyline, rows start, "
                             "control, control, end (empty with curves='off')")
      .def_property_readonly("curve_corners", &Result::curve_corners, "whether each piece ends at a corner")
      .def_property_readonly("closed", &Result::closed, "whether each polyline is closed")
      .def_property_readonly("vertices", &Result::vertices, "(n, 2) vertex positions")
      .def_property_readonly("edges", &Result::edges, "(e, 2) vertex indices of the kept edges")
      .def_property_readonly("isolated", &Result::isolated, "(m, 3) isolated vertices: x, y, mass")
      .def_property_readonly("outlines", &Result::outlines,
                             "the filled areas: list of (k, 2) float arrays, each a closed outline (not repeating its "
                             "first point), filled by the even-odd rule (holes are outlines too)")
      .def_property_readonly("cost", &Result::cost, "total transport cost")
      .def_property_readonly("normal_cost", &Result::normal_cost)
      .def_property_readonly("tangential_cost", &Result::tangential_cost)
      .def_property_readonly("warnings", &Result::warnings, "what the user should know, each naming the input")
      .def_property_readonly("levels", &Result::levels, "with levels=[...]: the result at each vertex count")
      .def_property_readonly("level_counts", &Result::level_counts)
      .def_property_readonly("stats", [](const Result& r) { return py::module_::import("json").attr("loads")(r.stats_json()); },
                             "the statistics the command line's --stats writes, as a dict")
      .def("stats_json", &Result::stats_json, "the same as JSON text")
      .def("to_svg", [](const Result& r) { return r.to_text("svg"); }, "the SVG the command line writes, as text")
      .def("to_json", [](const Result& r) { return r.to_text("json"); }, "the JSON the command line writes, as text")
      .def("to_pdf", [](const Result& r, const std::string& path) { r.save(path, "pdf"); }, py::arg("path"),
           "write a PDF, atomically")
      .def("to_bytes", &Result::to_bytes, py::arg("format"), "the bytes of the result in a format (svg pdf ps eps png txt json dxf)")
      .def("to_text", &Result::to_text, py::arg("format"))
      .def("save", &Result::save, py::arg("path"), py::arg("format") = "",
           "write the file (format from the extension unless given), atomically")
      .def("__repr__", &Result::repr);
}
