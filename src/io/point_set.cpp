// Reading and writing text point sets.
#include "otvec/point_set.h"

#include "otvec/errors.h"

#include <charconv>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <random>
#include <fstream>
#include <iomanip>
#include <istream>
#include <ostream>

namespace otvec {

double PointSet::total_mass() const {
  double m = 0;
  for (const WeightedPoint& p : points) m += p.mass;
  return m;
}

namespace {

bool is_separator(char c) { return c == ' ' || c == '\t' || c == ',' || c == '\r'; }

// Splits a line into at most 4 fields; returns the number found (4 means "too many").
int split_fields(std::string_view line, std::string_view fields[4]) {
  int n = 0;
  size_t i = 0;
  while (i < line.size()) {
    while (i < line.size() && is_separator(line[i])) ++i;
    if (i >= line.size()) break;
    size_t j = i;
    while (j < line.size() && !is_separator(line[j])) ++j;
    if (n == 4) return 4;
    fields[n++] = line.substr(i, j - i);
    i = j;
  }
  return n;
}

[[noreturn]] void fail(const std::string& name, size_t line_no, const std::string& what) {
  throw InvalidInput("cannot read '" + name + "': line " + std::to_string(line_no) + ": " + what);
}

// A token for a message: at most 40 bytes, control bytes escaped.
std::string shown(std::string_view f) {
  std::string out;
  for (size_t i = 0; i < f.size() && i < 40; ++i) {
    const unsigned char c = static_cast<unsigned char>(f[i]);
    if (c >= 0x20 && c < 0x7f) {
      out += static_cast<char>(c);
    } else {
      char buf[5];
      std::snprintf(buf, sizeof buf, "\\x%02x", c);
      out += buf;
    }
  }
  if (f.size() > 40) out += "... (" + std::to_string(f.size()) + " bytes)";
  return out;
}

double parse_number(std::string_view f, const std::string& name, size_t line_no, const char* what) {
  double v = 0;
  const char* b = f.data();
  const char* e = f.data() + f.size();
  if (b != e && *b == '+') ++b;
  auto [ptr, ec] = std::from_chars(b, e, v);
  if (ec == std::errc::result_out_of_range) fail(name, line_no, std::string(what) + " '" + shown(f) + "' is out of range");
  if (ec != std::errc() || ptr != e)
    fail(name, line_no, std::string(what) + " '" + shown(f) + "' is not a number");
  if (!std::isfinite(v)) fail(name, line_no, std::string(what) + " '" + shown(f) + "' is not finite");
  return v;
}

} // namespace

PointReservoir::PointReservoir(size_t max_points, uint64_t seed) : max_(max_points), rng_(seed) {}

void PointReservoir::offer(const WeightedPoint& p) {
  // Algorithm R: a uniform subset, streamed.
  ++seen_;
  if (max_ == 0 || kept_.size() < max_) {
    kept_.push_back(p);
  } else {
    const size_t j = std::uniform_int_distribution<size_t>(0, seen_ - 1)(rng_);
    if (j < max_) kept_[j] = p;
  }
}

PointSet read_point_set(std::istream& in, const std::string& name, size_t max_points, uint64_t seed) {
  PointSet set;
  std::string line;
  size_t line_no = 0;
  PointReservoir kept(max_points, seed);
  while (std::getline(in, line)) {
    ++line_no;
    std::string_view view(line);
    if (size_t hash = view.find('#'); hash != std::string_view::npos) view = view.substr(0, hash);
    std::string_view fields[4];
    int n = split_fields(view, fields);
    if (n == 0) continue;
    if (n == 1) fail(name, line_no, "missing coordinate (expected 'x y' or 'x y mass')");
    if (n == 4) fail(name, line_no, "too many fields (expected 'x y' or 'x y mass')");
    WeightedPoint p;
    p.x = parse_number(fields[0], name, line_no, "x");
    p.y = parse_number(fields[1], name, line_no, "y");
    if (n == 3) {
      p.mass = parse_number(fields[2], name, line_no, "mass");
      if (!(p.mass > 0)) fail(name, line_no, "mass " + shown(fields[2]) + " is not positive");
    }
    kept.offer(p);
  }
  if (in.bad()) throw IoError("cannot read '" + name + "': read error");
  set.points = kept.take();
  if (set.points.empty()) throw InvalidInput("cannot read '" + name + "': no points in it");
  return set;
}

PointSet read_point_set_file(const std::string& path, size_t max_points, uint64_t seed) {
  std::error_code ec;
  if (std::filesystem::is_directory(path, ec)) throw IoError("cannot read '" + path + "': it is a folder");
  std::ifstream in(path);
  if (!in) throw IoError("cannot open '" + path + "': no such file or not readable");
  return read_point_set(in, path, max_points, seed);
}

void write_point_set(std::ostream& out, const PointSet& set) {
  out << std::setprecision(17);
  for (const WeightedPoint& p : set.points) out << p.x << ' ' << p.y << ' ' << p.mass << '\n';
}

} // namespace otvec
