#pragma once
// OpenCV's large buffers on transparent huge pages (fewer page faults on big images).

namespace otvec {

//! Makes OpenCV put buffers of 4 MB and more on huge pages, from now on (once per process).
void use_huge_pages_for_images();

} // namespace otvec
