// libFuzzer target: the command line's argument parsing on any words (the bytes split at NUL
// and newline bytes). Parsing reads no input and writes no file; it must return an exit code or
// a plan, never crash, and a plan's values must be the checked ones.
#include "cli_options.h"

#include <cmath>
#include <cstdint>
#include <cstdlib>
#include <sstream>
#include <string>
#include <vector>

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  std::vector<std::string> words{"otvec"};
  std::string word;
  for (size_t i = 0; i < size; ++i) {
    const char c = static_cast<char>(data[i]);
    if (c == '\0' || c == '\n') {
      words.push_back(word);
      word.clear();
    } else {
      word += c;
    }
  }
  words.push_back(word);
  if (words.size() > 64) return 0;
  std::vector<const char*> argv;
  for (const std::string& w : words) argv.push_back(w.c_str());
  otvec_cli::Command command;
  std::ostringstream out, err;
  const int code = otvec_cli::parse_command_line(static_cast<int>(argv.size()), argv.data(), command, out, err);
  if (code >= 0) {
    if (code > 3) std::abort();
    return 0;
  }
  const otvec_cli::Settings& s = command.settings;
  if (!(s.scale > 0 && s.scale <= 1) || !(s.dpi > 0) || s.threads > 256) std::abort();
  if (s.tolerance != -1 && !(s.tolerance >= 0 && std::isfinite(s.tolerance))) std::abort();
  if (command.jobs.empty()) std::abort();
  (void)otvec_cli::vectorize_options(s);
  (void)otvec_cli::export_options(s);
  return 0;
}
