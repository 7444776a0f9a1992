#include "image_helpers.h"

#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

#include <random>
#include <stdexcept>

namespace otvec::test {

PixelView pixel_view(const cv::Mat& img) {
  PixelView view;
  view.data = img.data;
  view.width = img.cols;
  view.height = img.rows;
  view.channels = img.channels();
  view.row_bytes = img.step;
  return view;
}

TempDir::TempDir() {
  std::random_device rd;
  dir_ = std::filesystem::temp_directory_path() / ("otvec-test-" + std::to_string(rd()) + std::to_string(rd()));
  std::filesystem::create_directories(dir_);
}

TempDir::~TempDir() {
  std::error_code ec;
  std::filesystem::permissions(dir_, std::filesystem::perms::owner_all, ec);
  std::filesystem::remove_all(dir_, ec);
}

std::string write_image(const TempDir& dir, const std::string& name, const cv::Mat& img) {
  const std::string p = dir.path(name);
  if (!cv::imwrite(p, img)) throw std::runtime_error("cannot write test image " + p);
  return p;
}

cv::Mat draw_polygon(int w, int h, const std::vector<cv::Point>& corners, int thickness) {
  cv::Mat img(h, w, CV_8UC1, cv::Scalar(255));
  std::vector<std::vector<cv::Point>> polys{corners};
  cv::polylines(img, polys, true, cv::Scalar(0), thickness, cv::LINE_8);
  return img;
}

} // namespace otvec::test
