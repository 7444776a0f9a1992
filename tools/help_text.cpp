// Wrapping CLI11's help (which writes each description on one line, however long).
#include "help_text.h"

#include <sstream>

namespace otvec_cli {
namespace {

// Where the description of an option line starts: after the first run of two or more spaces
// that follows the option's name (0: a plain line, wrapped from its own indentation).
size_t description_column(const std::string& line) {
  const size_t lead = line.find_first_not_of(' ');
  if (lead == std::string::npos || lead == 0) return 0;
  const size_t gap = line.find("  ", lead);
  if (gap == std::string::npos) return lead;
  const size_t text = line.find_first_not_of(' ', gap);
  return text == std::string::npos ? lead : text;
}

} // namespace

std::string wrap_help(const std::string& text, size_t width) {
  std::istringstream in(text);
  std::string line, out;
  while (std::getline(in, line)) {
    if (line.size() <= width) {
      out += line + "\n";
      continue;
    }
    size_t indent = description_column(line);
    if (indent + 20 > width) indent = 8;
    std::string head = line.substr(0, indent), rest = line.substr(indent);
    std::string current = head;
    std::istringstream words(rest);
    std::string w;
    bool first = true;
    while (words >> w) {
      if (!first && current.size() + 1 + w.size() > width) {
        out += current + "\n";
        current = std::string(indent, ' ');
        first = true;
      }
      current += (first ? "" : " ") + w;
      first = false;
    }
    out += current + "\n";
  }
  return out;
}

} // namespace otvec_cli
