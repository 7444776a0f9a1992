// The PNG decoder against OpenCV's: the same pixels (type, size and bytes) on every colour type
// and bit depth, with and without transparency, interlaced or not; other formats through
// OpenCV's codecs; corrupt files give nothing.
#include "raster/image_decode.h"

#include <gtest/gtest.h>
#include <opencv2/imgcodecs.hpp>
#include <png.h>

#include <csetjmp>
#include <cstring>
#include <random>
#include <string>
#include <vector>

namespace {

using otvec::detail::decode_image;
using otvec::detail::decode_png;

struct PngSpec {
  int color_type, bit_depth;
  bool trns, interlace;
};

std::string describe(const PngSpec& s) {
  return "color type " + std::to_string(s.color_type) + ", " + std::to_string(s.bit_depth) + " bits" +
         (s.trns ? ", tRNS" : "") + (s.interlace ? ", interlaced" : "");
}

void append(png_structp png, png_bytep data, png_size_t n) {
  auto* out = static_cast<std::vector<uint8_t>*>(png_get_io_ptr(png));
  out->insert(out->end(), data, data + n);
}
void flush(png_structp) {}

// A w x h PNG of random samples (for a palette, random indices into a random palette).
std::vector<uint8_t> make_png(const PngSpec& s, int w, int h, uint32_t seed) {
  std::vector<uint8_t> out;
  png_structp png = png_create_write_struct(PNG_LIBPNG_VER_STRING, nullptr, nullptr, nullptr);
  png_infop info = png_create_info_struct(png);
  if (setjmp(png_jmpbuf(png))) {
    png_destroy_write_struct(&png, &info);
    ADD_FAILURE() << "libpng could not write " << describe(s);
    return {};
  }
  png_set_write_fn(png, &out, append, flush);
  png_set_IHDR(png, info, w, h, s.bit_depth, s.color_type, s.interlace ? PNG_INTERLACE_ADAM7 : PNG_INTERLACE_NONE,
               PNG_COMPRESSION_TYPE_DEFAULT, PNG_FILTER_TYPE_DEFAULT);
  std::mt19937 rng(seed);
  const int top = (1 << s.bit_depth) - 1;
  std::vector<png_color> palette(256);
  for (png_color& c : palette) c = {static_cast<png_byte>(rng()), static_cast<png_byte>(rng()), static_cast<png_byte>(rng())};
  if (s.color_type == PNG_COLOR_TYPE_PALETTE) png_set_PLTE(png, info, palette.data(), std::min(256, top + 1));
  std::vector<png_byte> alphas(256);
  for (png_byte& a : alphas) a = static_cast<png_byte>(rng());
  png_color_16 key{};
  key.gray = static_cast<png_uint_16>(rng() % (top + 1));
  key.red = static_cast<png_uint_16>(rng() % (top + 1));
  key.green = static_cast<png_uint_16>(rng() % (top + 1));
  key.blue = static_cast<png_uint_16>(rng() % (top + 1));
  if (s.trns) png_set_tRNS(png, info, alphas.data(), s.color_type == PNG_COLOR_TYPE_PALETTE ? std::min(256, top + 1) : 0, &key);
  png_write_info(png, info);
  const int channels = s.color_type == PNG_COLOR_TYPE_RGB ? 3 : s.color_type == PNG_COLOR_TYPE_RGB_ALPHA ? 4
                       : s.color_type == PNG_COLOR_TYPE_GRAY_ALPHA ? 2 : 1;
  const size_t row_bytes = (static_cast<size_t>(w) * channels * s.bit_depth + 7) / 8;
  std::vector<std::vector<png_byte>> rows(h, std::vector<png_byte>(row_bytes));
  for (auto& r : rows)
    for (png_byte& b : r) b = static_cast<png_byte>(rng());
  // The transparent key colour appears too.
  if (s.trns && s.bit_depth == 8 && s.color_type == PNG_COLOR_TYPE_GRAY) rows[0][0] = static_cast<png_byte>(key.gray);
  std::vector<png_bytep> pointers;
  for (auto& r : rows) pointers.push_back(r.data());
  png_write_image(png, pointers.data());
  png_write_end(png, info);
  png_destroy_write_struct(&png, &info);
  return out;
}

void expect_same(const cv::Mat& ours, const cv::Mat& theirs, const std::string& what) {
  ASSERT_FALSE(theirs.empty()) << what;
  ASSERT_EQ(ours.type(), theirs.type()) << what;
  ASSERT_EQ(ours.size(), theirs.size()) << what;
  for (int y = 0; y < ours.rows; ++y)
    ASSERT_EQ(0, std::memcmp(ours.ptr(y), theirs.ptr(y), ours.cols * ours.elemSize())) << what << ", row " << y;
}

cv::Mat opencv_decode(const std::vector<uint8_t>& bytes) {
  return cv::imdecode(bytes, cv::IMREAD_UNCHANGED | cv::IMREAD_ANYDEPTH);
}

TEST(ImageDecode, PngAsOpenCvReadsItOnEveryColourTypeAndDepth) {
  std::vector<PngSpec> specs;
  for (bool interlace : {false, true})
    for (bool trns : {false, true}) {
      for (int d : {1, 2, 4, 8, 16}) specs.push_back({PNG_COLOR_TYPE_GRAY, d, trns, interlace});
      for (int d : {1, 2, 4, 8}) specs.push_back({PNG_COLOR_TYPE_PALETTE, d, trns, interlace});
      for (int d : {8, 16}) specs.push_back({PNG_COLOR_TYPE_RGB, d, trns, interlace});
      if (trns) continue;  // (the types with alpha take no tRNS)
      for (int d : {8, 16}) {
        specs.push_back({PNG_COLOR_TYPE_GRAY_ALPHA, d, false, interlace});
        specs.push_back({PNG_COLOR_TYPE_RGB_ALPHA, d, false, interlace});
      }
    }
  uint32_t seed = 1;
  for (const PngSpec& s : specs)
    for (const cv::Size size : {cv::Size(1, 1), cv::Size(13, 7), cv::Size(70, 33)}) {
      const std::vector<uint8_t> png = make_png(s, size.width, size.height, seed++);
      const std::string what = describe(s) + ", " + std::to_string(size.width) + " x " + std::to_string(size.height);
      expect_same(decode_png(png), opencv_decode(png), what);
      expect_same(decode_image(png), opencv_decode(png), what);
    }
}

TEST(ImageDecode, OtherFormatsGoThroughOpenCv) {
  cv::Mat img(21, 34, CV_8UC3);
  cv::randu(img, 0, 256);
  for (const char* ext : {".bmp", ".jpg", ".tiff", ".webp", ".ppm"}) {
    std::vector<uint8_t> bytes;
    ASSERT_TRUE(cv::imencode(ext, img, bytes)) << ext;
    EXPECT_FALSE(otvec::detail::is_png(bytes)) << ext;
    expect_same(decode_image(bytes), opencv_decode(bytes), ext);
  }
}

TEST(ImageDecode, CorruptPngsGiveNothingAsWithOpenCv) {
  const std::vector<uint8_t> png = make_png({PNG_COLOR_TYPE_GRAY, 8, false, false}, 40, 30, 7);
  ASSERT_TRUE(otvec::detail::is_png(png));
  // Cut short: in the header, in the pixels, before the end chunk.
  for (size_t keep : {size_t{8}, size_t{20}, size_t{40}, png.size() / 2, png.size() - 12}) {
    const std::vector<uint8_t> cut(png.begin(), png.begin() + static_cast<std::ptrdiff_t>(keep));
    EXPECT_TRUE(decode_png(cut).empty()) << keep;
    EXPECT_TRUE(opencv_decode(cut).empty()) << keep;
  }
  // A byte of the compressed pixels changed: the chunk's checksum fails.
  std::vector<uint8_t> bad = png;
  bad[bad.size() / 2] ^= 0x5a;
  EXPECT_TRUE(decode_png(bad).empty());
  EXPECT_TRUE(opencv_decode(bad).empty());
}

} // namespace
