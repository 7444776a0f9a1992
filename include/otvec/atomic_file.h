#pragma once
//! \file atomic_file.h
//! Writing a whole file so that a failure leaves nothing behind and no other file is touched.

#include <string>
#include <string_view>

namespace otvec {

//! \brief Writes `bytes` to `path`. A regular file (or a new one) is written to a temporary
//! file beside it, created exclusively (never through a planted link), given the old file's
//! mode (a new one: 0666 less the umask), flushed, and renamed into place; a file with more
//! than one hard link is rewritten in place, so that every link sees the new content; a device
//! or a pipe (/dev/null, /dev/stdout, a FIFO) is written in place. Every write, flush and close
//! is checked.
//! \throw IoError naming `path` and the reason (a full disk, no folder, no permission)
void write_file_atomically(const std::string& path, std::string_view bytes);

//! Removes the temporary files of writes still under way (async-signal-safe: for Ctrl-C handlers).
void remove_partial_outputs() noexcept;

} // namespace otvec
