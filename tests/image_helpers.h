#pragma once
// Temporary folders and images drawn with OpenCV for the tests.

#include "otvec/raster.h"

#include <opencv2/core.hpp>

#include <filesystem>
#include <string>

namespace otvec::test {

//! A fresh temporary folder, removed with the object.
class TempDir {
public:
  TempDir();
  ~TempDir();
  std::string path(const std::string& name) const { return (dir_ / name).string(); }
  const std::filesystem::path& dir() const { return dir_; }

private:
  std::filesystem::path dir_;
};

//! The pixels of an 8-bit OpenCV image (gray, or 3 or 4 channels as they are stored) as the
//! pipeline reads pixels in memory; the image must outlive the view.
PixelView pixel_view(const cv::Mat& img);

//! Writes an image with OpenCV; returns the path.
std::string write_image(const TempDir& dir, const std::string& name, const cv::Mat& img);

//! A white page with black lines through the given corners, closed, of the given thickness.
cv::Mat draw_polygon(int w, int h, const std::vector<cv::Point>& corners, int thickness);

} // namespace otvec::test
