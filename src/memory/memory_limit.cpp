#include "otvec/memory_limit.h"

#include <sys/resource.h>
#include <unistd.h>

#include <algorithm>
#include <fstream>
#include <string>

namespace otvec {
namespace {

// A limit from a cgroup file ("max" or a missing file: none).
uint64_t cgroup_limit(const char* file) {
  std::ifstream in(file);
  std::string s;
  if (!(in >> s) || s == "max") return UINT64_MAX;
  try {
    return std::stoull(s);
  } catch (const std::exception&) {
    return UINT64_MAX;
  }
}

uint64_t rlimit_of(int what) {
  rlimit r{};
  if (getrlimit(what, &r) != 0 || r.rlim_cur == RLIM_INFINITY) return UINT64_MAX;
  return r.rlim_cur;
}

} // namespace

uint64_t default_memory_limit() {
  const long pages = sysconf(_SC_PHYS_PAGES), page = sysconf(_SC_PAGESIZE);
  uint64_t m = pages > 0 && page > 0 ? static_cast<uint64_t>(pages) * static_cast<uint64_t>(page) : UINT64_MAX;
  m = std::min({m, cgroup_limit("/sys/fs/cgroup/memory.max"), cgroup_limit("/sys/fs/cgroup/memory/memory.limit_in_bytes"),
                rlimit_of(RLIMIT_AS), rlimit_of(RLIMIT_DATA)});
  return m == UINT64_MAX ? uint64_t{1} << 32 : m / 2;
}

} // namespace otvec
