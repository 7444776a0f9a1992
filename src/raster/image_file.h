#pragma once
// An image file's bytes, read within a memory limit.

#include <cstdint>
#include <string>
#include <vector>

namespace otvec::detail {

// The bytes of the file at `path`. A regular file larger than `max_bytes` is refused before it
// is read; any other file (a device, a pipe) is read in chunks, refused as soon as its first
// 64 KiB hold no image header otvec knows (so /dev/zero is not read on) or its size passes
// `max_bytes`. Throws IoError for a missing or unreadable file, InvalidInput for a refusal.
std::vector<uint8_t> read_image_file(const std::string& path, uint64_t max_bytes);

} // namespace otvec::detail
