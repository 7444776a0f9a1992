#pragma once
// What the otvec command line and its compare subcommand share: exit codes, the error that
// carries one, and the front-end options both read alike.
#include "otvec/raster.h"

#include <stdexcept>
#include <string>
#include <string_view>

namespace otvec_cli {

//! Exit codes: success, usage error, bad input, output failure.
enum Exit { kOk = 0, kUsage = 1, kBadInput = 2, kOutput = 3 };

//! An error that already knows its exit code and message.
struct Failure {
  int code;
  std::string message;
};

//! A piece of user text fit for a message: control bytes escaped as \xNN, and cut to `max`
//! bytes with "..." (a bad token can be megabytes long).
inline std::string printable(std::string_view text, size_t max = 4000) {
  std::string out;
  for (size_t i = 0; i < text.size() && out.size() < max; ++i) {
    const unsigned char c = static_cast<unsigned char>(text[i]);
    if (c == '\n' || (c >= 0x20 && c != 0x7f)) {
      out += static_cast<char>(c);
    } else {
      static const char* hex = "0123456789abcdef";
      out += "\\x";
      out += hex[c >> 4];
      out += hex[c & 15];
    }
  }
  if (out.size() >= max && text.size() > max) out += "...";
  return out;
}

//! Sets the ink polarity and the threshold (`otsu`, `none` or a number in [0, 1]) of `o`.
//! \throw Failure with kUsage for a threshold that is none of these
inline void set_polarity_and_threshold(bool invert, bool no_invert, const std::string& threshold,
                                       otvec::RasterOptions& o) {
  if (invert) o.polarity = otvec::Polarity::LightInk;
  if (no_invert) o.polarity = otvec::Polarity::DarkInk;
  if (threshold == "otsu") {
    o.threshold_kind = otvec::ThresholdKind::Otsu;
  } else if (threshold == "none") {
    o.threshold_kind = otvec::ThresholdKind::None;
  } else {
    o.threshold_kind = otvec::ThresholdKind::Value;
    try {
      size_t used = 0;
      o.threshold = std::stod(threshold, &used);
      if (used != threshold.size()) throw std::invalid_argument("trailing");
    } catch (const std::exception&) {
      throw Failure{kUsage, "--threshold '" + printable(threshold, 40) + "': expected a number in [0, 1], otsu or none"};
    }
    if (!(o.threshold >= 0 && o.threshold <= 1)) throw Failure{kUsage, "--threshold must be in [0, 1]"};
  }
}

} // namespace otvec_cli
