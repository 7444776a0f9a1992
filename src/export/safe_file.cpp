// Writing a whole file through an exclusively created temporary one renamed into place.
#include "otvec/atomic_file.h"

#include "otvec/errors.h"

#include <fcntl.h>
#include <sys/stat.h>
#include <unistd.h>

#include <array>
#include <atomic>
#include <cerrno>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <filesystem>

namespace otvec {
namespace {

// Temporary files being written, for remove_partial_outputs (fixed slots: signal-safe).
constexpr int kSlots = 64;
std::array<std::array<char, 4096>, kSlots> g_pending{};
std::array<std::atomic<bool>, kSlots> g_busy{};

int claim(const std::string& temp) {
  if (temp.size() >= g_pending[0].size()) return -1;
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

[[noreturn]] void fail(const std::string& path, const std::string& why) {
  throw IoError("cannot write '" + path + "': " + why);
}

// Writes all of `bytes` to fd; false (errno set) on any short or failed write.
bool write_all(int fd, std::string_view bytes) {
  size_t done = 0;
  while (done < bytes.size()) {
    const ssize_t n = ::write(fd, bytes.data() + done, bytes.size() - done);
    if (n < 0 && errno == EINTR) continue;
    if (n <= 0) {
      if (n == 0) errno = EIO;
      return false;
    }
    done += static_cast<size_t>(n);
  }
  return true;
}

mode_t new_file_mode() {
  const mode_t mask = ::umask(0);
  ::umask(mask);
  return 0666 & ~mask;
}

// A device, pipe or multiply linked file: written in place (O_NOFOLLOW is not asked: the user
// named it, and /dev/stdout is a link).
void write_in_place(const std::string& path, std::string_view bytes, bool truncate) {
  const int fd = ::open(path.c_str(), O_WRONLY | O_CLOEXEC | (truncate ? O_TRUNC : 0));
  if (fd < 0) fail(path, std::strerror(errno));
  const bool ok = write_all(fd, bytes);
  const int err = errno;
  if (::close(fd) != 0 && ok) fail(path, std::strerror(errno));
  if (!ok) fail(path, std::strerror(err));
}

} // namespace

void write_file_atomically(const std::string& path, std::string_view bytes) {
  namespace fs = std::filesystem;
  if (path.empty()) fail(path, "empty file name");
  struct stat st {};
  const bool exists = ::stat(path.c_str(), &st) == 0;
  if (exists && S_ISDIR(st.st_mode)) fail(path, "it is a folder");
  if (exists && !S_ISREG(st.st_mode)) return write_in_place(path, bytes, false);
  // Hard links share the inode: rewrite it, so that all of them see the new content.
  if (exists && st.st_nlink > 1) return write_in_place(path, bytes, true);
  const fs::path target(path);
  const fs::path dir = target.has_parent_path() ? target.parent_path() : fs::path(".");
  std::error_code ec;
  if (!fs::is_directory(dir, ec)) fail(path, "no folder '" + dir.string() + "'");
  // mkstemps opens O_CREAT | O_EXCL: a link planted at the name makes it pick another name.
  std::string name = ".";  // (a GCC 12 -Wrestrict false positive on "." + string)
  name += target.filename().string();
  name += ".otvec-XXXXXX.tmp";
  std::string temp = (dir / name).string();
  const int fd = ::mkstemps(temp.data(), 4);
  if (fd < 0) fail(path, std::strerror(errno));
  const int slot = claim(temp);
  auto give_up = [&](const std::string& why) {
    ::close(fd);
    ::unlink(temp.c_str());
    release(slot);
    fail(path, why);
  };
  if (::fchmod(fd, exists ? (st.st_mode & 07777) : new_file_mode()) != 0) give_up(std::strerror(errno));
  if (!write_all(fd, bytes) || ::fsync(fd) != 0) give_up(errno == ENOSPC ? "no space left on the device" : std::strerror(errno));
  if (::close(fd) != 0) {
    const std::string why = std::strerror(errno);
    ::unlink(temp.c_str());
    release(slot);
    fail(path, why);
  }
  if (std::rename(temp.c_str(), path.c_str()) != 0) {
    const std::string why = std::strerror(errno);
    ::unlink(temp.c_str());
    release(slot);
    fail(path, why);
  }
  release(slot);
}

void remove_partial_outputs() noexcept {
  for (int i = 0; i < kSlots; ++i)
    if (g_busy[i]) ::unlink(g_pending[i].data());
}

} // namespace otvec
