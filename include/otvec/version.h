#pragma once
//! \file version.h
//! The library's version.

namespace otvec {

//! The version of the library, "MAJOR.MINOR.PATCH".
const char* version();

} // namespace otvec
