// The raster front end on images drawn with OpenCV.
#include "image_helpers.h"
#include "otvec/errors.h"
#include "otvec/raster.h"
#include "otvec/vectorize.h"
#include "otvec/reconstruct.h"
#include "raster/image_file.h"
#include "raster/page_distance.h"

#include <gtest/gtest.h>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

#include <array>
#include <cmath>
#include <cstring>
#include <fstream>
#include <random>

using namespace otvec;
using namespace otvec::test;

namespace {

RasterOptions gray() { return RasterOptions{}; }

std::string error_of(const std::string& path, const RasterOptions& o = gray()) {
  try {
    read_image_points(path, o);
  } catch (const std::exception& e) {
    return e.what();
  }
  return "";
}

bool same_points(const PointSet& a, const PointSet& b) {
  if (a.points.size() != b.points.size()) return false;
  for (size_t i = 0; i < a.points.size(); ++i)
    if (a.points[i].x != b.points[i].x || a.points[i].y != b.points[i].y ||
        std::abs(a.points[i].mass - b.points[i].mass) > 1e-12)
      return false;
  return true;
}

} // namespace

// A black line on white gives points along it whose weighted centroid is on the line, in the
// pixel-centre frame; the inverted image (light line on dark) gives the same points.
TEST(Raster, GrayLineCentroidLiesOnTheLine) {
  TempDir dir;
  cv::Mat img(60, 100, CV_8UC1, cv::Scalar(255));
  cv::line(img, {10, 30}, {90, 30}, cv::Scalar(0), 3);
  const RasterPoints rp = read_image_points(write_image(dir, "line.png", img), gray());
  EXPECT_EQ(rp.points.width, 100);
  EXPECT_EQ(rp.points.height, 60);
  double m = 0, cy = 0;
  for (const WeightedPoint& p : rp.points.points) {
    m += p.mass;
    cy += p.mass * p.y;
    EXPECT_NEAR(p.y, 30.5, 2.01);
    EXPECT_GE(p.x, 7.5);
    EXPECT_LE(p.x, 93.5);
  }
  EXPECT_NEAR(cy / m, 30.5, 1e-9);
  cv::Mat inv = 255 - img;
  const RasterPoints ri = read_image_points(write_image(dir, "inv.png", inv), gray());
  EXPECT_TRUE(ri.inverted);
  EXPECT_FALSE(rp.inverted);
  EXPECT_TRUE(same_points(rp.points, ri.points));
}

// A filled white square on black in gradient mode: points on its four sides, none inside.
TEST(Raster, GradientFindsTheSidesOfASquare) {
  TempDir dir;
  cv::Mat img(100, 100, CV_8UC1, cv::Scalar(0));
  cv::rectangle(img, {20, 20}, {79, 79}, cv::Scalar(255), cv::FILLED);
  RasterOptions o;
  o.mode = RasterMode::Gradient;
  o.threshold_kind = ThresholdKind::Value;
  o.threshold = 0.1;
  const RasterPoints rp = read_image_points(write_image(dir, "sq.png", img), o);
  ASSERT_FALSE(rp.points.points.empty());
  int sides[4] = {0, 0, 0, 0};
  for (const WeightedPoint& p : rp.points.points) {
    const double d = std::min({std::abs(p.x - 20), std::abs(p.x - 80), std::abs(p.y - 20), std::abs(p.y - 80)});
    EXPECT_LE(d, 2.0) << p.x << " " << p.y;
    if (std::abs(p.x - 20) <= 2) sides[0]++;
    if (std::abs(p.x - 80) <= 2) sides[1]++;
    if (std::abs(p.y - 20) <= 2) sides[2]++;
    if (std::abs(p.y - 80) <= 2) sides[3]++;
  }
  for (int s : sides) EXPECT_GT(s, 50);
}

// A threshold of 0.5 drops exactly the pixels below it; Otsu separates a two-level image.
TEST(Raster, ThresholdsKeepWhatTheySay) {
  TempDir dir;
  cv::Mat img(10, 10, CV_8UC1, cv::Scalar(255));
  for (int i = 0; i < 10; ++i) img.at<uint8_t>(i, i) = static_cast<uint8_t>(255 - 25 * i);  // ink 0 .. 0.88
  RasterOptions o;
  o.threshold_kind = ThresholdKind::Value;
  o.threshold = 0.5;
  const RasterPoints rp = read_image_points(write_image(dir, "ramp.png", img), o);
  int expected = 0;
  for (int i = 0; i < 10; ++i) expected += (1 - (255 - 25 * i) / 255.0) >= 0.5 ? 1 : 0;
  EXPECT_EQ(static_cast<int>(rp.points.points.size()), expected);
  for (const WeightedPoint& p : rp.points.points) EXPECT_GE(p.mass, 0.5);
  // Two levels: page at 0.9 ink... a light-gray page (ink 0.2) with darker strokes (ink 0.7).
  cv::Mat two(40, 40, CV_8UC1, cv::Scalar(204));
  cv::rectangle(two, {5, 5}, {14, 34}, cv::Scalar(77), cv::FILLED);
  RasterOptions ot;
  ot.threshold_kind = ThresholdKind::Otsu;
  ot.polarity = Polarity::DarkInk;
  const RasterPoints ro = read_image_points(write_image(dir, "two.png", two), ot);
  EXPECT_EQ(ro.points.points.size(), 10u * 30u);
  EXPECT_GT(ro.threshold, 0.2);
  EXPECT_LT(ro.threshold, 0.7);
  ot.binary = true;
  for (const WeightedPoint& p : read_image_points(dir.path("two.png"), ot).points.points) EXPECT_EQ(p.mass, 1.0);
}

