#pragma once
// Standard input as an input: an image (by its first bytes) or a text point set.
#include "cli_options.h"

namespace otvec_cli {

//! Runs the pipeline on standard input, named "stdin": an encoded image when its first bytes are
//! an image's (read whole, within the memory limit), else a point set (streamed).
//! \throw otvec::IoError, otvec::InvalidInput as the pipeline does
otvec::VectorizeResult vectorize_stdin(const Settings& s, const otvec::VectorizeOptions& options);

} // namespace otvec_cli
