// The library's version, from the CMake project.
#include "otvec/version.h"

#ifndef OTVEC_VERSION
#define OTVEC_VERSION "unknown"
#endif

namespace otvec {

const char* version() { return OTVEC_VERSION; }

} // namespace otvec