// max_points caps the count; the same seed gives the same subset, another seed another one.
TEST(Raster, MaxPointsIsASeededSubset) {
  TempDir dir;
  cv::Mat img(50, 50, CV_8UC1, cv::Scalar(255));
  cv::circle(img, {25, 25}, 15, cv::Scalar(0), 3);
  const std::string path = write_image(dir, "c.png", img);
  RasterOptions o;
  o.max_points = 100;
  o.seed = 5;
  const RasterPoints a = read_image_points(path, o), b = read_image_points(path, o);
  EXPECT_EQ(a.points.points.size(), 100u);
  EXPECT_GT(a.kept_pixels, 100u);
  EXPECT_TRUE(same_points(a.points, b.points));
  o.seed = 6;
  EXPECT_FALSE(same_points(a.points, read_image_points(path, o).points));
}

// 16-bit and alpha images give the same points as their 8-bit opaque equivalents.
TEST(Raster, SixteenBitAndAlphaMatchEightBit) {
  TempDir dir;
  cv::Mat img(40, 60, CV_8UC3, cv::Scalar(255, 255, 255));
  cv::line(img, {5, 10}, {55, 30}, cv::Scalar(40, 80, 120), 2, cv::LINE_AA);
  const RasterPoints p8 = read_image_points(write_image(dir, "c8.png", img), gray());
  cv::Mat img16;
  img.convertTo(img16, CV_16UC3, 257.0);
  const RasterPoints p16 = read_image_points(write_image(dir, "c16.png", img16), gray());
  EXPECT_TRUE(same_points(p8.points, p16.points));
  // The same drawing as opaque pixels over a transparent page.
  cv::Mat rgba(40, 60, CV_8UC4, cv::Scalar(0, 0, 0, 0));
  for (int y = 0; y < 40; ++y)
    for (int x = 0; x < 60; ++x) {
      const cv::Vec3b c = img.at<cv::Vec3b>(y, x);
      if (c != cv::Vec3b(255, 255, 255)) rgba.at<cv::Vec4b>(y, x) = {c[0], c[1], c[2], 255};
    }
  const RasterPoints pa = read_image_points(write_image(dir, "ca.png", rgba), gray());
  EXPECT_TRUE(same_points(p8.points, pa.points));
}

// A float image's missing values (NaN) read as page and its infinities as the nearest tone: the
// points are those of the same image with those pixels set so.
TEST(Raster, FloatImagesWithMissingValuesReadAsPage) {
  TempDir dir;
  cv::Mat img(40, 60, CV_32FC1, cv::Scalar(1.0f));
  cv::line(img, {5, 10}, {55, 30}, cv::Scalar(0.0f), 3);
  cv::Mat odd = img.clone(), plain = img.clone();
  for (int y = 0; y < 40; y += 3)
    for (int x = 0; x < 60; x += 4) {
      const int k = (x + y) % 3;
      odd.at<float>(y, x) = k == 0 ? NAN : k == 1 ? INFINITY : -INFINITY;
      plain.at<float>(y, x) = k == 2 ? 0.0f : 1.0f;
    }
  for (const ThresholdKind t : {ThresholdKind::None, ThresholdKind::Otsu}) {
    RasterOptions o;
    o.threshold_kind = t;
    o.stroke_widths = o.contract = t == ThresholdKind::Otsu;
    const RasterPoints a = read_image_points(write_image(dir, "odd.tiff", odd), o);
    const RasterPoints b = read_image_points(write_image(dir, "plain.tiff", plain), o);
    EXPECT_GT(a.points.points.size(), 20u);
    EXPECT_TRUE(same_points(a.points, b.points));
  }
}

// Each bad input gives an error naming the file and the problem.
TEST(Raster, BadInputsAreNamed) {
  TempDir dir;
  EXPECT_NE(error_of(dir.path("missing.png")).find("missing.png': no such file"), std::string::npos);
  { std::ofstream(dir.path("text.png")) << "this is not an image\n"; }
  EXPECT_NE(error_of(dir.path("text.png")).find("not an image"), std::string::npos);
  { std::ofstream(dir.path("empty.png")); }
  EXPECT_NE(error_of(dir.path("empty.png")).find("empty"), std::string::npos);
  cv::Mat img(50, 50, CV_8UC1, cv::Scalar(255));
  cv::line(img, {0, 0}, {49, 49}, cv::Scalar(0), 3);
  std::vector<uint8_t> png;
  cv::imencode(".png", img, png);
  png.resize(png.size() / 2);
  { std::ofstream(dir.path("cut.png"), std::ios::binary).write(reinterpret_cast<const char*>(png.data()), png.size()); }
  EXPECT_NE(error_of(dir.path("cut.png")).find("cut.png"), std::string::npos);
  // All white: no ink; all pixels below a threshold: the message suggests a lower one.
  const std::string white = write_image(dir, "white.png", cv::Mat(20, 20, CV_8UC1, cv::Scalar(255)));
  EXPECT_NE(error_of(white).find("no ink"), std::string::npos);
  cv::Mat faint(20, 20, CV_8UC1, cv::Scalar(255));
  cv::line(faint, {2, 2}, {17, 17}, cv::Scalar(230), 2);
  RasterOptions o;
  o.threshold_kind = ThresholdKind::Value;
  o.threshold = 0.5;
  EXPECT_NE(error_of(write_image(dir, "faint.png", faint), o).find("lower --threshold"), std::string::npos);
  EXPECT_THROW(read_image_points(dir.path("missing.png"), gray()), IoError);
  EXPECT_THROW(read_image_points(dir.path("text.png"), gray()), InvalidInput);
}

