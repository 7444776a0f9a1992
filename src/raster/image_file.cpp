// Reading an image file's bytes within a memory limit.
#include "raster/image_file.h"

#include "otvec/errors.h"
#include "raster/image_header.h"

#include <fcntl.h>
#include <sys/stat.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <cstring>

namespace otvec::detail {
namespace {

constexpr size_t kSniff = 64 * 1024;

std::string megabytes(uint64_t bytes) { return std::to_string((bytes + (1 << 20) - 1) >> 20) + " MB"; }

struct Fd {
  int fd;
  ~Fd() { ::close(fd); }
};

} // namespace

std::vector<uint8_t> read_image_file(const std::string& path, uint64_t max_bytes) {
  const int fd = ::open(path.c_str(), O_RDONLY | O_CLOEXEC);
  if (fd < 0) {
    if (errno == ENOENT) throw IoError("cannot open '" + path + "': no such file");
    throw IoError("cannot open '" + path + "': " + std::strerror(errno));
  }
  Fd guard{fd};
  struct stat st {};
  if (::fstat(fd, &st) != 0) throw IoError("cannot read '" + path + "': " + std::strerror(errno));
  if (S_ISDIR(st.st_mode)) throw IoError("cannot read '" + path + "': it is a folder");
  const bool regular = S_ISREG(st.st_mode);
  if (regular && static_cast<uint64_t>(st.st_size) > max_bytes)
    throw InvalidInput(path + ": the file is " + megabytes(st.st_size) + ", over the memory limit of " +
                       megabytes(max_bytes) + " (raise it with --max-memory)");
  std::vector<uint8_t> bytes;
  if (regular) bytes.reserve(static_cast<size_t>(st.st_size) + 1);
  bool sniffed = false;
  for (;;) {
    const size_t at = bytes.size();
    size_t chunk = at < kSniff ? kSniff - at : std::min<uint64_t>(uint64_t{1} << 24, max_bytes + 1 - at);
    // A regular file: no more than its size and a byte to see its end, so the buffer stays the
    // file's size (16 MB chunks made it 17 MB for a 1 MB page); more only if it grew meanwhile.
    if (regular) {
      const uint64_t size = static_cast<uint64_t>(st.st_size);
      chunk = std::min<uint64_t>(chunk, at <= size ? size - at + 1 : kSniff);
    }
    bytes.resize(at + chunk);
    const ssize_t n = ::read(fd, bytes.data() + at, chunk);
    if (n < 0 && errno == EINTR) {
      bytes.resize(at);
      continue;
    }
    if (n < 0) throw IoError("cannot read '" + path + "': " + std::strerror(errno));
    bytes.resize(at + static_cast<size_t>(n));
    const bool end = n == 0;
    if (!sniffed && (end || bytes.size() >= kSniff)) {
      sniffed = true;
      uint64_t w = 0, h = 0;
      if (!bytes.empty() && !image_header_size(bytes, w, h) && !regular)
        throw InvalidInput(path + ": not an image (no image header in its first " + std::to_string(bytes.size()) +
                           " bytes)");
    }
    if (end) break;
    if (bytes.size() > max_bytes)
      throw InvalidInput(path + ": more than " + megabytes(max_bytes) + " of data, over the memory limit (raise it with --max-memory)");
  }
  return bytes;
}

} // namespace otvec::detail
