#pragma once
// Writing a file through a temporary one renamed into place: no partial file on failure.

#include <functional>
#include <string>

namespace otvec::detail {

// Calls write(temp_path) and renames temp_path to path when it returns; removes the temporary
// file and throws IoError naming path when write throws or the rename fails.
void write_atomically(const std::string& path, const std::function<void(const std::string&)>& write);

// Removes every temporary file still being written (for a signal handler: async-signal-safe).
void remove_pending_temporaries() noexcept;

} // namespace otvec::detail
