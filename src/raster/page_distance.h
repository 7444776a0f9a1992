#pragma once
// The distance from every ink pixel to the page: OpenCV's distanceTransform (L2, 5 x 5 mask),
// the same floats, without its whole-image integer buffer beside the result.

#include <opencv2/core.hpp>

namespace otvec::detail {

//! For an 8-bit mask (non-zero: ink), the CV_32F chamfer distance of every pixel to the nearest
//! zero pixel, equal to cv::distanceTransform(mask, d, cv::DIST_L2, cv::DIST_MASK_5).
cv::Mat page_distance(const cv::Mat& mask);

} // namespace otvec::detail