// A header claiming a huge image is refused before decoding, with the limit in the message.
TEST(Raster, RefusesDecompressionBombs) {
  TempDir dir;
  cv::Mat img(100, 100, CV_8UC1, cv::Scalar(255));
  cv::line(img, {0, 0}, {99, 99}, cv::Scalar(0), 3);
  RasterOptions o;
  o.max_pixels = 5000;
  EXPECT_NE(error_of(write_image(dir, "big.png", img), o).find("over the limit of 5000"), std::string::npos);
  // Every format OpenCV writes here declares its size in a header that is read: 70 x 40 pixels
  // are refused at a limit of 2799 (with the size read from the header in the message) and read at 2800.
  cv::Mat small(40, 70, CV_8UC3, cv::Scalar(255, 255, 255));
  cv::line(small, {2, 2}, {67, 37}, cv::Scalar(0, 0, 0), 3);
  cv::Mat small_float;
  small.convertTo(small_float, CV_32FC3, 1 / 255.0);
  for (const std::string ext : {".png", ".jpg", ".bmp", ".tiff", ".webp", ".pgm", ".ppm", ".pbm", ".pam", ".ras",
                                ".jp2", ".hdr", ".exr", ".pfm"}) {
    SCOPED_TRACE(ext);
    const bool is_float = ext == ".hdr" || ext == ".exr" || ext == ".pfm";
    cv::Mat gray_small;
    cv::cvtColor(small, gray_small, cv::COLOR_BGR2GRAY);
    const cv::Mat& m = is_float ? small_float : ext == ".pgm" || ext == ".pbm" ? gray_small : small;
    std::vector<uint8_t> bytes;
    ASSERT_TRUE(cv::imencode(ext, m, bytes));
    const std::string file = dir.path("small" + ext);
    std::ofstream(file, std::ios::binary).write(reinterpret_cast<const char*>(bytes.data()), bytes.size());
    o.max_pixels = 2799;
    EXPECT_NE(error_of(file, o).find("is 70 x 40 pixels, over the limit of 2799"), std::string::npos);
    o.max_pixels = 2800;
    EXPECT_EQ(error_of(file, o), "");
  }
  // A bomb's header alone (a 30000 x 30000 colour PNM and TIFF, a WebP of the largest size) is
  // refused at the default limit or below, before anything is allocated.
  const std::string pnm = "P6\n# a comment\n30000 30000\n255\n";
  { std::ofstream(dir.path("bomb.ppm"), std::ios::binary) << pnm << "abc"; }
  EXPECT_NE(error_of(dir.path("bomb.ppm")).find("30000 x 30000 pixels"), std::string::npos);
  const uint8_t tif[] = {'I', 'I', 42, 0, 8, 0, 0, 0, 2, 0, 0, 1, 4, 0, 1, 0, 0, 0, 0x30, 0x75, 0, 0,
                         1, 1, 4, 0, 1, 0, 0, 0, 0x30, 0x75, 0, 0, 0, 0, 0, 0};
  { std::ofstream(dir.path("bomb.tiff"), std::ios::binary).write(reinterpret_cast<const char*>(tif), sizeof tif); }
  EXPECT_NE(error_of(dir.path("bomb.tiff")).find("30000 x 30000 pixels"), std::string::npos);
  std::vector<uint8_t> webp;
  cv::imencode(".webp", small, webp);
  ASSERT_GE(webp.size(), 32u);
  o.max_pixels = 1 << 20;
  const bool lossless = std::string(webp.begin() + 12, webp.begin() + 16) == "VP8L";
  if (lossless) {
    webp[21] = webp[22] = 0xFF;
    webp[23] = 0xFF;
    webp[24] = (webp[24] & 0xF0) | 0x0F;
  } else {
    webp[26] = webp[28] = 0xFF;
    webp[27] = webp[29] = 0x3F;
  }
  { std::ofstream(dir.path("bomb.webp"), std::ios::binary).write(reinterpret_cast<const char*>(webp.data()), webp.size()); }
  EXPECT_NE(error_of(dir.path("bomb.webp"), o).find(lossless ? "16384 x 16384 pixels" : "16383 x 16383 pixels"),
            std::string::npos);
}

// Crop and scale: coordinates in the crop's frame, in original pixel units.
TEST(Raster, CropAndScaleKeepTheFrame) {
  TempDir dir;
  cv::Mat img(100, 200, CV_8UC1, cv::Scalar(255));
  cv::rectangle(img, {120, 40}, {139, 59}, cv::Scalar(0), cv::FILLED);
  const std::string path = write_image(dir, "r.png", img);
  RasterOptions o;
  o.crop = {100, 20, 60, 60};
  const RasterPoints c = read_image_points(path, o);
  EXPECT_EQ(c.points.width, 60);
  EXPECT_EQ(c.points.points.size(), 400u);
  double cx = 0, m = 0;
  for (const WeightedPoint& p : c.points.points) { cx += p.mass * p.x; m += p.mass; }
  EXPECT_NEAR(cx / m, 30, 1e-9);  // the square spans 20..40 in the crop
  o.crop = {};
  o.scale = 0.5;
  const RasterPoints s = read_image_points(path, o);
  EXPECT_EQ(s.points.width, 200);
  double sx = 0, sm = 0;
  for (const WeightedPoint& p : s.points.points) { sx += p.mass * p.x; sm += p.mass; }
  EXPECT_NEAR(sx / sm, 130, 0.5);
  EXPECT_NEAR(sm, m, 0.05 * m);  // mass is per area, so it survives the downscale
  o.crop = {150, 50, 100, 100};
  o.scale = 1;
  EXPECT_NE(error_of(path, o).find("crop rectangle"), std::string::npos);
}

