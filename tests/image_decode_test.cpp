// The PNG and JPEG decoders against OpenCV's: the same pixels (type, size and bytes) on every
// PNG colour type and bit depth, with and without transparency, interlaced or not, and on gray
// and colour JPEGs of each chroma subsampling, baseline, progressive and arithmetic-coded, with
// and without restarts; the JPEGs these leave to OpenCV (CMYK, cut short, corrupt) read as
// OpenCV reads them; other formats through OpenCV's codecs; corrupt PNGs give nothing.
#include "raster/image_decode.h"

#include <gtest/gtest.h>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>
#include <png.h>

#include <csetjmp>
#include <cstdio>
#include <jpeglib.h>  // (after <cstdio>: it needs FILE)
#include <cstring>
#include <random>
#include <string>
#include <vector>

namespace {

using otvec::detail::decode_image;
using otvec::detail::decode_jpeg;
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

struct JpegSpec {
  int components;  // 1 gray, 3 colour (YCbCr), 4 CMYK
  int h_sampling, v_sampling;  // of the first component (the others 1 x 1)
  bool progressive, arithmetic;
  int restart_rows, quality;
};

std::string describe(const JpegSpec& s) {
  return std::to_string(s.components) + " components, sampling " + std::to_string(s.h_sampling) + "x" +
         std::to_string(s.v_sampling) + (s.progressive ? ", progressive" : "") + (s.arithmetic ? ", arithmetic" : "") +
         ", restarts every " + std::to_string(s.restart_rows) + " rows, quality " + std::to_string(s.quality);
}

// A w x h JPEG of a smooth random image, written by libjpeg.
std::vector<uint8_t> make_jpeg(const JpegSpec& s, int w, int h, uint32_t seed) {
  cv::Mat img(h, w, CV_8UC(s.components));
  cv::RNG rng(seed);
  rng.fill(img, cv::RNG::UNIFORM, 0, 256);
  cv::GaussianBlur(img, img, cv::Size(5, 5), 1.5);
  jpeg_compress_struct c{};
  jpeg_error_mgr err{};
  c.err = jpeg_std_error(&err);
  jpeg_create_compress(&c);
  unsigned char* out = nullptr;
  unsigned long size = 0;
  jpeg_mem_dest(&c, &out, &size);
  c.image_width = w;
  c.image_height = h;
  c.input_components = s.components;
  c.in_color_space = s.components == 1 ? JCS_GRAYSCALE : s.components == 3 ? JCS_RGB : JCS_CMYK;
  jpeg_set_defaults(&c);
  jpeg_set_quality(&c, s.quality, TRUE);
  c.comp_info[0].h_samp_factor = s.h_sampling;
  c.comp_info[0].v_samp_factor = s.v_sampling;
  if (s.progressive) jpeg_simple_progression(&c);
  c.arith_code = s.arithmetic;
  c.restart_in_rows = s.restart_rows;
  jpeg_start_compress(&c, TRUE);
  for (int y = 0; y < h; ++y) {
    JSAMPROW row = img.ptr<JSAMPLE>(y);
    jpeg_write_scanlines(&c, &row, 1);
  }
  jpeg_finish_compress(&c);
  jpeg_destroy_compress(&c);
  std::vector<uint8_t> bytes(out, out + size);
  std::free(out);
  return bytes;
}

// decode_image against OpenCV, exceptions included.
void expect_read_alike(const std::vector<uint8_t>& bytes, const std::string& what) {
  cv::Mat ours, theirs;
  std::string our_error, their_error;
  try { ours = decode_image(bytes); } catch (const cv::Exception& e) { our_error = e.what(); }
  try { theirs = opencv_decode(bytes); } catch (const cv::Exception& e) { their_error = e.what(); }
  EXPECT_EQ(our_error, their_error) << what;
  if (theirs.empty()) {
    EXPECT_TRUE(ours.empty()) << what;
    return;
  }
  expect_same(ours, theirs, what);
}

TEST(ImageDecode, JpegAsOpenCvReadsIt) {
  std::vector<JpegSpec> specs;
  for (bool progressive : {false, true})
    for (bool arithmetic : {false, true})
      for (int restart : {0, 1}) {
        specs.push_back({1, 1, 1, progressive, arithmetic, restart, 90});
        for (auto [hs, vs] : {std::pair{1, 1}, {2, 1}, {2, 2}, {1, 2}, {4, 1}})
          for (int q : {40, 95}) specs.push_back({3, hs, vs, progressive, arithmetic, restart, q});
      }
  uint32_t seed = 1;
  for (const JpegSpec& s : specs)
    for (const cv::Size size : {cv::Size(1, 1), cv::Size(13, 7), cv::Size(70, 33)}) {
      const std::vector<uint8_t> jpeg = make_jpeg(s, size.width, size.height, seed++);
      const std::string what = describe(s) + ", " + std::to_string(size.width) + " x " + std::to_string(size.height);
      cv::Mat ours;
      ASSERT_TRUE(decode_jpeg(jpeg, ours)) << what;  // read here, not left to OpenCV
      expect_same(ours, opencv_decode(jpeg), what);
      expect_same(decode_image(jpeg), opencv_decode(jpeg), what);
    }
}

TEST(ImageDecode, JpegsLeftToOpenCvReadAsOpenCvReadsThem) {
  cv::Mat unused;
  const std::vector<uint8_t> cmyk = make_jpeg({4, 1, 1, false, false, 0, 90}, 30, 20, 1);
  EXPECT_FALSE(decode_jpeg(cmyk, unused));
  expect_read_alike(cmyk, "CMYK");
  const std::vector<uint8_t> jpeg = make_jpeg({3, 2, 2, false, false, 0, 90}, 64, 48, 2);
  ASSERT_TRUE(otvec::detail::is_jpeg(jpeg));
  // Cut short in the header: no image, as OpenCV says.
  for (size_t keep : {size_t{3}, size_t{40}}) {
    const std::vector<uint8_t> cut(jpeg.begin(), jpeg.begin() + static_cast<std::ptrdiff_t>(keep));
    EXPECT_FALSE(decode_jpeg(cut, unused)) << keep;
    expect_read_alike(cut, "cut to " + std::to_string(keep) + " bytes");
  }
  // Cut short in the scan or before the end marker: libjpeg warns and fills the rest in; such a
  // JPEG is read here (OpenCV would print libjpeg's warnings to stderr and leave the missing rows
  // as they come), with a warning; with only the end marker missing, it is the whole file's image.
  const cv::Mat whole = decode_image(jpeg);
  for (size_t keep : {jpeg.size() / 2, jpeg.size() - 2}) {
    const std::vector<uint8_t> cut(jpeg.begin(), jpeg.begin() + static_cast<std::ptrdiff_t>(keep));
    EXPECT_FALSE(decode_jpeg(cut, unused)) << keep;  // (not without counting the warnings)
    std::string warning;
    const cv::Mat ours = decode_image(cut, &warning);
    ASSERT_EQ(ours.size(), whole.size()) << keep;
    EXPECT_NE(warning.find("cut short"), std::string::npos) << keep;
    if (keep == jpeg.size() - 2) expect_same(ours, whole, "cut before the end marker");
  }
  // Bytes of the scan changed.
  std::vector<uint8_t> bad = jpeg;
  for (size_t k = bad.size() / 2; k < bad.size() / 2 + 8; ++k) bad[k] ^= 0x5a;
  expect_read_alike(bad, "corrupt scan");
}

TEST(ImageDecode, OtherFormatsGoThroughOpenCv) {
  cv::Mat img(21, 34, CV_8UC3);
  cv::randu(img, 0, 256);
  for (const char* ext : {".bmp", ".tiff", ".webp", ".ppm"}) {
    std::vector<uint8_t> bytes;
    ASSERT_TRUE(cv::imencode(ext, img, bytes)) << ext;
    EXPECT_FALSE(otvec::detail::is_png(bytes) || otvec::detail::is_jpeg(bytes)) << ext;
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
