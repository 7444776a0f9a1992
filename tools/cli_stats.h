#pragma once
// The statistics of one run (--stats): counts, costs, the seconds of each stage, the engine's
// counters and the options as used.
#include "cli_options.h"

#include <nlohmann/json.hpp>

#include <string>

namespace otvec_cli {

//! The statistics of the run of `input` that gave `v`, with the export's and the whole run's seconds.
nlohmann::ordered_json stats_json(const Settings& s, const std::string& input, const otvec::VectorizeResult& v,
                                  double seconds_export, double seconds_total);

} // namespace otvec_cli