// Which tone is ink is decided on the whole page: a crop that is mostly ink (a dark band on a
// white page, a strip of paper along it) still reads the dark band as ink, not the strip.
TEST(Raster, CropOfMostlyInkKeepsThePagesPolarity) {
  TempDir dir;
  cv::Mat img(100, 200, CV_8UC1, cv::Scalar(255));
  cv::rectangle(img, {100, 0}, {139, 99}, cv::Scalar(0), cv::FILLED);  // 40 px of ink
  const std::string path = write_image(dir, "band.png", img);
  RasterOptions o;
  o.crop = {90, 0, 50, 100};  // 10 px of paper, then 40 of the band
  const RasterPoints c = read_image_points(path, o);
  EXPECT_FALSE(c.inverted);
  ASSERT_FALSE(c.points.points.empty());
  for (const WeightedPoint& p : c.points.points) EXPECT_GE(p.x, 10);  // on the band, none on the paper
  EXPECT_EQ(c.points.points.size(), 4000u);
  o.polarity = Polarity::LightInk;  // asked for, the paper is the ink
  const RasterPoints l = read_image_points(path, o);
  EXPECT_TRUE(l.inverted);
  for (const WeightedPoint& p : l.points.points) EXPECT_LT(p.x, 10);
}

// Which tone is ink comes from structure, not from the page's brightness: dark lines on a page
// that a shadow darkens below mid-gray over most of its area are dark ink (read by area they
// were light ink, and the shadow's edge was traced); light lines on a dark page are light ink.
TEST(Raster, ShadowedPageKeepsItsDarkInk) {
  TempDir dir;
  cv::Mat img(240, 320, CV_8UC1, cv::Scalar(175));  // lit paper
  cv::rectangle(img, {0, 0}, {229, 239}, cv::Scalar(100), cv::FILLED);  // a shadow over 72% of it
  cv::GaussianBlur(img, img, {0, 0}, 6);
  for (int y = 30; y < 240; y += 50) cv::line(img, {10, y}, {310, y}, cv::Scalar(25), 3);
  const std::string path = write_image(dir, "shadow.png", img);
  RasterOptions o;
  o.threshold_kind = ThresholdKind::Otsu;
  o.background_radius = 30;
  const RasterPoints rp = read_image_points(path, o);
  EXPECT_FALSE(rp.inverted);
  ASSERT_FALSE(rp.points.points.empty());
  size_t on_lines = 0;
  for (const WeightedPoint& p : rp.points.points) on_lines += std::fmod(p.y - 30 + 25, 50.0) > 25 - 4 && std::fmod(p.y - 30 + 25, 50.0) < 25 + 4;
  EXPECT_GT(on_lines, 0.95 * rp.points.points.size());
  cv::Mat inverse = 255 - img;
  const RasterPoints ri = read_image_points(write_image(dir, "inverse.png", inverse), o);
  EXPECT_TRUE(ri.inverted);
}

// A faint line on gray paper with grain: the threshold stays above the page's own noise
// (hysteresis: a pixel is ink where its group reaches well past it), and the faint ink weighs
// as dark ink would. Before, Otsu's threshold split the noise itself: most points were grain.
TEST(Raster, FaintLineOnNoisyPaperIsFoundAndWeighsAsInk) {
  TempDir dir;
  cv::Mat img(200, 300, CV_8UC1, cv::Scalar(205));
  cv::line(img, {20, 100}, {280, 100}, cv::Scalar(176), 2);
  cv::Mat noise(img.size(), CV_16SC1);
  cv::RNG rng(7);
  rng.fill(noise, cv::RNG::NORMAL, 0, 7);
  cv::Mat noisy;
  img.convertTo(noisy, CV_16SC1);
  noisy += noise;
  noisy.convertTo(img, CV_8UC1);
  const std::string path = write_image(dir, "faint.png", img);
  RasterOptions o = otvec::default_raster_options();
  o.stroke_widths = o.contract = false;
  const RasterPoints rp = read_image_points(path, o);
  EXPECT_FALSE(rp.inverted);
  ASSERT_GT(rp.points.points.size(), 300u);
  size_t near_line = 0;
  double heaviest = 0;
  for (const WeightedPoint& p : rp.points.points) {
    near_line += std::abs(p.y - 100.5) < 4 && p.x > 15 && p.x < 285;
    heaviest = std::max(heaviest, p.mass);
  }
  EXPECT_GT(near_line, 0.9 * rp.points.points.size()) << rp.points.points.size() << " points";
  EXPECT_GT(near_line, 400u);  // the line's 260 px, two rows of them mostly
  EXPECT_GT(heaviest, 0.9);    // its darkest pixels weigh as full ink
}

// Colour ink is measured from the paper's colour, not by luminance: a red line as light as its
// gray paper (with grain) is found, as are a yellow line on white and a blue one on yellow paper;
// a gray page's points are the same as before.
TEST(Raster, ColourLinesAreInkWhateverTheirLuminance) {
  TempDir dir;
  struct Case { cv::Scalar ink, paper; };
  // BGR: (255, 60, 140) RGB has the luminance of gray 128; #f0d000; blue on a yellow note.
  for (const Case& c : {Case{{140, 60, 255}, {128, 128, 128}}, Case{{0, 0xd0, 0xf0}, {255, 255, 255}},
                        Case{{255, 60, 60}, {80, 230, 250}}}) {
    cv::Mat img(200, 300, CV_8UC3, c.paper);
    cv::line(img, {20, 100}, {280, 100}, c.ink, 3);
    cv::Mat noise(img.size(), CV_16SC3), noisy;
    cv::RNG rng(3);
    rng.fill(noise, cv::RNG::NORMAL, 0, 4);
    img.convertTo(noisy, CV_16SC3);
    noisy += noise;
    noisy.convertTo(img, CV_8UC3);
    const RasterPoints rp = read_image_points(write_image(dir, "colour.png", img), otvec::default_raster_options());
    ASSERT_GT(rp.points.points.size(), 100u) << c.ink;
    size_t near_line = 0;
    double mass = 0;
    for (const WeightedPoint& p : rp.points.points) near_line += std::abs(p.y - 100) < 4, mass += p.mass;
    EXPECT_GT(near_line, 0.9 * rp.points.points.size()) << c.ink;
    EXPECT_GT(mass, 0.6 * 3 * 260) << c.ink;  // most of the line's area as full ink
  }
  // A red line on a transparent page (its pixels black with alpha 0, as many PNGs have them):
  // the page is white under them, the line ink.
  cv::Mat clear(200, 300, CV_8UC4, cv::Scalar(0, 0, 0, 0));
  cv::line(clear, {20, 100}, {280, 100}, cv::Scalar(0, 0, 255, 255), 3);
  const RasterPoints rp = read_image_points(write_image(dir, "clear.png", clear), otvec::default_raster_options());
  double mass = 0;
  size_t near_line = 0;
  for (const WeightedPoint& p : rp.points.points) near_line += std::abs(p.y - 100) < 4, mass += p.mass;
  EXPECT_FALSE(rp.inverted);
  EXPECT_GT(near_line, 0.9 * rp.points.points.size());
  EXPECT_GT(mass, 0.6 * 3 * 260);
}

