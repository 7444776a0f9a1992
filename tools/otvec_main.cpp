// otvec: the command line. Maps arguments onto the library's pipeline (vectorize.h), runs it
// for each input, writes the results, reports progress and statistics, and sets the exit code.
//
// Exit codes: 0 success, 1 usage error, 2 bad input, 3 output failure.
#include "cli_options.h"
#include "cli_stats.h"
#include "stdin_input.h"
#include "compare_command.h"
#include "otvec/cgal_baseline.h"
#include "otvec/errors.h"
#include "otvec/export.h"
#include "otvec/point_set.h"
#include "otvec/polylines.h"
#include "otvec/vectorize.h"

#include <nlohmann/json.hpp>

#include <unistd.h>

#include <algorithm>
#include <atomic>
#include <cerrno>
#include <chrono>
#include <csignal>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <iostream>
#include <mutex>
#include <thread>

namespace fs = std::filesystem;
using Clock = std::chrono::steady_clock;

namespace {

using namespace otvec_cli;

std::mutex g_err_mutex;
void say(const std::string& s) {
  std::lock_guard<std::mutex> lock(g_err_mutex);
  std::cerr << s << std::flush;
}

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

std::string with_level(const std::string& path, size_t level) {
  fs::path p(path);
  return (p.parent_path() / (p.stem().string() + "-" + std::to_string(level) + p.extension().string())).string();
}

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

nlohmann::ordered_json run_one(const Settings& s, const Job& job, bool show_bar) {
  const auto t0 = Clock::now();
  Progress progress;
  progress.enabled = show_bar;
  progress.name = job.input == "-" ? "stdin" : job.input;
  otvec::VectorizeOptions vo = vectorize_options(s);
  if (s.engine == "cgal") vo.reconstruct = otvec::reconstruct_with_cgal;
  if (show_bar) vo.engine.progress = [&](size_t done, size_t todo) { progress.bar(done, todo); };
  vo.stage = [&](const std::string& what) {
    if (what.find("reconstructing") != std::string::npos) progress.start = Clock::now();
    progress.stage(what + (what.find("reconstructing") != std::string::npos ? " with " + s.engine : ""));
  };
  otvec::VectorizeResult v;
  try {
    if (job.input == "-") {
      v = vectorize_stdin(s, vo);
    } else {
      v = otvec::vectorize_file(job.input, vo);
    }
  } catch (const otvec::IoError& e) {
    throw Failure{kBadInput, e.what()};
  } catch (const otvec::InvalidInput& e) {
    throw Failure{kBadInput, e.what()};
  }
  if (show_bar) say("\n");
  for (const std::string& w : v.warnings) say("otvec: warning: " + printable(w) + "\n");
  // Exporters.
  const otvec::ExportOptions xo = export_options(s);
  auto write_all = [&](const otvec::Reconstruction& r, size_t level) {
    otvec::ExportInput in{r, v.input, job.input, s.options_text};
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
  write_all(v.reconstruction.result, 0);
  for (size_t i = 0; i < v.reconstruction.levels.size(); ++i) write_all(v.reconstruction.levels[i], s.levels[i]);
  const auto t3 = Clock::now();
  auto secs = [](Clock::time_point a, Clock::time_point b) { return std::chrono::duration<double>(b - a).count(); };
  const otvec::Reconstruction& r = v.reconstruction.result;
  if (s.verbose)
    say(progress.name + ": " + std::to_string(v.input.points.size()) + " points -> " + std::to_string(r.vertices.size()) +
        " vertices, " + std::to_string(r.edges.size()) + " edges, cost " + std::to_string(r.cost) + ", " +
        std::to_string(secs(t0, t3)) + " s" + (v.inverted ? " (read as light ink on a dark page; --no-invert if not)" : "") + "\n");
  // The stages make the total: what lies between the library's stages and the writing (microseconds) is the export's.
  const double total = secs(t0, t3);
  if (s.stats.empty()) return {};  // (the statistics draw the paths again: only when asked)
  return stats_json(s, job.input, v, total - v.seconds_load - v.seconds_reconstruct - v.seconds_tidy - v.seconds_curves, total);
}

void on_signal(int sig) {
  otvec::remove_partial_outputs();
  std::signal(sig, SIG_DFL);
  std::raise(sig);
}

} // namespace

int main(int argc, char** argv) {
  if (argc > 1 && std::string(argv[1]) == "compare") return compare_main(argc - 1, argv + 1);
  Command command;
  if (const int code = parse_command_line(argc, argv, command, std::cout, std::cerr); code >= 0) return code;
  Settings& s = command.settings;
  const std::vector<Job>& jobs = command.jobs;
  if (!s.out_dir.empty()) {  // -O DIR is made when missing, as mkdir -p
    std::error_code ec;
    fs::create_directories(s.out_dir, ec);
    if (!fs::is_directory(s.out_dir)) {
      std::cerr << "otvec: -O '" << printable(s.out_dir, 200) << "': cannot make the folder"
                << (ec ? " (" + ec.message() + ")" : std::string()) << "\n";
      return kOutput;
    }
  }
  std::signal(SIGINT, on_signal);
  std::signal(SIGTERM, on_signal);

  const unsigned cores = std::max(1u, std::thread::hardware_concurrency());
  const size_t workers = std::min(jobs.size(), static_cast<size_t>(s.jobs > 0 ? s.jobs : static_cast<int>(cores)));
  if (s.threads == 0) s.threads = std::max<unsigned>(1, cores / static_cast<unsigned>(std::max<size_t>(1, workers)));
  const bool tty = isatty(2) && !s.quiet;
  std::vector<nlohmann::ordered_json> stats(jobs.size());
  std::vector<int> codes(jobs.size(), kOk);
  std::atomic<size_t> next{0}, finished{0};
  auto worker = [&]() {
    for (size_t i; (i = next++) < jobs.size();) {
      // With several inputs at once, a line as each ends (one at a time: its own progress bar).
      struct Report {
        bool on;
        size_t total;
        std::atomic<size_t>& finished;
        const std::string& input;
        ~Report() {
          if (on) say("otvec: [" + std::to_string(++finished) + "/" + std::to_string(total) + "] " + printable(input) + "\n");
        }
      } report{tty && workers > 1, jobs.size(), finished, jobs[i].input};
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
