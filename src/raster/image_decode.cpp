// Image decoding: PNG with libpng, JPEG with libjpeg, other formats with OpenCV's imgcodecs
// loaded at first use.
//
// Why not link imgcodecs: Debian's build of it pulls in some 105 shared libraries (GDAL, GDCM,
// poppler, HDF5, ...), whose loading and relocation would be most of a small run's time. PNG, the usual format of line art, and JPEG, that of scans and photos, are
// read here with the libpng and libjpeg OpenCV itself reads them with, through the same calls
// as OpenCV 4.6's decoders (and its reading of IMREAD_UNCHANGED | IMREAD_ANYDEPTH), so that the
// pixels are the same; the tests compare the two on every PNG colour type and bit depth, and on
// JPEGs of each kind (gray, colour with each chroma subsampling, progressive, with restarts).
#include "image_decode.h"

#include "image_header.h"
#include "otvec/errors.h"

#include <opencv2/imgcodecs.hpp>

#include <dlfcn.h>
#include <png.h>

#include <csetjmp>
#include <cstdio>
#include <cstring>
#include <string>

#include <jpeglib.h>  // (after <cstdio>: it needs FILE)

#ifndef OTVEC_IMGCODECS_LIBRARY
#error "OTVEC_IMGCODECS_LIBRARY: the path of OpenCV's imgcodecs library, set by CMake"
#endif

