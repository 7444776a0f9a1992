#pragma once
// What the otvec command line and its compare subcommand share: exit codes, the error that
// carries one, and the front-end options both read alike.
#include "otvec/raster.h"

#include <stdexcept>
#include <string>

namespace otvec_cli {

//! Exit codes: success, usage error, bad input, output failure.
enum Exit { kOk = 0, kUsage = 1, kBadInput = 2, kOutput = 3 };

//! An error that already knows its exit code and message.
struct Failure {
  int code;
  std::string message;
};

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
      throw Failure{kUsage, "--threshold '" + threshold + "': expected a number in [0, 1], otsu or none"};
    }
    if (!(o.threshold >= 0 && o.threshold <= 1)) throw Failure{kUsage, "--threshold must be in [0, 1]"};
  }
}

} // namespace otvec_cli
