#pragma once
//! \file memory_limit.h
//! How much memory otvec lets one input take before it refuses it with a message.

#include <cstdint>

namespace otvec {

//! The default limit, bytes: half of the least of the physical memory, the cgroup's memory limit
//! (v2 memory.max or v1 memory.limit_in_bytes) and the address-space and data ulimits.
uint64_t default_memory_limit();

} // namespace otvec
