#pragma once
// The pixel size an encoded image declares in its header, read without decoding it.

#include <cstdint>
#include <vector>

namespace otvec {

//! Width and height from the header of a PNG, JPEG, BMP, TIFF, WebP, PNM/PAM/PFM, Sun raster,
//! Radiance HDR, OpenEXR or JPEG 2000 file; false when the format is not one of them or the
//! header is cut short before the size.
bool image_header_size(const std::vector<uint8_t>& bytes, uint64_t& width, uint64_t& height);

//! True when the bytes begin as one of those formats does (its magic number): an image, whatever
//! the file is named.
bool has_image_signature(const std::vector<uint8_t>& head);

} // namespace otvec
