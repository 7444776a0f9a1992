// Standard input as an input (see stdin_input.h).
#include "stdin_input.h"

#include "otvec/errors.h"
#include "otvec/memory_limit.h"

#include <chrono>
#include <iostream>
#include <streambuf>
#include <string>

namespace otvec_cli {
namespace {

// A stream buffer that gives back the bytes already read, then the rest of another.
class PrefixBuffer : public std::streambuf {
 public:
  PrefixBuffer(std::string prefix, std::streambuf* rest) : prefix_(std::move(prefix)), rest_(rest) {
    setg(prefix_.data(), prefix_.data(), prefix_.data() + prefix_.size());
  }

 protected:
  int_type underflow() override {
    if (gptr() < egptr()) return traits_type::to_int_type(*gptr());
    const std::streamsize n = rest_->sgetn(buffer_, sizeof buffer_);
    if (n <= 0) return traits_type::eof();
    setg(buffer_, buffer_, buffer_ + n);
    return traits_type::to_int_type(*gptr());
  }

 private:
  std::string prefix_;
  std::streambuf* rest_;
  char buffer_[1 << 16];
};

} // namespace

otvec::VectorizeResult vectorize_stdin(const Settings& s, const otvec::VectorizeOptions& options) {
  using Clock = std::chrono::steady_clock;
  const auto start = Clock::now();
  std::string head(16, '\0');
  std::cin.read(head.data(), static_cast<std::streamsize>(head.size()));
  head.resize(static_cast<size_t>(std::cin.gcount()));
  if (otvec::starts_as_image(std::vector<uint8_t>(head.begin(), head.end()))) {
    const uint64_t limit = options.max_memory > 0 ? options.max_memory : otvec::default_memory_limit();
    std::vector<uint8_t> bytes(head.begin(), head.end());
    std::vector<char> chunk(1 << 20);
    while (std::cin.read(chunk.data(), static_cast<std::streamsize>(chunk.size())) || std::cin.gcount() > 0) {
      bytes.insert(bytes.end(), chunk.begin(), chunk.begin() + std::cin.gcount());
      if (bytes.size() > limit)
        throw otvec::InvalidInput("cannot read 'stdin': the image is over the memory limit of " +
                                  std::to_string(limit >> 20) + " MB (raise it with --max-memory)");
    }
    if (std::cin.bad()) throw otvec::IoError("cannot read 'stdin': read error");
    return otvec::vectorize_image_bytes(bytes, options, "stdin");
  }
  PrefixBuffer buffer(head, std::cin.rdbuf());
  std::istream in(&buffer);
  otvec::PointSet points = otvec::read_point_set(in, "stdin", s.max_points, s.seed);
  const double load = std::chrono::duration<double>(Clock::now() - start).count();
  otvec::VectorizeResult v = otvec::vectorize_points(std::move(points), options, "stdin");
  v.seconds_load = load;
  return v;
}

} // namespace otvec_cli
