#pragma once
//! \file raster.h
//! The raster front end: an image in, mass-weighted points out (thesis Ch. 4).

#include "otvec/ink_mask.h"
#include "otvec/point_set.h"

#include <cstdint>
#include <string>
#include <vector>

namespace otvec {

//! What a pixel's mass measures.
enum class RasterMode {
  Gray,      //!< ink darkness in [0, 1] (line drawings, scans)
  Gradient,  //!< gradient magnitude normalized to [0, 1] (line art from photos)
};

//! Which tone is ink.
enum class Polarity {
  Auto,       //!< the minority tone is ink (dark on light, or light on dark)
  DarkInk,    //!< dark lines on a light page
  LightInk,   //!< light lines on a dark background
};

//! How pixels are kept.
enum class ThresholdKind {
  None,   //!< keep every pixel with mass > 0
  Value,  //!< keep pixels with mass >= threshold
  Otsu,   //!< keep pixels with mass >= Otsu's threshold of the mass histogram
};

//! A rectangle of pixels.
struct PixelRect {
  int x = 0, y = 0, width = 0, height = 0;  //!< top-left corner and size, pixels
};

//! Tuning of the raster front end.
struct RasterOptions {
  RasterMode mode = RasterMode::Gray;           //!< what mass measures
  Polarity polarity = Polarity::Auto;           //!< gray mode: which tone is ink
  ThresholdKind threshold_kind = ThresholdKind::None;  //!< how pixels are kept
  double threshold = 0;                         //!< with ThresholdKind::Value, in [0, 1]
  bool binary = false;                          //!< kept pixels get mass 1
  bool keep_colour = false;                     //!< keep the image's colours (RasterPoints::colour)
  double blur = 0;                              //!< gradient mode: Gaussian blur sigma, pixels (0: none)
  bool scharr = false;                          //!< gradient mode: Scharr instead of Sobel
  double background_radius = 0;                 //!< gray mode: flatten uneven light over this radius, pixels (0: off)
  bool stroke_widths = false;                    //!< give each point the local stroke width of the kept ink
  bool contract = false;                         //!< move each kept pixel's mass onto the stroke's medial ridge
  double merge_cell = 0;                         //!< with contract: points within one square cell of this side (pixels) become one at their centre of mass (0: off)
  size_t merge_min_points = 0;                   //!< ... only when more pixels than this are kept
  size_t max_points = 0;                        //!< keep a seeded random subset of at most this many (0: all)
  uint64_t seed = 1;                            //!< seed of the subset
  PixelRect crop;                               //!< region to read (width 0: the whole image); Polarity::Auto still looks at the whole image
  double scale = 1;                             //!< downscale factor in (0, 1]
  uint64_t max_pixels = 250'000'000;            //!< refuse larger images before decoding them (decompression bombs; an A1 page at 600 dpi is 140 million)
  uint64_t max_memory = 0;                      //!< refuse images whose file or reading needs more bytes (0: default_memory_limit())
};

//! Points from an image, with the threshold that was used.
//! An image's colours, kept to draw each stroke in its ink's colour.
struct ColourImage {
  int width = 0, height = 0;    //!< pixels of the image the points come from (after crop and scale)
  double unit = 1;              //!< one of its pixels in frame units (1 / scale)
  std::vector<uint8_t> rgb;     //!< 3 bytes a pixel, red first, rows top to bottom
  uint8_t paper[3] = {255, 255, 255};  //!< the paper's colour: each channel's median
  bool empty() const { return rgb.empty(); }
};

struct RasterPoints {
  PointSet points;          //!< pixel (col, row) -> (col + 0.5, row + 0.5), y down; frame = the (cropped) image
  double threshold = 0;     //!< the mass threshold applied (Otsu's when asked)
  bool inverted = false;    //!< true when light tones were taken as ink
  size_t kept_pixels = 0;   //!< pixels above the threshold, before max_points
  double speck_fraction = 0; //!< with stroke widths: share of kept pixels in specks (blobs no longer than twice their width)
  InkMask mask;             //!< with stroke widths: the kept pixels with their darkness (their mass before pixel area), pinholes filled
  std::vector<std::string> warnings;  //!< what the user should know (a truncated JPEG), each naming the file
  ColourImage colour;       //!< with RasterOptions::keep_colour: the image's colours
};

//! \brief Reads an image file (any format OpenCV reads: PNG, JPEG, TIFF, BMP, PGM/PPM, WebP;
//! 8 or 16 bits; gray, color, alpha) and turns it into weighted points.
//! \throw IoError for a missing or unreadable file; InvalidInput for a file that is not an
//!        image, a corrupt or zero-size image, an image over max_pixels, bad options, or no ink
//!        above the threshold (the message suggests a lower one)
RasterPoints read_image_points(const std::string& path, const RasterOptions& options);

//! \brief The same from the bytes of an encoded image; `name` is used in messages.
RasterPoints decode_image_points(const std::vector<uint8_t>& bytes, const std::string& name,
                                 const RasterOptions& options);

//! Pixels in memory: rows top to bottom, channels interleaved.
struct PixelView {
  const void* data = nullptr;  //!< the first row's first byte
  int width = 0, height = 0;   //!< pixels
  int channels = 1;            //!< 1 gray, 2 gray and alpha, 3 RGB, 4 RGBA (red first, not OpenCV's BGR)
  int bits = 8;                //!< bits a channel: 8 or 16 (native byte order)
  size_t row_bytes = 0;        //!< bytes from one row to the next (0: packed)
};

//! \brief The same from pixels in memory (copied); `name` is used in messages. The pixels of a
//! decoded file give the points of the file.
//! \throw InvalidInput for a bad shape, depth or option, or no ink above the threshold
RasterPoints pixel_points(const PixelView& pixels, const std::string& name, const RasterOptions& options);

//! True when the bytes begin as an image of a format read here does (its magic number).
bool starts_as_image(const std::vector<uint8_t>& head);

//! True when the file's first bytes are an image's, whatever its name (false: unreadable).
bool file_starts_as_image(const std::string& path);

//! True when the file name looks like an image OpenCV can read (by extension).
bool looks_like_image(const std::string& path);

} // namespace otvec
