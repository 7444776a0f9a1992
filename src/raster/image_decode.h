#pragma once
// An encoded image's pixels, as cv::imdecode(bytes, IMREAD_UNCHANGED | IMREAD_ANYDEPTH) gives them.

#include <opencv2/core.hpp>

#include <cstdint>
#include <string>
#include <vector>

namespace otvec::detail {

//! The decoded image (empty when the bytes are no image, or a corrupt one): PNG and JPEG read
//! here with libpng and libjpeg, every other format by OpenCV's image codecs, loaded at their
//! first use. Throws cv::Exception where OpenCV does, IoError when its codecs cannot be loaded.
//! `warning`, when given, says what the user should know of a damaged file that still decodes
//! (a JPEG cut short: its missing part reads as gray).
cv::Mat decode_image(const std::vector<uint8_t>& bytes, std::string* warning = nullptr);

//! Whether the bytes start with the PNG signature.
bool is_png(const std::vector<uint8_t>& bytes);

//! The PNG's pixels exactly as OpenCV's PNG decoder gives them (empty when libpng fails on it).
cv::Mat decode_png(const std::vector<uint8_t>& bytes);

//! Whether the bytes start with a JPEG's start-of-image marker.
bool is_jpeg(const std::vector<uint8_t>& bytes);

//! The JPEG's pixels into img exactly as OpenCV's JPEG decoder gives them; false (for OpenCV to
//! read it) when libjpeg fails or warns on it, or it is CMYK or motion JPEG.
//! With `warnings` given, a JPEG that decodes with warnings (corrupt data libjpeg went on
//! past, a file cut short) is kept, and their number is set.
bool decode_jpeg(const std::vector<uint8_t>& bytes, cv::Mat& img, int* warnings = nullptr);

} // namespace otvec::detail