// Stroke widths from the distance transform, and contraction onto the centreline.
TEST(Raster, SpeckFractionCountsBlobsNotStrokes) {
  TempDir dir;
  cv::Mat img(200, 200, CV_8UC1, cv::Scalar(255));
  cv::line(img, {20, 100}, {180, 100}, cv::Scalar(0), 5);
  RasterOptions o;
  o.threshold_kind = ThresholdKind::Value;
  o.threshold = 0.5;
  o.stroke_widths = true;
  EXPECT_EQ(read_image_points(write_image(dir, "line.png", img), o).speck_fraction, 0.0);
  // Add 3 x 3 specks: as many speck pixels as stroke pixels, give or take.
  const int stroke = cv::countNonZero(img < 128);
  int specks = 0;
  for (int y = 5; y < 195 && specks * 9 < stroke; y += 12)
    for (int x = 5; x < 195 && specks * 9 < stroke; x += 12)
      if (std::abs(y - 100) > 8) {
        cv::rectangle(img, {x, y}, {x + 2, y + 2}, cv::Scalar(0), cv::FILLED);
        ++specks;
      }
  const double f = read_image_points(write_image(dir, "specks.png", img), o).speck_fraction;
  EXPECT_NEAR(f, 0.5, 0.05);
}

TEST(Raster, StrokeWidthsAndContraction) {
  TempDir dir;
  cv::Mat img(80, 200, CV_8UC1, cv::Scalar(255));
  cv::rectangle(img, {20, 30}, {179, 40}, cv::Scalar(0), cv::FILLED);  // 11 px tall band, centre y = 35.5
  RasterOptions o;
  o.threshold_kind = ThresholdKind::Otsu;
  o.stroke_widths = true;
  o.contract = true;
  const RasterPoints rp = read_image_points(write_image(dir, "band.png", img), o);
  int on_axis = 0, inner = 0;
  for (const WeightedPoint& p : rp.points.points) {
    if (p.x < 30 || p.x > 170) continue;  // away from the ends
    ++inner;
    EXPECT_NEAR(p.width, 11, 1.0);
    if (std::abs(p.y - 35.5) < 0.01) ++on_axis;
  }
  EXPECT_EQ(on_axis, inner);
  cv::rectangle(img, {20, 30}, {179, 41}, cv::Scalar(0), cv::FILLED);  // 12 px: the axis is between pixels
  for (const WeightedPoint& p : read_image_points(write_image(dir, "band12.png", img), o).points.points) {
    if (p.x > 30 && p.x < 170) {
      EXPECT_NEAR(p.y, 36, 0.01);
      EXPECT_NEAR(p.width, 12, 0.5);
    }
  }
}

// A pixel goes to the axis of its own stroke, not to that of a thinner stroke across a gap that
// is nearer to it: the nearest ridge pixel is sought through the ink (the chamfer mask's knight
// moves may jump a gap of one pixel, not two). An 11 px band, two rows of page, a 1 px line: the
// band's edge row is 3 px from the line's axis and 5 px from its own.
TEST(Raster, PixelsGoToTheAxisOfTheirOwnStroke) {
  TempDir dir;
  cv::Mat img(80, 200, CV_8UC1, cv::Scalar(255));
  cv::rectangle(img, {20, 30}, {179, 40}, cv::Scalar(0), cv::FILLED);  // centre y = 35.5
  cv::line(img, {20, 43}, {179, 43}, cv::Scalar(0));                    // centre y = 43.5
  RasterOptions o;
  o.threshold_kind = ThresholdKind::Otsu;
  o.stroke_widths = true;
  o.contract = true;
  const RasterPoints rp = read_image_points(write_image(dir, "two.png", img), o);
  // The points are those of the kept pixels, in row-major order.
  size_t i = 0;
  int checked = 0;
  for (int y = 0; y < img.rows; ++y)
    for (int x = 0; x < img.cols; ++x) {
      if (img.at<uint8_t>(y, x) != 0) continue;
      ASSERT_LT(i, rp.points.points.size());
      const WeightedPoint& p = rp.points.points[i++];
      if (x < 30 || x > 170) continue;  // away from the ends
      ++checked;
      const bool band = y <= 40;
      EXPECT_NEAR(p.y, band ? 35.5 : 43.5, 0.01) << "pixel " << x << ", " << y;
      EXPECT_NEAR(p.width, band ? 11 : 1, 1.0) << "pixel " << x << ", " << y;
    }
  EXPECT_EQ(i, rp.points.points.size());
  EXPECT_EQ(checked, 141 * 12);
}