namespace otvec::detail {
namespace {

// cv::imdecode(InputArray, int) from the imgcodecs library, loaded once.
using Imdecode = cv::Mat (*)(const cv::_InputArray&, int);

Imdecode opencv_imdecode() {
  static const Imdecode fn = [] {
    void* lib = dlopen(OTVEC_IMGCODECS_LIBRARY, RTLD_NOW | RTLD_LOCAL);
    if (!lib) throw IoError(std::string("cannot load OpenCV's image codecs: ") + dlerror());
    // The Itanium C++ ABI's name of cv::imdecode(cv::_InputArray const&, int).
    void* sym = dlsym(lib, "_ZN2cv8imdecodeERKNS_11_InputArrayEi");
    if (!sym) throw IoError(std::string("cannot find cv::imdecode in OpenCV's image codecs: ") + dlerror());
    return reinterpret_cast<Imdecode>(sym);
  }();
  return fn;
}

// OpenCV's limits on a decoded image (CV_IO_MAX_IMAGE_WIDTH, _HEIGHT and _PIXELS by default):
// beyond them, OpenCV's own decoder is asked, so that it refuses as it does.
constexpr uint64_t kMaxSide = uint64_t{1} << 20, kMaxPixels = uint64_t{1} << 30;

struct Source {
  const uint8_t* data;
  size_t size, pos;
};

void read_bytes(png_structp png, png_bytep out, png_size_t n) {
  Source* s = static_cast<Source*>(png_get_io_ptr(png));
  if (n > s->size - s->pos) png_error(png, "PNG input buffer is incomplete");
  std::memcpy(out, s->data + s->pos, n);
  s->pos += n;
}

// libpng's errors end the decoding without a word (the caller reports a corrupt file); its
// warnings (an sRGB profile it dislikes, say) are not the user's business.
[[noreturn]] void on_error(png_structp png, png_const_charp) { png_longjmp(png, 1); }
void on_warning(png_structp, png_const_charp) {}

// What OpenCV's PngDecoder::readHeader reads.
struct Header {
  png_uint_32 width = 0, height = 0;
  int bit_depth = 0, color_type = 0, type = -1;
};

// The two steps apart, each with its own setjmp, so that nothing local to a function that
// calls setjmp changes between it and a longjmp.
bool read_header(png_structp png, png_infop info, Header& h) {
  if (setjmp(png_jmpbuf(png))) return false;
  png_read_info(png, info);
  png_get_IHDR(png, info, &h.width, &h.height, &h.bit_depth, &h.color_type, nullptr, nullptr, nullptr);
  if (!(h.bit_depth <= 8 || h.bit_depth == 16)) return false;
  int channels = 1;
  switch (h.color_type) {
    case PNG_COLOR_TYPE_RGB:
    case PNG_COLOR_TYPE_PALETTE: {
      png_bytep trans = nullptr;
      int num_trans = 0;
      png_color_16p trans_values = nullptr;
      png_get_tRNS(png, info, &trans, &num_trans, &trans_values);
      channels = num_trans > 0 ? 4 : 3;
      break;
    }
    case PNG_COLOR_TYPE_GRAY_ALPHA:
    case PNG_COLOR_TYPE_RGB_ALPHA:
      channels = 4;
      break;
  }
  h.type = CV_MAKETYPE(h.bit_depth == 16 ? CV_16U : CV_8U, channels);
  return true;
}

// OpenCV's PngDecoder::readData into an image of the header's own type (IMREAD_UNCHANGED).
bool read_pixels(png_structp png, png_infop info, png_infop end, const Header& h, cv::Mat& img,
                 std::vector<png_bytep>& rows) {
  if (setjmp(png_jmpbuf(png))) return false;
  if (h.bit_depth == 16) png_set_swap(png);  // (little-endian machines: OpenCV's test)
  if (img.channels() < 4) png_set_strip_alpha(png);
  else png_set_tRNS_to_alpha(png);
  if (h.color_type == PNG_COLOR_TYPE_PALETTE) png_set_palette_to_rgb(png);
  if ((h.color_type & PNG_COLOR_MASK_COLOR) == 0 && h.bit_depth < 8) png_set_expand_gray_1_2_4_to_8(png);
  const bool color = img.channels() > 1;
  if ((h.color_type & PNG_COLOR_MASK_COLOR) && color) png_set_bgr(png);
  else if (color) png_set_gray_to_rgb(png);
  else png_set_rgb_to_gray(png, 1, 0.299, 0.587);
  png_set_interlace_handling(png);
  png_read_update_info(png, info);
  if (png_get_rowbytes(png, info) != img.cols * img.elemSize()) return false;
  for (int y = 0; y < img.rows; ++y) rows[y] = img.ptr<png_byte>(y);
  png_read_image(png, rows.data());
  png_read_end(png, end);
  return true;
}

// libjpeg's errors end the decoding through a longjmp; its warnings (corrupt data it goes on
// past) are counted, not printed.
struct JpegErrors {
  jpeg_error_mgr mgr;
  std::jmp_buf jump;
  int warnings = 0;
};

[[noreturn]] void jpeg_on_error(j_common_ptr cinfo) { std::longjmp(reinterpret_cast<JpegErrors*>(cinfo->err)->jump, 1); }
void jpeg_on_message(j_common_ptr cinfo, int level) {
  if (level < 0) ++reinterpret_cast<JpegErrors*>(cinfo->err)->warnings;
}

// OpenCV's JpegDecoder::readHeader and readData, IMREAD_UNCHANGED: gray stays gray, colour
// comes as BGR. False, for OpenCV to read it, when libjpeg fails on it or warns, and when it has
// neither one component nor three or no Huffman tables (CMYK, motion JPEG): OpenCV reads those
// its own way.
bool read_jpeg(jpeg_decompress_struct& cinfo, JpegErrors& errors, cv::Mat& img) {
  if (setjmp(errors.jump)) return false;
  jpeg_read_header(&cinfo, TRUE);
  if (cinfo.num_components != 1 && cinfo.num_components != 3) return false;
  if (!cinfo.arith_code && !cinfo.ac_huff_tbl_ptrs[0] && !cinfo.ac_huff_tbl_ptrs[1] && !cinfo.dc_huff_tbl_ptrs[0] &&
      !cinfo.dc_huff_tbl_ptrs[1])
    return false;
  const bool color = cinfo.num_components > 1;
  img.create(static_cast<int>(cinfo.image_height), static_cast<int>(cinfo.image_width), color ? CV_8UC3 : CV_8UC1);
  cinfo.out_color_space = color ? JCS_EXT_BGR : JCS_GRAYSCALE;
  cinfo.out_color_components = color ? 3 : 1;
  jpeg_start_decompress(&cinfo);
  if (cinfo.output_width != cinfo.image_width || cinfo.output_height != cinfo.image_height) return false;
  while (cinfo.output_scanline < cinfo.output_height) {
    JSAMPROW row = img.ptr<JSAMPLE>(static_cast<int>(cinfo.output_scanline));
    jpeg_read_scanlines(&cinfo, &row, 1);
  }
  jpeg_finish_decompress(&cinfo);
  return true;
}

} // namespace

bool is_jpeg(const std::vector<uint8_t>& bytes) {
  return bytes.size() >= 3 && bytes[0] == 0xff && bytes[1] == 0xd8 && bytes[2] == 0xff;
}

bool decode_jpeg(const std::vector<uint8_t>& bytes, cv::Mat& img, int* warnings) {
  jpeg_decompress_struct cinfo{};
  JpegErrors errors{};
  cinfo.err = jpeg_std_error(&errors.mgr);
  errors.mgr.error_exit = jpeg_on_error;
  errors.mgr.emit_message = jpeg_on_message;
  jpeg_create_decompress(&cinfo);
  jpeg_mem_src(&cinfo, bytes.data(), static_cast<unsigned long>(bytes.size()));
  // Decoded with warnings (corrupt data libjpeg went on past, a file cut short): kept when the
  // caller counts them, as OpenCV would decode it the same way (and print them to stderr).
  const bool ok = read_jpeg(cinfo, errors, img) && (warnings || errors.warnings == 0);
  if (!ok) img.release();
  if (warnings) *warnings = ok ? errors.warnings : 0;
  jpeg_destroy_decompress(&cinfo);
  return ok;
}

bool is_png(const std::vector<uint8_t>& bytes) {
  static const uint8_t kSignature[8] = {0x89, 'P', 'N', 'G', '\r', '\n', 0x1a, '\n'};
  return bytes.size() >= 8 && std::memcmp(bytes.data(), kSignature, 8) == 0;
}

cv::Mat decode_png(const std::vector<uint8_t>& bytes) {
  png_structp png = png_create_read_struct(PNG_LIBPNG_VER_STRING, nullptr, on_error, on_warning);
  if (!png) return {};
  png_infop info = png_create_info_struct(png), end = png_create_info_struct(png);
  Source src{bytes.data(), bytes.size(), 0};
  cv::Mat img;
  Header h;
  if (info && end) {
    png_set_read_fn(png, &src, read_bytes);
    if (read_header(png, info, h)) {
      img.create(static_cast<int>(h.height), static_cast<int>(h.width), h.type);
      std::vector<png_bytep> rows(h.height);
      if (!read_pixels(png, info, end, h, img, rows)) img.release();
    }
  }
  png_destroy_read_struct(&png, info ? &info : nullptr, end ? &end : nullptr);
  return img;
}

cv::Mat decode_image(const std::vector<uint8_t>& bytes, std::string* warning) {
  uint64_t w = 0, h = 0;
  const bool sized = image_header_size(bytes, w, h);
  const bool within = sized && w <= kMaxSide && h <= kMaxSide && w * h <= kMaxPixels;
  if (is_png(bytes) && (within || !sized)) return decode_png(bytes);  // (no size: libpng fails on it)
  cv::Mat img;
  int jpeg_warnings = 0;
  if (is_jpeg(bytes) && within && decode_jpeg(bytes, img, &jpeg_warnings)) {
    if (warning && jpeg_warnings > 0)
      *warning = "the JPEG is corrupt or cut short (a file still being written?): its missing or damaged part reads as gray";
    return img;
  }
  return opencv_imdecode()(bytes, cv::IMREAD_UNCHANGED | cv::IMREAD_ANYDEPTH);
}

} // namespace otvec::detail
