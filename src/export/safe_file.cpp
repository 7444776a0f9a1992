// Writing through a temporary file beside the target.
#include "export/safe_file.h"

#include "otvec/errors.h"
#include "otvec/export.h"

#include <unistd.h>

#include <array>
#include <atomic>
#include <cerrno>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <random>

namespace otvec::detail {
namespace {

// Temporary files being written, for remove_pending_temporaries (fixed slots: signal-safe).
constexpr int kSlots = 64;
std::array<std::array<char, 4096>, kSlots> g_pending{};
std::array<std::atomic<bool>, kSlots> g_busy{};

int claim(const std::string& temp) {
  for (int i = 0; i < kSlots; ++i) {
    bool expected = false;
    if (g_busy[i].compare_exchange_strong(expected, true)) {
      std::snprintf(g_pending[i].data(), g_pending[i].size(), "%s", temp.c_str());
      return i;
    }
  }
  return -1;
}
void release(int slot) {
  if (slot >= 0) g_busy[slot] = false;
}

} // namespace

void write_atomically(const std::string& path, const std::function<void(const std::string&)>& write) {
  namespace fs = std::filesystem;
  std::error_code ec;
  if (fs::is_directory(path, ec)) throw IoError("cannot write '" + path + "': it is a folder");
  // A device or a pipe (/dev/null, /dev/stdout, a FIFO) is written in place: renaming a file
  // over it would replace it.
  const fs::file_status st = fs::status(path, ec);
  if (!ec && fs::exists(st) && !fs::is_regular_file(st)) {
    try {
      write(path);
    } catch (const std::exception& e) {
      throw IoError("cannot write '" + path + "': " + e.what());
    }
    return;
  }
  const fs::path target(path);
  const fs::path dir = target.has_parent_path() ? target.parent_path() : fs::path(".");
  if (!fs::is_directory(dir, ec)) throw IoError("cannot write '" + path + "': no folder '" + dir.string() + "'");
  std::random_device rd;
  std::string name(1, '.');
  name += target.filename().string();
  name += ".otvec-";
  name += std::to_string(rd() % 1000000);
  name += ".tmp";
  const std::string temp = (dir / name).string();
  const int slot = claim(temp);
  try {
    write(temp);
  } catch (const std::exception& e) {
    std::remove(temp.c_str());
    release(slot);
    throw IoError("cannot write '" + path + "': " + e.what());
  }
  if (std::rename(temp.c_str(), path.c_str()) != 0) {
    const std::string why = std::strerror(errno);
    std::remove(temp.c_str());
    release(slot);
    throw IoError("cannot write '" + path + "': " + why);
  }
  release(slot);
}

void remove_pending_temporaries() noexcept {
  for (int i = 0; i < kSlots; ++i)
    if (g_busy[i]) ::unlink(g_pending[i].data());
}

} // namespace otvec::detail

namespace otvec {
void remove_partial_outputs() noexcept { detail::remove_pending_temporaries(); }
} // namespace otvec