// Pinholes: white pixels inside a stroke (salt noise) leave its centreline and width as they are.
TEST(Raster, PinholesInAStrokeDoNotMoveItsCentreline) {
  TempDir dir;
  cv::Mat img(80, 200, CV_8UC1, cv::Scalar(255));
  cv::rectangle(img, {20, 30}, {179, 40}, cv::Scalar(0), cv::FILLED);  // 11 px tall, centre y = 35.5
  for (int x = 40; x < 160; x += 20) img.at<uint8_t>(35 + (x / 20) % 3 - 1, x) = 255;  // on and beside the axis
  RasterOptions o;
  o.threshold_kind = ThresholdKind::Otsu;
  o.stroke_widths = true;
  o.contract = true;
  const RasterPoints rp = read_image_points(write_image(dir, "holes.png", img), o);
  for (const WeightedPoint& p : rp.points.points) {
    if (p.x < 30 || p.x > 170) continue;
    EXPECT_NEAR(p.y, 35.5, 0.01) << "at x " << p.x;
    EXPECT_NEAR(p.width, 11, 1.0) << "at x " << p.x;
  }
}

// The speck fraction against its definition computed with OpenCV's labelling: the share of
// the mask's ink in 8-connected blobs whose area is at most twice the square of their width
// (twice the largest distance to the page in them). Random strokes and specks of many sizes.
TEST(Raster, SpeckFractionIsThatOfItsDefinition) {
  TempDir dir;
  for (int seed = 1; seed <= 6; ++seed) {
    std::mt19937 rng(seed);
    cv::Mat img(100 + 10 * seed, 140, CV_8UC1, cv::Scalar(255));
    std::uniform_int_distribution<int> ux(0, img.cols - 1), uy(0, img.rows - 1), th(1, 9), sz(0, 6);
    for (int k = 0; k < 2 + seed; ++k) cv::line(img, {ux(rng), uy(rng)}, {ux(rng), uy(rng)}, cv::Scalar(0), th(rng));
    for (int k = 0; k < 30 * seed; ++k) {
      const cv::Point p(ux(rng), uy(rng));
      cv::rectangle(img, p, p + cv::Point(sz(rng), sz(rng)), cv::Scalar(0), cv::FILLED);
    }
    RasterOptions o;
    o.threshold_kind = ThresholdKind::Value;
    o.threshold = 0.5;
    o.stroke_widths = true;
    const RasterPoints rp = read_image_points(write_image(dir, "specks.png", img), o);
    cv::Mat ink(rp.mask.height, rp.mask.width, CV_8U), labels, stats, centroids, dist;
    for (int y = 0; y < ink.rows; ++y)
      for (int x = 0; x < ink.cols; ++x) ink.at<uint8_t>(y, x) = rp.mask.ink[static_cast<size_t>(y) * ink.cols + x] ? 255 : 0;
    cv::distanceTransform(ink, dist, cv::DIST_L2, cv::DIST_MASK_5);
    const int n = cv::connectedComponentsWithStats(ink, labels, stats, centroids, 8, CV_32S);
    std::vector<float> radius(n, 0);
    for (int y = 0; y < ink.rows; ++y)
      for (int x = 0; x < ink.cols; ++x) {
        float& r = radius[labels.at<int>(y, x)];
        r = std::max(r, dist.at<float>(y, x));
      }
    double speck = 0, total = 0;
    for (int i = 1; i < n; ++i) {
      const double area = stats.at<int>(i, cv::CC_STAT_AREA), width = 2.0 * radius[i];
      total += area;
      if (area <= 2 * width * width) speck += area;
    }
    EXPECT_GT(speck, 0) << "seed " << seed;
    EXPECT_LT(speck, total) << "seed " << seed;
    EXPECT_DOUBLE_EQ(rp.speck_fraction, speck / total) << "seed " << seed;
  }
}

TEST(Raster, PinholesFilledAreThoseOfTheirDefinition) {
  // The mask's pinholes, against their definition computed the long way with OpenCV: page
  // components (4-connected) of at most 4 pixels, filled where, with all of them filled, the
  // distance transform (L2, 5 x 5 mask) reaches 2 or more in them. Random strokes, salt and
  // pepper, and ink along the image's edges (holes touching the border).
  TempDir dir;
  for (int seed = 1; seed <= 6; ++seed) {
    std::mt19937 rng(seed);
    cv::Mat img(90 + 10 * seed, 120, CV_8UC1, cv::Scalar(255));
    std::uniform_int_distribution<int> ux(0, img.cols - 1), uy(0, img.rows - 1), th(2, 12);
    for (int k = 0; k < 8; ++k) cv::line(img, {ux(rng), uy(rng)}, {ux(rng), uy(rng)}, cv::Scalar(0), th(rng));
    cv::rectangle(img, {0, 0}, {img.cols - 1, 6}, cv::Scalar(0), cv::FILLED);
    cv::rectangle(img, {0, 0}, {6, img.rows - 1}, cv::Scalar(0), cv::FILLED);
    std::uniform_real_distribution<double> u(0, 1);
    for (int y = 0; y < img.rows; ++y)
      for (int x = 0; x < img.cols; ++x) {
        const double r = u(rng);
        if (r < 0.02 * seed) img.at<uint8_t>(y, x) = 255;
        else if (r > 1 - 0.01 * seed) img.at<uint8_t>(y, x) = 0;
      }
    RasterOptions o;
    o.threshold_kind = ThresholdKind::Value;
    o.threshold = 0.5;
    o.stroke_widths = true;
    const RasterPoints rp = read_image_points(write_image(dir, "salt.png", img), o);
    // The definition.
    cv::Mat ink = img < 128, page = img >= 128, labels, stats, centroids, filled = ink.clone(), dist;
    const int n = cv::connectedComponentsWithStats(page, labels, stats, centroids, 4, CV_32S);
    std::vector<char> small(n, 0);
    for (int i = 1; i < n; ++i) small[i] = stats.at<int>(i, cv::CC_STAT_AREA) <= 4;
    for (int y = 0; y < img.rows; ++y)
      for (int x = 0; x < img.cols; ++x)
        if (page.at<uint8_t>(y, x) && small[labels.at<int>(y, x)]) filled.at<uint8_t>(y, x) = 255;
    cv::distanceTransform(filled, dist, cv::DIST_L2, cv::DIST_MASK_5);
    std::vector<float> depth(n, 0);
    for (int y = 0; y < img.rows; ++y)
      for (int x = 0; x < img.cols; ++x)
        if (page.at<uint8_t>(y, x)) depth[labels.at<int>(y, x)] = std::max(depth[labels.at<int>(y, x)], dist.at<float>(y, x));
    size_t holes = 0, differ = 0;
    for (int y = 0; y < img.rows; ++y)
      for (int x = 0; x < img.cols; ++x) {
        const bool in_page = page.at<uint8_t>(y, x) != 0;
        const int l = labels.at<int>(y, x);
        const bool expect = !in_page || (small[l] && depth[l] >= 2.0f);
        holes += in_page && expect;
        differ += rp.mask.covers(x + 0.5, y + 0.5) != expect;
      }
    EXPECT_EQ(differ, 0u) << "seed " << seed;
    EXPECT_GT(holes, 0u) << "seed " << seed;
  }
}

