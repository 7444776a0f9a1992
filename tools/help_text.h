#pragma once
// Help text fitted to a terminal: long lines wrapped at word boundaries, each continuation
// indented to where its line's description starts.
#include <string>

namespace otvec_cli {

// `text` with every line longer than `width` wrapped; an option's description goes on under itself.
std::string wrap_help(const std::string& text, size_t width = 80);

} // namespace otvec_cli
