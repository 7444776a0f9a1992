// Ink masks from rendered SVG (librsvg through cairo) and their fidelity scores (OpenCV
// distance transforms).
#include "otvec/ink_compare.h"

#include "otvec/errors.h"

#include <cairo.h>
#include <librsvg/rsvg.h>
#include <opencv2/imgproc.hpp>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <limits>
#include <memory>

namespace otvec {

InkMask render_svg_ink(const std::string& path, int width, int height) {
  std::error_code ec;
  if (!std::filesystem::exists(path, ec)) throw IoError("cannot open '" + path + "': no such file");
  if (std::filesystem::is_directory(path, ec)) throw IoError("cannot read '" + path + "': it is a folder");
  if (width <= 0 || height <= 0) throw InvalidInput("cannot render '" + path + "' at a zero size");
  // The SVG is read here and given to librsvg as data with no base file: an untrusted drawing's
  // references (<image href="x.png">, <xi:include>) then have nothing to resolve against, and
  // librsvg loads no other file (data: URLs inside it still work).
  std::ifstream in(path, std::ios::binary);
  if (!in) throw IoError("cannot open '" + path + "': not readable");
  const std::string bytes((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  if (in.bad()) throw IoError("cannot read '" + path + "': read error");
  GError* err = nullptr;
  std::unique_ptr<RsvgHandle, void (*)(gpointer)> handle(
      rsvg_handle_new_from_data(reinterpret_cast<const guint8*>(bytes.data()), bytes.size(), &err), g_object_unref);
  if (!handle) {
    const std::string why = err && err->message ? err->message : "not an SVG file";
    if (err) g_error_free(err);
    throw InvalidInput("cannot read '" + path + "' as SVG: " + why);
  }
  std::unique_ptr<cairo_surface_t, void (*)(cairo_surface_t*)> surface(
      cairo_image_surface_create(CAIRO_FORMAT_RGB24, width, height), cairo_surface_destroy);
  std::unique_ptr<cairo_t, void (*)(cairo_t*)> cr(cairo_create(surface.get()), cairo_destroy);
  cairo_set_source_rgb(cr.get(), 1, 1, 1);
  cairo_paint(cr.get());
  const RsvgRectangle viewport{0, 0, static_cast<double>(width), static_cast<double>(height)};
  if (!rsvg_handle_render_document(handle.get(), cr.get(), &viewport, &err)) {
    const std::string why = err && err->message ? err->message : "render error";
    if (err) g_error_free(err);
    throw InvalidInput("cannot render '" + path + "': " + why);
  }
  cairo_surface_flush(surface.get());
  InkMask m{width, height, std::vector<uint8_t>(static_cast<size_t>(width) * height, 0)};
  const unsigned char* data = cairo_image_surface_get_data(surface.get());
  const int stride = cairo_image_surface_get_stride(surface.get());
  for (int y = 0; y < height; ++y) {
    const auto* row = reinterpret_cast<const uint32_t*>(data + static_cast<size_t>(y) * stride);
    for (int x = 0; x < width; ++x) {
      const uint32_t p = row[x];
      const double r = ((p >> 16) & 255) / 255.0, g = ((p >> 8) & 255) / 255.0, b = (p & 255) / 255.0;
      const double luma = 0.299 * r + 0.587 * g + 0.114 * b;
      m.ink[static_cast<size_t>(y) * width + x] = luma <= 0.5 ? 1 : 0;
    }
  }
  return m;
}

namespace {

cv::Mat as_mat(const InkMask& m) {
  return cv::Mat(m.height, m.width, CV_8U, const_cast<uint8_t*>(m.ink.data()));
}

// Distance from every pixel to the nearest ink pixel of `m`, which has some.
cv::Mat distance_to_ink(const InkMask& m) {
  const cv::Mat background = as_mat(m) == 0;  // 255 off the ink: distanceTransform measures to the zeros
  cv::Mat dist;
  cv::distanceTransform(background, dist, cv::DIST_L2, cv::DIST_MASK_PRECISE);
  return dist;
}

} // namespace

InkScores compare_ink(const InkMask& reference, const InkMask& result, double radius) {
  if (reference.width != result.width || reference.height != result.height)
    throw InvalidInput("ink masks of different sizes cannot be compared");
  InkScores s;
  s.reference_pixels = reference.count();
  s.result_pixels = result.count();
  const double inf = std::numeric_limits<double>::infinity();
  if (s.reference_pixels == 0 || s.result_pixels == 0) {
    s.chamfer = s.chamfer_p95 = s.hausdorff = inf;
    s.iou = 0;
    return s;
  }
  const cv::Mat to_ref = distance_to_ink(reference), to_res = distance_to_ink(result);
  std::vector<float> all;
  all.reserve(s.reference_pixels + s.result_pixels);
  size_t ref_hit = 0, res_hit = 0, both = 0;
  double ref_sum = 0, res_sum = 0, worst = 0;
  for (int y = 0; y < reference.height; ++y) {
    const float* dr = to_ref.ptr<float>(y);
    const float* ds = to_res.ptr<float>(y);
    for (int x = 0; x < reference.width; ++x) {
      const size_t i = static_cast<size_t>(y) * reference.width + x;
      const bool a = reference.ink[i] != 0, b = result.ink[i] != 0;
      if (a) {
        ref_sum += ds[x];
        ref_hit += ds[x] <= radius;
        worst = std::max(worst, double(ds[x]));
        all.push_back(ds[x]);
      }
      if (b) {
        res_sum += dr[x];
        res_hit += dr[x] <= radius;
        worst = std::max(worst, double(dr[x]));
        all.push_back(dr[x]);
      }
      both += a && b;
    }
  }
  s.recall = double(ref_hit) / s.reference_pixels;
  s.precision = double(res_hit) / s.result_pixels;
  s.f = s.precision + s.recall > 0 ? 2 * s.precision * s.recall / (s.precision + s.recall) : 0;
  s.iou = double(both) / (s.reference_pixels + s.result_pixels - both);
  s.chamfer = 0.5 * (ref_sum / s.reference_pixels + res_sum / s.result_pixels);
  const size_t k = std::min(all.size() - 1, static_cast<size_t>(std::ceil(0.95 * all.size())) - 1);
  std::nth_element(all.begin(), all.begin() + k, all.end());
  s.chamfer_p95 = all[k];
  s.hausdorff = worst;
  return s;
}

} // namespace otvec