TEST(Raster, MaskShowsTheInkWithPinholesFilled) {
  // The mask the clean-up steps consult: ink where the stroke is (its salt holes filled), paper
  // elsewhere, in frame units also when the image is downscaled.
  TempDir dir;
  cv::Mat img(80, 200, CV_8UC1, cv::Scalar(255));
  cv::rectangle(img, {20, 30}, {179, 40}, cv::Scalar(0), cv::FILLED);
  img.at<uint8_t>(35, 100) = 255;  // a pinhole in the middle of the stroke
  RasterOptions o;
  o.threshold_kind = ThresholdKind::Otsu;
  o.stroke_widths = true;
  const std::string path = write_image(dir, "mask.png", img);
  const RasterPoints rp = read_image_points(path, o);
  ASSERT_EQ(rp.mask.width, 200);
  ASSERT_EQ(rp.mask.height, 80);
  EXPECT_TRUE(rp.mask.covers(100.5, 35.5));   // the filled pinhole
  EXPECT_TRUE(rp.mask.covers(20.5, 30.5));
  EXPECT_FALSE(rp.mask.covers(100.5, 28.5));  // paper just above the stroke
  EXPECT_FALSE(rp.mask.covers(-1, 35));       // outside the image
  EXPECT_EQ(rp.mask.count(), 160u * 11u);
  o.scale = 0.5;
  const RasterPoints half = read_image_points(path, o);
  EXPECT_EQ(half.mask.width, 100);
  EXPECT_TRUE(half.mask.covers(100.5, 35.5));
  EXPECT_FALSE(half.mask.covers(100.5, 20.5));
  // Without stroke widths there is no mask.
  o.stroke_widths = false;
  EXPECT_EQ(read_image_points(path, o).mask.width, 0);
}

TEST(Raster, MergedPointsKeepTheirMassAndCentre) {
  // A stroke 9 px wide: contraction piles its pixels onto the axis; merging those within a
  // quarter pixel leaves fewer points with the same total mass and centre of mass.
  TempDir dir;
  cv::Mat img(60, 300, CV_8UC1, cv::Scalar(255));
  cv::line(img, {20, 20}, {280, 40}, cv::Scalar(0), 9, cv::LINE_AA);
  RasterOptions o;
  o.threshold_kind = ThresholdKind::Otsu;
  o.stroke_widths = true;
  o.contract = true;
  const std::string path = write_image(dir, "wide.png", img);
  const RasterPoints all = read_image_points(path, o);
  o.merge_cell = 0.25;
  const RasterPoints merged = read_image_points(path, o);
  o.merge_min_points = all.points.points.size();  // not more than that: left alone
  EXPECT_EQ(read_image_points(path, o).points.points.size(), all.points.points.size());
  ASSERT_LT(merged.points.points.size(), all.points.points.size() / 2);
  auto moments = [](const std::vector<WeightedPoint>& pts) {
    std::array<double, 4> m{};  // mass, x, y, width, mass-weighted
    for (const WeightedPoint& p : pts) m[0] += p.mass, m[1] += p.mass * p.x, m[2] += p.mass * p.y, m[3] += p.mass * p.width;
    return m;
  };
  const auto a = moments(all.points.points), b = moments(merged.points.points);
  EXPECT_NEAR(b[0], a[0], 1e-9 * a[0]);
  for (int k = 1; k < 4; ++k) EXPECT_NEAR(b[k] / b[0], a[k] / a[0], 1e-9 * std::abs(a[k] / a[0]));
  // Each merged point lies within its cell: no farther than a cell's diagonal from an input point.
  for (const WeightedPoint& p : merged.points.points) {
    double best = 1e9;
    for (const WeightedPoint& q : all.points.points) best = std::min(best, std::hypot(p.x - q.x, p.y - q.y));
    EXPECT_LE(best, 0.25 * std::sqrt(2.0) + 1e-9);
  }
  o.merge_cell = -1;
  EXPECT_THROW(read_image_points(path, o), InvalidInput);
}

TEST(Raster, LargeImagesReadAlike) {
  // Images whose buffers go on huge pages (over 4 MB: a 2400 x 1000 float map) give the same
  // centreline as a small one with the same stroke.
  TempDir dir;
  auto line_points = [&](int w, const std::string& name) {
    cv::Mat img(1000, w, CV_8UC1, cv::Scalar(255));
    cv::rectangle(img, {100, 500}, {299, 506}, cv::Scalar(0), cv::FILLED);  // 7 px tall, axis y = 503.5
    RasterOptions o;
    o.threshold_kind = ThresholdKind::Otsu;
    o.stroke_widths = true;
    o.contract = true;
    return read_image_points(write_image(dir, name, img), o).points.points;
  };
  const auto big = line_points(2400, "big.png"), small = line_points(400, "small.png");
  ASSERT_EQ(big.size(), small.size());
  for (size_t i = 0; i < big.size(); ++i) {
    EXPECT_EQ(big[i].x, small[i].x);
    EXPECT_EQ(big[i].y, small[i].y);
    EXPECT_EQ(big[i].width, small[i].width);
  }
}

