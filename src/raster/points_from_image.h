#pragma once
// The front end after decoding: pixels (as OpenCV holds them: BGR, BGRA, gray, gray + alpha;
// 8, 16 or 32-bit float) -> weighted points. An image file and a caller's pixel buffer both
// come here, so the same pixels give the same points.
#include "otvec/raster.h"

#include <opencv2/core.hpp>

#include <string>

namespace otvec::detail {

//! Throws InvalidInput for options out of range (a threshold outside [0, 1], ...).
void check_raster_options(const RasterOptions& options);

//! The points of decoded pixels; `warning` (may be empty) is the decoder's, named in the result.
RasterPoints points_from_image(cv::Mat img, const std::string& warning, const std::string& name,
                               const RasterOptions& options);

} // namespace otvec::detail
