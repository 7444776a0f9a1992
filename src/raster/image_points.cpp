// The raster front end: image -> mass-weighted points (thesis Ch. 4), with OpenCV.
#include "otvec/errors.h"
#include "otvec/raster.h"
#include "image_allocator.h"
#include "memory/huge_pages.h"
#include "image_decode.h"
#include "image_header.h"
#include "raster/image_file.h"
#include "raster/row_bands.h"
#include "raster/stroke_width.h"
#include "raster/page_distance.h"
#include "raster/points_from_image.h"
#include "otvec/memory_limit.h"

#include <opencv2/core.hpp>
#include <opencv2/core/utils/logger.hpp>
#include <opencv2/imgproc.hpp>

#include <algorithm>
#include <array>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <future>
#include <limits>
#include <random>

namespace otvec {
namespace {

using detail::assign_stroke_widths;
using detail::band_count;
using detail::fill_pinholes;
using detail::for_row_bands;
using detail::merge_close_points;
using detail::speck_fraction;

constexpr int kBins = 1024;
// A colour pixel's channels may stray this far from the paper's beyond their common shift
// (sensor and JPEG chroma noise) without counting as colour.
constexpr double kChromaNoise = 0.02;
// Which tone is ink: pixels this many median absolute deviations of the page's tone from it,
// and at least this far in luminance, count as ink on their side.
constexpr double kInkDeviations = 5, kMinInkContrast = 0.05;
// ... the side with more of them, when the other has under this share of its count.
constexpr double kClearSide = 2.0 / 3;
// ... the page's tone taken by a median filter over this radius (px), on a copy this many times smaller.
constexpr double kPolarityRadius = 30;
constexpr int kPolarityScale = 5;
// On a noisy page a pixel is ink above kNoiseLow robust standard deviations of the page's
// mass where its connected group reaches kNoiseHigh (hysteresis; see noise_floor).
constexpr double kNoiseLow = 1.5, kNoiseHigh = 3;
// Faint ink (the darkest tenth of the kept pixels under kFaintInk) is scaled to weigh as dark.
constexpr double kGainQuantile = 0.9, kFaintInk = 0.5;
// Peak bytes per pixel of reading an image (decoded pixels and the front end's working maps),
// bounded from above (otvec-bench's page and an 8000 x 8000 page stay under it).
constexpr uint64_t kReadBytesPerPixel = 16;
[[noreturn]] void bad(const std::string& name, const std::string& what) {
  throw InvalidInput("cannot read '" + name + "': " + what);
}

// A pixel's value in [0, 1] whatever the depth.
template <class T>
inline double unit(T v) {
  if constexpr (sizeof(T) == 1) return v / 255.0;
  else if constexpr (sizeof(T) == 2) return v / 65535.0;
  else return static_cast<double>(v);
}

// The luminance of each 8-bit gray level.
const std::array<double, 256>& gray_table() {
  static const std::array<double, 256> lum = [] {
    std::array<double, 256> t{};
    for (int v = 0; v < 256; ++v) t[v] = unit(static_cast<uint8_t>(v));
    return t;
  }();
  return lum;
}

int bin_of(double v) { return v > 0 ? std::min(kBins - 1, static_cast<int>(std::min(v, 1.0) * kBins)) : 0; }

// The paper's colour: the median of each channel (most of a page is paper), in [0, 1], BGR.
std::array<double, 3> paper_colour(const cv::Mat& img) {
  std::array<std::vector<uint64_t>, 3> hist;
  for (auto& h : hist) h.assign(kBins, 0);
  const int c = img.channels();
  for (int r = 0; r < img.rows; ++r)
    for (int x = 0; x < img.cols; ++x)
      for (int k = 0; k < 3; ++k) {
        auto at = [&](int channel) {
          switch (img.depth()) {
            case CV_8U: return unit(img.ptr<uint8_t>(r)[x * c + channel]);
            case CV_16U: return unit(img.ptr<uint16_t>(r)[x * c + channel]);
            default: return unit(img.ptr<float>(r)[x * c + channel]);
          }
        };
        double v = at(k);
        if (c == 4) {  // over white, as the page is under transparent pixels
          const double a = std::clamp(at(3), 0.0, 1.0);
          v = a * v + (1 - a);
        }
        ++hist[k][bin_of(std::isnan(v) ? 0 : v)];
      }
  std::array<double, 3> paper{};
  const uint64_t half = (static_cast<uint64_t>(img.rows) * img.cols + 1) / 2;
  for (int k = 0; k < 3; ++k) {
    uint64_t acc = 0;
    for (int b = 0; b < kBins; ++b)
      if ((acc += hist[k][b]) >= half) { paper[k] = (b + 0.5) / kBins; break; }
  }
  return paper;
}

// The tone of every pixel, row by row, with its alpha: the luminance (ITU-R 601, as OpenCV's gray
// conversion) for gray images; for colour ones the distance from the paper's colour, on the side
// of the paper its luminance is (so that a yellow or a red line as light as the paper is ink):
// the paper's luminance moved by the larger of the luminance difference and the most any channel
// differs from the paper beyond that common shift (a shadow moves every channel alike).
struct Pixels {
  const cv::Mat& img;
  double page = 1;  // tone of transparent pixels
  bool colour = false;                 // measure colour images from the paper's colour
  std::array<double, 3> paper{1, 1, 1};  // the paper's colour, BGR
  Pixels(const cv::Mat& m, double page_tone, const std::array<double, 3>& paper_bgr)
      : img(m), page(page_tone), colour(m.channels() >= 3), paper(paper_bgr) {}
  template <class Fn>
  void for_each_row(int row, Fn&& fn) const {
    switch (img.depth()) {
      case CV_8U: row_as<uint8_t>(row, fn); break;
      case CV_16U: row_as<uint16_t>(row, fn); break;
      case CV_32F: row_as<float>(row, fn); break;
      default: throw InvalidInput("unsupported pixel depth");
    }
  }
  // Adds 1 to the bin of every pixel's luminance (an 8-bit gray image by counting its levels).
  void add_to(std::array<double, kBins>& hist) const {
    if (img.depth() == CV_8U && img.channels() == 1) {
      std::array<uint64_t, 256> count{};
      for (int r = 0; r < img.rows; ++r) {
        const uint8_t* p = img.ptr<uint8_t>(r);
        for (int x = 0; x < img.cols; ++x) ++count[p[x]];
      }
      for (int v = 0; v < 256; ++v) hist[bin_of(gray_table()[v])] += static_cast<double>(count[v]);
      return;
    }
    for (int r = 0; r < img.rows; ++r) for_each_row(r, [&](int, double lum, double) { hist[bin_of(lum)] += 1; });
  }
  template <class T, class Fn>
  void row_as(int row, Fn& fn) const {
    const T* p = img.ptr<T>(row);
    const int c = img.channels();
    if constexpr (sizeof(T) == 1) {
      if (c == 1) {  // 8-bit gray, the common case: the same values from a table
        const std::array<double, 256>& lum = gray_table();
        for (int x = 0; x < img.cols; ++x) fn(x, lum[p[x]], 1.0);
        return;
      }
    }
    for (int x = 0; x < img.cols; ++x, p += c) {
      double lum, alpha = 1;
      if (c == 1) lum = unit(p[0]);
      else if (c == 2) { lum = unit(p[0]); alpha = unit(p[1]); }
      else {
        double b = unit(p[0]), g = unit(p[1]), r = unit(p[2]);
        if (c == 4) {  // transparent pixels are page: each channel over the page tone
          alpha = std::clamp(unit(p[3]), 0.0, 1.0);
          b = alpha * b + (1 - alpha) * page, g = alpha * g + (1 - alpha) * page, r = alpha * r + (1 - alpha) * page;
        }
        lum = 0.114 * b + 0.587 * g + 0.299 * r;  // BGR
        if (colour) {
          const double paper_lum = 0.114 * paper[0] + 0.587 * paper[1] + 0.299 * paper[2];
          const double dl = lum - paper_lum;
          const double chroma = std::max({std::abs(b - paper[0] - dl), std::abs(g - paper[1] - dl), std::abs(r - paper[2] - dl)}) - kChromaNoise;
          if (chroma > std::abs(dl)) lum = paper_lum + (dl > 0 ? chroma : -chroma);
        }
      }
      if (std::isnan(lum) || std::isnan(alpha)) lum = page, alpha = 0;  // a float image's missing value: page
      lum = std::clamp(lum, 0.0, 1.0);
      alpha = std::clamp(alpha, 0.0, 1.0);
      // Transparent pixels are page: composite over the page tone (white, or black for light ink);
      // colour pixels were, channel by channel.
      if (c == 2 && alpha < 1) lum = alpha * lum + (1 - alpha) * page;
      fn(x, lum, alpha);
    }
  }
};

// The median bin of a histogram and the median absolute deviation around it, in bins
// ({-1, 0} for an empty histogram).
std::pair<int, int> median_and_mad(const std::vector<double>& hist) {
  double total = 0;
  for (double h : hist) total += h;
  if (total <= 0) return {-1, 0};
  auto quantile = [&](const std::vector<double>& h, double q) {
    double acc = 0;
    for (size_t i = 0; i < h.size(); ++i) {
      acc += h[i];
      if (acc >= q * total) return static_cast<int>(i);
    }
    return static_cast<int>(h.size()) - 1;
  };
  const int median = quantile(hist, 0.5);
  std::vector<double> deviation(hist.size(), 0.0);
  for (int i = 0; i < static_cast<int>(hist.size()); ++i) deviation[std::abs(i - median)] += hist[i];
  return {median, quantile(deviation, 0.5)};
}

// The mass that the page's own noise reaches: most pixels are page, so the median of the ink
// measure (before clamping: the noise on both sides of the page's tone) and the median absolute
// deviation around it are the page's; the floor is their median plus `deviations` robust
// standard deviations. `hist` has bins of 1 / kBins from -offset. (On a clean page both are
// about 0, and Otsu's threshold decides.)
double noise_floor(const std::vector<double>& hist, double offset, double deviations) {
  const auto [median, mad] = median_and_mad(hist);
  if (median < 0) return 0;
  return (median + 0.5 + deviations * 1.4826 * mad) / kBins - offset;
}

// Otsu's threshold of a histogram over [0, 1].
double otsu(const std::array<double, kBins>& hist) {
  double total = 0, sum = 0;
  for (int i = 0; i < kBins; ++i) { total += hist[i]; sum += hist[i] * (i + 0.5); }
  if (total <= 0) return 0.5;
  double w0 = 0, s0 = 0, best = -1;
  int best_i = kBins / 2;
  for (int i = 0; i < kBins - 1; ++i) {
    w0 += hist[i];
    s0 += hist[i] * (i + 0.5);
    const double w1 = total - w0;
    if (w0 <= 0 || w1 <= 0) continue;
    const double m0 = s0 / w0, m1 = (sum - s0) / w1;
    const double between = w0 * w1 * (m0 - m1) * (m0 - m1);
    if (between > best) { best = between; best_i = i; }
  }
  return (best_i + 1.0) / kBins;  // the first bin above the split
}

// The page is never darker than this share of the paper's tone (light ink: never lighter by as much).
constexpr float kDarkestPage = 0.25f;

// The page at a large scale, for flattening uneven light: a closing (dark ink) or an opening
// (light ink) that removes strokes narrower than the radius, computed at a reduced size.
cv::Mat estimate_background(const cv::Mat& lum, double radius, bool dark_ink) {
  const double f = std::max(1.0, radius / 6.0);
  cv::Mat small;
  const cv::Size size(std::max(1, static_cast<int>(std::lround(lum.cols / f))), std::max(1, static_cast<int>(std::lround(lum.rows / f))));
  cv::resize(lum, small, size, 0, 0, cv::INTER_AREA);
  const int k = std::max(3, 2 * static_cast<int>(std::ceil(radius / f)) + 1);
  cv::Mat kernel = cv::getStructuringElement(cv::MORPH_ELLIPSE, {k, k});
  cv::Mat bg;
  cv::morphologyEx(small, bg, dark_ink ? cv::MORPH_CLOSE : cv::MORPH_OPEN, kernel);
  // An area of ink wider than the radius stays in the closing: the page is never taken to be
  // darker than kDarkestPage of the paper's tone (the median), so that such an area stays ink
  // (shadows and falling light on a photo of a page darken it far less).
  std::vector<float> tones(small.begin<float>(), small.end<float>());
  std::nth_element(tones.begin(), tones.begin() + tones.size() / 2, tones.end());
  const float paper = tones[tones.size() / 2];
  if (dark_ink) bg = cv::max(bg, kDarkestPage * paper);
  else bg = cv::min(bg, 1 - kDarkestPage * (1 - paper));
  cv::GaussianBlur(bg, bg, cv::Size(), k / 2.0);
  cv::Mat full;
  cv::resize(bg, full, lum.size(), 0, 0, cv::INTER_LINEAR);
  return full;
}

// Which tone is ink, from structure: the page is what a large median filter sees (its tone
// may change across the page, as under a shadow), and ink is what lies far from it on one side.
// The side with clearly more pixels (the other under kClearSide of it) beyond kInkDeviations
// median absolute deviations of the residual (and at least kMinInkContrast) is ink. Otherwise
// (no such pixels, or about as many either side: the edges of an area of ink wider than the
// filter) the minority tone is: a light page (median luminance above 1/2) has dark ink.
bool is_dark_ink(const Pixels& px) {
  const int rows = px.img.rows, cols = px.img.cols;
  if (rows == 0 || cols == 0) return true;
  const int f = kPolarityScale;
  const int sr = (rows + f - 1) / f, sc = (cols + f - 1) / f;
  // On OpenCV's threads, each band its own histograms (of counts: their sum is the same for any
  // split); the cells of the small copy by bands of whole cell rows, each summed in row order.
  std::vector<double> sum(static_cast<size_t>(sr) * sc, 0.0), count(sum.size(), 0.0);
  std::vector<std::array<double, kBins>> band_lum(band_count(sr));
  for (auto& h : band_lum) h.fill(0);
  for_row_bands(sr, [&](int band, int y0, int y1) {
    std::array<double, kBins>& lum_hist = band_lum[band];
    for (int r = y0 * f; r < std::min(rows, y1 * f); ++r) {
      double* srow = sum.data() + static_cast<size_t>(r / f) * sc;
      double* crow = count.data() + static_cast<size_t>(r / f) * sc;
      px.for_each_row(r, [&](int x, double lum, double) {
        srow[x / f] += lum;
        crow[x / f] += 1;
        lum_hist[bin_of(lum)] += 1;
      });
    }
  });
  std::array<double, kBins> lum_hist{};
  for (const auto& h : band_lum)
    for (int i = 0; i < kBins; ++i) lum_hist[i] += h[i];
  cv::Mat small(sr, sc, CV_8U), page;
  for (int y = 0; y < sr; ++y)
    for (int x = 0; x < sc; ++x) {
      const size_t i = static_cast<size_t>(y) * sc + x;
      small.at<uint8_t>(y, x) = static_cast<uint8_t>(std::lround(255 * sum[i] / std::max(1.0, count[i])));
    }
  cv::medianBlur(small, page, std::max(3, 2 * static_cast<int>(std::ceil(kPolarityRadius / f)) + 1));
  // The residual lum - page in [-1, 1], in bins of 1 / kBins.
  std::vector<std::vector<double>> band_hist(band_count(rows), std::vector<double>(2 * kBins, 0.0));
  for_row_bands(rows, [&](int band, int y0, int y1) {
    std::vector<double>& h = band_hist[band];
    for (int r = y0; r < y1; ++r) {
      const uint8_t* prow = page.ptr<uint8_t>(r / f);
      px.for_each_row(r, [&](int x, double lum, double) {
        const double d = lum - prow[x / f] / 255.0;
        h[std::clamp(static_cast<int>((d + 1) * kBins), 0, 2 * kBins - 1)] += 1;
      });
    }
  });
  std::vector<double> hist(2 * kBins, 0.0);
  for (const auto& h : band_hist)
    for (int i = 0; i < 2 * kBins; ++i) hist[i] += h[i];
  const double total = static_cast<double>(rows) * cols;
  const auto [median, mad] = median_and_mad(hist);
  const int reach = std::max(static_cast<int>(kMinInkContrast * kBins), static_cast<int>(std::ceil(kInkDeviations * mad)));
  double darker = 0, lighter = 0;
  for (int i = 0; i < 2 * kBins; ++i) {
    if (i < median - reach) darker += hist[i];
    if (i > median + reach) lighter += hist[i];
  }
  // One side clearly more (a large silhouette has about as many of either, at its edges).
  if (std::min(darker, lighter) < kClearSide * std::max(darker, lighter)) return darker > lighter;
  double acc = 0;
  int lum_median = kBins - 1;
  for (int i = 0; i < kBins; ++i) {
    acc += lum_hist[i];
    if (acc >= 0.5 * total) { lum_median = i; break; }
  }
  return (lum_median + 0.5) / kBins >= 0.5;
}

} // namespace

bool looks_like_image(const std::string& path) {
  std::string ext = std::filesystem::path(path).extension().string();
  std::transform(ext.begin(), ext.end(), ext.begin(), [](unsigned char c) { return std::tolower(c); });
  static const char* known[] = {".png", ".jpg", ".jpeg", ".jpe", ".tif", ".tiff", ".bmp", ".dib", ".pgm",
                                ".ppm", ".pbm", ".pnm", ".pxm", ".webp", ".sr", ".ras", ".exr", ".hdr", ".pic"};
  return std::any_of(std::begin(known), std::end(known), [&](const char* k) { return ext == k; });
}

bool starts_as_image(const std::vector<uint8_t>& head) { return has_image_signature(head); }

bool file_starts_as_image(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  std::vector<uint8_t> head(16, 0);
  in.read(reinterpret_cast<char*>(head.data()), static_cast<std::streamsize>(head.size()));
  head.resize(static_cast<size_t>(std::max<std::streamsize>(0, in.gcount())));
  return has_image_signature(head);
}

namespace {

// The checks of an encoded image and its decoding (the pixels, and a warning or none).
cv::Mat decode_checked(const std::vector<uint8_t>& bytes, const std::string& name, const RasterOptions& opt,
                       std::string& warning) {
  detail::check_raster_options(opt);
  if (bytes.empty()) bad(name, "the file is empty");
  uint64_t hw = 0, hh = 0;
  if (!image_header_size(bytes, hw, hh))
    bad(name, "not an image, or one cut short before its size (formats read: PNG, JPEG, TIFF, BMP, WebP, "
              "PNM/PAM/PFM, Sun raster, Radiance HDR, OpenEXR, JPEG 2000)");
  if (hw == 0 || hh == 0) bad(name, "its header declares no valid size (" + std::to_string(hw) + " x " + std::to_string(hh) + ")");
  if (hh > opt.max_pixels / hw)
    bad(name, "the image is " + std::to_string(hw) + " x " + std::to_string(hh) + " pixels, over the limit of " +
                  std::to_string(opt.max_pixels) + " (raise it with --max-pixels)");
  {
    const uint64_t limit = opt.max_memory > 0 ? opt.max_memory : default_memory_limit();
    const uint64_t need = hw * hh * kReadBytesPerPixel;
    if (need > limit)
      bad(name, "the image is " + std::to_string(hw) + " x " + std::to_string(hh) + " pixels; reading it needs about " +
                    std::to_string(need >> 20) + " MB, over the memory limit of " + std::to_string(limit >> 20) +
                    " MB (raise it with --max-memory)");
  }
  cv::utils::logging::setLogLevel(cv::utils::logging::LOG_LEVEL_SILENT);
  use_huge_pages_for_images();
  cv::Mat img;
  try {
    img = detail::decode_image(bytes, &warning);
  } catch (const cv::Exception& e) {
    bad(name, "not a readable image (" + std::string(e.what()).substr(0, 200) + ")");
  } catch (const IoError& e) {
    throw IoError("cannot read '" + name + "': " + e.what());
  }
  return img;
}

} // namespace

RasterPoints read_image_points(const std::string& path, const RasterOptions& options) {
  const uint64_t limit = options.max_memory > 0 ? options.max_memory : default_memory_limit();
  std::string warning;
  cv::Mat img;
  {
    const std::vector<uint8_t> bytes = detail::read_image_file(path, limit);
    img = decode_checked(bytes, path, options, warning);
  }  // the file's bytes go before the points and the stroke maps are made
  return detail::points_from_image(std::move(img), warning, path, options);
}

namespace detail {

void check_raster_options(const RasterOptions& opt) {
  if (opt.threshold_kind == ThresholdKind::Value && !(opt.threshold >= 0 && opt.threshold <= 1))
    throw InvalidInput("threshold must be in [0, 1]");
  if (!(opt.scale > 0 && opt.scale <= 1)) throw InvalidInput("scale must be in (0, 1]");
  if (!(opt.blur >= 0) || !(opt.background_radius >= 0)) throw InvalidInput("blur and background radius must be >= 0");
  if (!(opt.merge_cell >= 0) || !std::isfinite(opt.merge_cell)) throw InvalidInput("merge cell must be >= 0");
}

} // namespace detail

RasterPoints decode_image_points(const std::vector<uint8_t>& bytes, const std::string& name,
                                 const RasterOptions& opt) {
  std::string warning;
  cv::Mat img = decode_checked(bytes, name, opt, warning);
  return detail::points_from_image(std::move(img), warning, name, opt);
}

namespace detail {

RasterPoints points_from_image(cv::Mat img, const std::string& warning, const std::string& name, const RasterOptions& opt) {
  if (img.empty()) bad(name, "not an image, or a corrupt or truncated one");
  if (img.rows == 0 || img.cols == 0) bad(name, "the image has zero size");
  if (static_cast<uint64_t>(img.rows) * img.cols > opt.max_pixels) bad(name, "the image is over the pixel limit");
  if (img.depth() != CV_8U && img.depth() != CV_16U && img.depth() != CV_32F) {
    cv::Mat f;
    img.convertTo(f, CV_32F);
    img = f;
  }
  // Which tone is ink is the whole page's: a crop of dense hatching or of a wide stroke can be
  // mostly ink, and its own median would read it as light ink on a dark page.
  // The paper's colour is the whole page's too.
  const std::array<double, 3> paper = img.channels() >= 3 ? paper_colour(img) : std::array<double, 3>{1, 1, 1};
  const bool detected_dark_ink = opt.mode != RasterMode::Gray || opt.polarity != Polarity::Auto || is_dark_ink(Pixels(img, 1.0, paper));
  // Crop, then downscale.
  if (opt.crop.width > 0 || opt.crop.height > 0) {
    const cv::Rect r(opt.crop.x, opt.crop.y, opt.crop.width, opt.crop.height);
    // (in 64 bits: x + width must not wrap past the check)
    if (r.width <= 0 || r.height <= 0 || r.x < 0 || r.y < 0 || int64_t{r.x} + r.width > img.cols ||
        int64_t{r.y} + r.height > img.rows)
      bad(name, "the crop rectangle " + std::to_string(r.x) + "," + std::to_string(r.y) + "," + std::to_string(r.width) +
                    "," + std::to_string(r.height) + " is not inside the " + std::to_string(img.cols) + " x " +
                    std::to_string(img.rows) + " image");
    img = img(r).clone();
  }
  const double frame_w = img.cols, frame_h = img.rows;
  if (opt.scale < 1) {
    cv::Mat s;
    cv::resize(img, s, cv::Size(), opt.scale, opt.scale, cv::INTER_AREA);
    if (s.empty() || s.rows == 0 || s.cols == 0) bad(name, "the scale factor leaves no pixel");
    img = s;
  }
  const double unit_len = 1.0 / opt.scale;      // a pixel of img in frame units
  const double pixel_mass = unit_len * unit_len;  // mass per unit of ink, proportional to area

  RasterPoints out;
  if (!warning.empty()) out.warnings.push_back(name + ": " + warning);
  out.points.width = frame_w;
  out.points.height = frame_h;
  if (opt.keep_colour) {
    cv::Mat bgr;
    if (img.channels() == 1) {
      cv::cvtColor(img, bgr, cv::COLOR_GRAY2BGR);
    } else if (img.channels() == 2) {  // gray and alpha
      std::vector<cv::Mat> planes;
      cv::split(img, planes);
      cv::cvtColor(planes[0], bgr, cv::COLOR_GRAY2BGR);
    } else if (img.channels() == 4) {
      cv::cvtColor(img, bgr, cv::COLOR_BGRA2BGR);
    } else {
      bgr = img;
    }
    cv::Mat bytes;
    bgr.convertTo(bytes, CV_8UC3, bgr.depth() == CV_16U ? 1.0 / 257 : bgr.depth() == CV_32F ? 255.0 : 1.0);
    ColourImage& c = out.colour;
    c.width = bytes.cols;
    c.height = bytes.rows;
    c.unit = unit_len;
    c.rgb.resize(static_cast<size_t>(c.width) * c.height * 3);
    for (int y = 0; y < bytes.rows; ++y) {
      const uint8_t* q = bytes.ptr<uint8_t>(y);
      uint8_t* o = c.rgb.data() + static_cast<size_t>(y) * c.width * 3;
      for (int x = 0; x < bytes.cols; ++x) o[3 * x] = q[3 * x + 2], o[3 * x + 1] = q[3 * x + 1], o[3 * x + 2] = q[3 * x];
    }
    for (int k = 0; k < 3; ++k) c.paper[k] = static_cast<uint8_t>(std::lround(255 * std::clamp(paper[2 - k], 0.0, 1.0)));
    if (img.channels() < 3) {  // a gray page: its median tone
      std::array<uint64_t, 256> h{};
      for (size_t i = 0; i < c.rgb.size(); i += 3) ++h[c.rgb[i]];
      uint64_t acc = 0;
      int m = 255;
      for (int v = 0; v < 256; ++v)
        if ((acc += h[v]) * 2 >= c.rgb.size() / 3) { m = v; break; }
      c.paper[0] = c.paper[1] = c.paper[2] = static_cast<uint8_t>(m);
    }
  }
  Pixels px(img, opt.polarity == Polarity::LightInk ? 0.0 : 1.0, paper);

  // Mass of every pixel, by mode: either computed on the fly from the rows, or from a full map.
  cv::Mat mass_map;  // CV_32F, when the mode needs whole-image filtering
  std::array<double, kBins> mass_hist{};  // the histogram of mass, when made with the map
  bool have_mass_hist = false;
  std::vector<double> residual_hist;  // with the page flattened: the ink measure before clamping, in [-1, 1]
  bool dark_ink = true;
  if (opt.mode == RasterMode::Gray) {
    dark_ink = opt.polarity == Polarity::Auto ? detected_dark_ink : opt.polarity == Polarity::DarkInk;
    if (opt.background_radius > 0) {
      cv::Mat lum(img.rows, img.cols, CV_32F);
      for_row_bands(img.rows, [&](int, int y0, int y1) {
        for (int r = y0; r < y1; ++r) {
          float* l = lum.ptr<float>(r);
          px.for_each_row(r, [&](int x, double v, double) { l[x] = static_cast<float>(v); });
        }
      });
      const cv::Mat bg = estimate_background(lum, opt.background_radius / unit_len, dark_ink);
      // The mass takes the luminance's place (each pixel's from its own luminance only).
      mass_map = lum;
      // The histogram as integer counts, a band's own, the page's zeros apart.
      std::vector<std::vector<uint64_t>> count(band_count(img.rows), std::vector<uint64_t>(kBins, 0));
      // And of the ink measure before it is clamped to [0, 1]: the page's noise, both sides of it.
      std::vector<std::vector<uint64_t>> signed_count(band_count(img.rows), std::vector<uint64_t>(2 * kBins, 0));
      for_row_bands(img.rows, [&](int band, int y0, int y1) {
        std::vector<uint64_t>& c = count[band];
        std::vector<uint64_t>& sc = signed_count[band];
        uint64_t zeros = 0;
        for (int r = y0; r < y1; ++r) {
          const float* l = lum.ptr<float>(r);
          const float* b = bg.ptr<float>(r);
          float* m = mass_map.ptr<float>(r);
          for (int x = 0; x < img.cols; ++x) {
            // Ink measured against the local page: 0 on the page, 1 at full contrast.
            double ink = dark_ink ? (b[x] - l[x]) / std::max(1e-3f, b[x]) : (l[x] - b[x]) / std::max(1e-3f, 1 - b[x]);
            m[x] = static_cast<float>(std::clamp(ink, 0.0, 1.0));
            ++sc[std::clamp(static_cast<int>((ink + 1) * kBins), 0, 2 * kBins - 1)];
            if (m[x] > 0) ++c[bin_of(m[x])];
            else ++zeros;
          }
        }
        c[0] += zeros;
      });
      for (int i = 0; i < kBins; ++i) {
        uint64_t total = 0;
        for (const std::vector<uint64_t>& c : count) total += c[i];
        mass_hist[i] = static_cast<double>(total);
      }
      residual_hist.assign(2 * kBins, 0.0);
      for (const std::vector<uint64_t>& c : signed_count)
        for (int i = 0; i < 2 * kBins; ++i) residual_hist[i] += static_cast<double>(c[i]);
      have_mass_hist = true;
    }
  } else {
    cv::Mat lum(img.rows, img.cols, CV_32F);
    for (int r = 0; r < img.rows; ++r) {
      float* l = lum.ptr<float>(r);
      px.for_each_row(r, [&](int x, double v, double) { l[x] = static_cast<float>(v); });
    }
    if (opt.blur > 0) cv::GaussianBlur(lum, lum, cv::Size(), opt.blur / unit_len);
    cv::Mat gx, gy;
    if (opt.scharr) {
      cv::Scharr(lum, gx, CV_32F, 1, 0);
      cv::Scharr(lum, gy, CV_32F, 0, 1);
    } else {
      cv::Sobel(lum, gx, CV_32F, 1, 0, 3);
      cv::Sobel(lum, gy, CV_32F, 0, 1, 3);
    }
    cv::magnitude(gx, gy, mass_map);
    double mx = 0;
    cv::minMaxLoc(mass_map, nullptr, &mx);
    if (mx > 0) mass_map *= 1.0 / mx;
  }
  out.inverted = !dark_ink;
  auto mass_row = [&](int r, auto&& fn) {
    if (!mass_map.empty()) {
      const float* m = mass_map.ptr<float>(r);
      for (int x = 0; x < img.cols; ++x) fn(x, r, static_cast<double>(m[x]));
    } else {
      px.for_each_row(r, [&](int x, double lum, double) { fn(x, r, dark_ink ? 1 - lum : lum); });
    }
  };
  auto for_each_mass = [&](auto&& fn) {
    for (int r = 0; r < img.rows; ++r) mass_row(r, fn);
  };
  double threshold = 0, strong = 0;
  if (opt.threshold_kind == ThresholdKind::Value) threshold = opt.threshold;
  if (opt.threshold_kind == ThresholdKind::Otsu) {
    if (!have_mass_hist) for_each_mass([&](int, int, double m) { mass_hist[bin_of(m)] += 1; });
    const double o = otsu(mass_hist);
    const std::vector<double> plain(mass_hist.begin(), mass_hist.end());
    const std::vector<double>& noise = residual_hist.empty() ? plain : residual_hist;
    const double offset = residual_hist.empty() ? 0 : 1;
    // Where Otsu's threshold falls inside the page's noise (it split the noise itself), the
    // noise decides: hysteresis between its two floors. Elsewhere Otsu's threshold stands.
    const double low = noise_floor(noise, offset, kNoiseLow);
    threshold = strong = o;
    if (o < low) {
      threshold = low;
      strong = std::max(low, noise_floor(noise, offset, kNoiseHigh));
    }
  }
  out.threshold = threshold;
  // On a noisy page, hysteresis: a pixel above the threshold is kept where its connected group
  // (8-connected, above the threshold) holds a pixel above `strong`, the page's noise far behind.
  cv::Mat group_kept;  // CV_8U by label: 1 where the group is kept
  cv::Mat labels;
  if (strong > threshold) {
    cv::Mat low(img.rows, img.cols, CV_8U);
    for_row_bands(img.rows, [&](int, int y0, int y1) {
      for (int r = y0; r < y1; ++r) {
        uint8_t* l = low.ptr<uint8_t>(r);
        mass_row(r, [&](int x, int, double m) { l[x] = m > 0 && m >= threshold ? 255 : 0; });
      }
    });
    const int n = cv::connectedComponents(low, labels, 8, CV_32S);
    group_kept = cv::Mat::zeros(1, n, CV_8U);
    for (int r = 0; r < img.rows; ++r) {
      const int* lab = labels.ptr<int>(r);
      mass_row(r, [&](int x, int, double m) {
        if (m >= strong) group_kept.at<uint8_t>(0, lab[x]) = 1;
      });
    }
    group_kept.at<uint8_t>(0, 0) = 0;  // the background
  }
  // Faint ink weighs as dark ink: the kept pixels' masses are scaled so that the darkest tenth
  // of them reach 1 (a drawing in pale pencil is the same drawing as in black ink).
  double gain = 1;
  if (opt.mode == RasterMode::Gray && opt.threshold_kind == ThresholdKind::Otsu) {
    double kept_total = 0;
    for (int i = bin_of(threshold); i < kBins; ++i) kept_total += mass_hist[i];
    double acc = 0;
    for (int i = bin_of(threshold); i < kBins; ++i) {
      acc += mass_hist[i];
      if (acc >= kGainQuantile * kept_total) {
        const double q = (i + 0.5) / kBins;
        if (q < kFaintInk) gain = 1 / q;
        break;
      }
    }
  }
  auto keep = [&](int x, int y, double m) {
    return m > 0 && m >= threshold && (labels.empty() || group_kept.at<uint8_t>(0, labels.at<int>(y, x)));
  };
  std::vector<WeightedPoint>& pts = out.points.points;
  // The kept pixels in row-major order: each row's count, then each row's points in their place.
  std::vector<size_t> first_point(img.rows + 1, 0);
  for_row_bands(img.rows, [&](int, int y0, int y1) {
    for (int r = y0; r < y1; ++r) {
      size_t n = 0;
      mass_row(r, [&](int x, int y, double m) { n += keep(x, y, m); });
      first_point[r + 1] = n;
    }
  });
  for (int r = 0; r < img.rows; ++r) first_point[r + 1] += first_point[r];
  reserve_on_huge_pages(pts, first_point[img.rows]);
  pts.resize(first_point[img.rows]);
  // The kept pixels, each with its darkness (1 to 255): the ink mask's own memory.
  cv::Mat kept;
  if (opt.stroke_widths || opt.contract) {
    out.mask.width = img.cols;
    out.mask.height = img.rows;
    out.mask.unit = unit_len;
    reserve_on_huge_pages(out.mask.ink, static_cast<size_t>(img.cols) * img.rows);
    out.mask.ink.resize(static_cast<size_t>(img.cols) * img.rows);
    kept = cv::Mat(img.rows, img.cols, CV_8U, out.mask.ink.data());
  }
  for_row_bands(img.rows, [&](int, int y0, int y1) {
    for (int r = y0; r < y1; ++r) {
      size_t i = first_point[r];
      mass_row(r, [&](int x, int y, double m) {
        if (!keep(x, y, m)) return;
        pts[i++] = {(x + 0.5) * unit_len, (y + 0.5) * unit_len, (opt.binary ? 1.0 : std::min(1.0, m * gain)) * pixel_mass, 0};
        if (!kept.empty()) kept.at<uint8_t>(y, x) = static_cast<uint8_t>(1 + std::lround(std::min(m, 1.0) * 254));
      });
    }
  });
  // The image and its mass are done with: their memory goes before the stroke maps are made.
  labels.release();
  mass_map.release();
  img.release();
  out.kept_pixels = pts.size();
  if (!kept.empty() && !pts.empty()) {
    cv::Mat ink, dist;
    cv::compare(kept, 0, ink, cv::CMP_NE);  // 255 on the ink
    fill_pinholes(ink);
    dist = detail::page_distance(ink);
    // The speck fraction on a thread of its own meanwhile (both only read the ink and distances).
    std::future<double> specks = std::async(std::launch::async, [&] { return speck_fraction(ink, dist); });
    assign_stroke_widths(kept, ink, dist, unit_len, opt.contract, first_point, pts);
    out.speck_fraction = specks.get();
    dist.release();  // before the merge's arrays
    kept.release();  // (the header: its pixels are the mask's)
    if (opt.contract && opt.merge_cell > 0 && pts.size() > opt.merge_min_points) merge_close_points(pts, opt.merge_cell * unit_len);
    // Filled pinholes are ink of unknown darkness.
    for_row_bands(ink.rows, [&](int, int y0, int y1) {
      for (int y = y0; y < y1; ++y) {
        const uint8_t* k = ink.ptr<uint8_t>(y);
        uint8_t* d = out.mask.ink.data() + static_cast<size_t>(y) * ink.cols;
        for (int x = 0; x < ink.cols; ++x)
          if (k[x] != 0 && d[x] == 0) d[x] = 1;
      }
    });
  }
  if (pts.empty()) {
    if (opt.threshold_kind == ThresholdKind::None) bad(name, "the image has no ink (every pixel is background)");
    bad(name, "no ink above the threshold " + std::to_string(threshold) + "; try a lower --threshold");
  }
  if (opt.max_points > 0 && pts.size() > opt.max_points) {
    // A seeded random subset, kept in image order.
    std::mt19937_64 rng(opt.seed);
    std::vector<uint32_t> idx(pts.size());
    for (size_t i = 0; i < idx.size(); ++i) idx[i] = static_cast<uint32_t>(i);
    for (size_t i = 0; i < opt.max_points; ++i) {
      std::uniform_int_distribution<size_t> pick(i, idx.size() - 1);
      std::swap(idx[i], idx[pick(rng)]);
    }
    idx.resize(opt.max_points);
    std::sort(idx.begin(), idx.end());
    std::vector<WeightedPoint> sub;
    sub.reserve(idx.size());
    for (uint32_t i : idx) sub.push_back(pts[i]);
    pts.swap(sub);
  }
  return out;
}

} // namespace detail

} // namespace otvec
