// Points from pixels already in memory (a caller's buffer, such as a numpy array).
#include "otvec/errors.h"
#include "otvec/raster.h"
#include "raster/points_from_image.h"

#include <opencv2/imgproc.hpp>

#include <cstring>

namespace otvec {

RasterPoints pixel_points(const PixelView& view, const std::string& name, const RasterOptions& opt) {
  detail::check_raster_options(opt);
  auto bad = [&](const std::string& what) { throw InvalidInput("cannot read '" + name + "': " + what); };
  if (view.width <= 0 || view.height <= 0) bad("the image has zero size");
  if (view.channels < 1 || view.channels > 4) bad("expected 1 (gray), 2 (gray, alpha), 3 (RGB) or 4 (RGBA) channels, not " + std::to_string(view.channels));
  if (view.bits != 8 && view.bits != 16) bad("expected 8 or 16 bits a channel, not " + std::to_string(view.bits));
  if (!view.data) bad("no pixel data");
  if (static_cast<uint64_t>(view.height) > opt.max_pixels / static_cast<uint64_t>(view.width))
    bad("the image is " + std::to_string(view.width) + " x " + std::to_string(view.height) + " pixels, over the limit of " +
        std::to_string(opt.max_pixels) + " (raise it with --max-pixels)");
  const size_t packed = static_cast<size_t>(view.width) * view.channels * (view.bits / 8);
  const size_t stride = view.row_bytes ? view.row_bytes : packed;
  if (stride < packed) bad("a row of " + std::to_string(stride) + " bytes is shorter than its pixels");
  const int type = CV_MAKETYPE(view.bits == 8 ? CV_8U : CV_16U, view.channels);
  // A copy: the caller's buffer is not held, and OpenCV's order (BGR) is made from RGB.
  cv::Mat img(view.height, view.width, type);
  for (int r = 0; r < view.height; ++r)
    std::memcpy(img.ptr(r), static_cast<const unsigned char*>(view.data) + r * stride, packed);
  if (view.channels == 3) cv::cvtColor(img, img, cv::COLOR_RGB2BGR);
  else if (view.channels == 4) cv::cvtColor(img, img, cv::COLOR_RGBA2BGRA);
  return detail::points_from_image(std::move(img), "", name, opt);
}

} // namespace otvec