// End to end: a polygon drawn 3 px wide vectorizes to its corners within 1.5 px.
TEST(Raster, DrawnPolygonGivesItsCorners) {
  TempDir dir;
  const std::vector<cv::Point> corners = {{30, 30}, {170, 40}, {150, 160}, {40, 140}};
  RasterOptions o;
  o.threshold_kind = ThresholdKind::Otsu;
  o.stroke_widths = true;
  o.contract = true;
  const RasterPoints rp = read_image_points(write_image(dir, "poly.png", draw_polygon(200, 200, corners, 3)), o);
  ReconstructOptions eo;
  eo.target_vertices = 4;
  const ReconstructResult res = reconstruct(rp.points.points, eo);
  ASSERT_EQ(res.result.vertices.size(), 4u);
  EXPECT_EQ(res.result.edges.size(), 4u);
  for (const cv::Point& c : corners) {
    double best = 1e300;
    for (const Vec2& v : res.result.vertices) best = std::min(best, std::hypot(v.x - (c.x + 0.5), v.y - (c.y + 0.5)));
    EXPECT_LT(best, 1.5) << c.x << "," << c.y;
  }
}

// Regression (found by fuzzing): a large solid blob made the ridge pruning quadratic in its width.
TEST(Raster, LargeBlobIsLinear) {
  TempDir dir;
  cv::Mat img(700, 700, CV_8UC1, cv::Scalar(255));
  cv::rectangle(img, {20, 20}, {679, 679}, cv::Scalar(0), cv::FILLED);
  RasterOptions o;
  o.stroke_widths = o.contract = true;
  o.threshold_kind = ThresholdKind::Otsu;
  o.polarity = Polarity::DarkInk;  // the blob is most of the page
  const RasterPoints rp = read_image_points(write_image(dir, "blob.png", img), o);
  EXPECT_EQ(rp.points.points.size(), 660u * 660u);
  for (size_t i = 0; i < rp.points.points.size(); i += 997) EXPECT_GT(rp.points.points[i].width, 600);
}

// A file's bytes take its size in memory, not the 16 MB chunks it is read by (a 1 MB page held
// 17 MB through the whole front end).
TEST(Raster, AFilesBytesTakeItsSize) {
  TempDir dir;
  const std::string path = dir.path("page.bin");
  std::vector<char> data(300000, 7);
  std::ofstream(path, std::ios::binary).write(data.data(), static_cast<std::streamsize>(data.size()));
  const std::vector<uint8_t> bytes = detail::read_image_file(path, uint64_t{1} << 30);
  ASSERT_EQ(bytes.size(), data.size());
  EXPECT_EQ(bytes[299999], 7);
  EXPECT_LE(bytes.capacity(), data.size() + 1);
}

TEST(Raster, PageDistanceIsOpenCVsDistanceTransform) {
  // The front end's own transform gives OpenCV's floats to the last bit (L2, 5 x 5 mask): random
  // masks of several densities and shapes, strokes, ink along the borders, no page at all (every
  // pixel far), no ink, and a row or a column alone.
  std::vector<cv::Mat> masks;
  for (int seed = 1; seed <= 8; ++seed) {
    std::mt19937 rng(seed);
    cv::Mat m(40 + 17 * seed, 30 + 23 * seed, CV_8UC1, cv::Scalar(0));
    std::uniform_int_distribution<int> ux(0, m.cols - 1), uy(0, m.rows - 1), th(1, 25);
    for (int k = 0; k < 3 + seed; ++k) cv::line(m, {ux(rng), uy(rng)}, {ux(rng), uy(rng)}, cv::Scalar(255), th(rng));
    if (seed % 2) cv::rectangle(m, {0, 0}, {m.cols - 1, m.rows - 1}, cv::Scalar(255), 3);
    std::uniform_real_distribution<double> u(0, 1);
    for (int y = 0; y < m.rows; ++y)
      for (int x = 0; x < m.cols; ++x)
        if (u(rng) < 0.01 * seed) m.at<uint8_t>(y, x) = u(rng) < 0.5 ? 0 : 7;  // any non-zero is ink
    masks.push_back(m);
  }
  masks.push_back(cv::Mat(33, 47, CV_8UC1, cv::Scalar(255)));
  masks.push_back(cv::Mat(33, 47, CV_8UC1, cv::Scalar(0)));
  cv::Mat row(1, 60, CV_8UC1, cv::Scalar(255)), col(60, 1, CV_8UC1, cv::Scalar(255)), one(1, 1, CV_8UC1, cv::Scalar(255));
  row.at<uint8_t>(0, 20) = col.at<uint8_t>(20, 0) = 0;
  masks.push_back(row);
  masks.push_back(col);
  masks.push_back(one);
  cv::Mat big(3000, 2000, CV_8UC1, cv::Scalar(255));  // distances over 2^24 in fixed point
  big.at<uint8_t>(0, 0) = 0;
  masks.push_back(big);
  for (size_t i = 0; i < masks.size(); ++i) {
    cv::Mat want;
    cv::distanceTransform(masks[i], want, cv::DIST_L2, cv::DIST_MASK_5);
    const cv::Mat got = detail::page_distance(masks[i]);
    ASSERT_EQ(got.size(), want.size()) << "mask " << i;
    ASSERT_EQ(got.type(), CV_32F) << "mask " << i;
    size_t differ = 0;
    for (int y = 0; y < want.rows; ++y)
      for (int x = 0; x < want.cols; ++x) differ += std::memcmp(&got.at<float>(y, x), &want.at<float>(y, x), sizeof(float)) != 0;
    EXPECT_EQ(differ, 0u) << "mask " << i << " (" << want.cols << " x " << want.rows << ")";
  }
}
