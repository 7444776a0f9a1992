#pragma once
// Large arrays on transparent huge pages: on this project's virtualized machines a 4 KB page
// fault costs some microseconds, so an array of tens of megabytes touched once pays more for
// its faults than for its use.

#include <cstddef>

namespace otvec {

//! The size of a transparent huge page on x86-64 Linux.
constexpr size_t kHugePage = size_t{2} << 20;

//! Advises the kernel to back the untouched memory [p, p + bytes) with huge pages (a hint).
void advise_huge_pages(void* p, size_t bytes);

//! Reserves room for n elements in a vector and advises huge pages for it (before it is touched).
template <class Vector>
void reserve_on_huge_pages(Vector& v, size_t n) {
  v.reserve(n);
  advise_huge_pages(v.data(), n * sizeof(typename Vector::value_type));
}

} // namespace otvec
