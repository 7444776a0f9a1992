#pragma once
//! \file errors.h
//! Exceptions thrown by otvec: every message names the input or output concerned.

#include <stdexcept>
#include <string>

namespace otvec {

//! Bad input data (a malformed point file, an unreadable image, a bad option value).
class InvalidInput : public std::runtime_error {
public:
  using std::runtime_error::runtime_error;
};

//! A file could not be opened, read or written.
class IoError : public std::runtime_error {
public:
  using std::runtime_error::runtime_error;
};

} // namespace otvec
