// Areas of ink (see fill_regions.h).
#include "outline/fill_regions.h"

#include "raster/page_distance.h"

#include <opencv2/imgproc.hpp>

#include <algorithm>
#include <cmath>

namespace otvec::detail {
namespace {

// A region is an area when more than this share of it lies in discs of kThickPerStroke times the
// page's stroke half-width (and never in discs under kMinThickRadius pixels across: a few
// pixels' width is a stroke's, whatever the page's thinnest lines), and that thick part is not
// itself a stroke: kStrokeElongation times as long as it is wide.
constexpr double kThickShare = 0.5, kThickPerStroke = 2.0, kMinThickRadius = 3.0;
// ... and at its widest at least this many times as wide as those discs (not a dot or a blot a
// little wider than the strokes).
constexpr double kWidestPerThick = 2.5;
// A stroke is at least this many times as long as it is wide: its area is over this many squared
// widths at its widest.
constexpr double kStrokeElongation = 8.0;

// Axis pixels: as far from the page as the points a pixel before and after them across the
// stroke (along the distance's gradient), or where the distance is flat.
bool on_axis(const cv::Mat& d, int x, int y) {
  auto at = [&](int xx, int yy) { return xx < 0 || yy < 0 || xx >= d.cols || yy >= d.rows ? 0.f : d.at<float>(yy, xx); };
  auto bilinear = [&](double fx, double fy) {
    const int x0 = static_cast<int>(std::floor(fx)), y0 = static_cast<int>(std::floor(fy));
    const double ax = fx - x0, ay = fy - y0;
    return (1 - ay) * ((1 - ax) * at(x0, y0) + ax * at(x0 + 1, y0)) + ay * ((1 - ax) * at(x0, y0 + 1) + ax * at(x0 + 1, y0 + 1));
  };
  const double v = at(x, y);
  if (v <= 0) return false;
  const double gx = (at(x + 1, y) - at(x - 1, y)) / 2, gy = (at(x, y + 1) - at(x, y - 1)) / 2, g = std::hypot(gx, gy);
  if (g < 0.25) return true;
  return v >= bilinear(x + gx / g, y + gy / g) && v >= bilinear(x - gx / g, y - gy / g);
}

} // namespace

double narrowest_area_width() { return 2 * kWidestPerThick * kMinThickRadius - 1; }

FillRegions fill_regions(const InkMask& mask, bool all) {
  FillRegions out;
  if (mask.width <= 0 || mask.height <= 0) return out;
  cv::Mat ink(mask.height, mask.width, CV_8U);
  for (int y = 0; y < mask.height; ++y)
    for (int x = 0; x < mask.width; ++x) ink.at<uint8_t>(y, x) = mask.ink[static_cast<size_t>(y) * mask.width + x] ? 255 : 0;
  cv::Mat labels, stats, centroids;
  const int n = cv::connectedComponentsWithStats(ink, labels, stats, centroids, 8, CV_32S);
  std::vector<char> filled(n, 0);
  if (all) {
    for (int l = 1; l < n; ++l) filled[l] = 1;
  } else {
    // The distance to the page, the frame's edge counting as page (a region is as wide as it
    // is seen; an all-ink image is not infinitely wide). A view into the framed distances: a
    // copy would be another full-size float image.
    cv::Mat framed;
    cv::copyMakeBorder(ink, framed, 1, 1, 1, 1, cv::BORDER_CONSTANT, cv::Scalar(0));
    cv::Mat d = page_distance(framed)(cv::Rect(1, 1, ink.cols, ink.rows));
    framed.release();
    ink.release();
    // Each region's widest half-width, and the axis pixels' distances.
    std::vector<float> widest(n, 0);
    std::vector<std::pair<int, float>> axis;  // (region, distance)
    for (int y = 0; y < d.rows; ++y)
      for (int x = 0; x < d.cols; ++x) {
        const int l = labels.at<int>(y, x);
        if (l == 0) continue;
        widest[l] = std::max(widest[l], d.at<float>(y, x));
        if (on_axis(d, x, y)) axis.push_back({l, d.at<float>(y, x)});
      }
    // The page's strokes: the largest regions at least kStrokeElongation times as long as they
    // are wide (area over kStrokeElongation squared widths at their widest), together half the
    // area of all such regions (not the specks and scratches of a noisy page).
    std::vector<int> strokes;
    double stroke_area = 0;
    for (int l = 1; l < n; ++l) {
      const double area = stats.at<int>(l, cv::CC_STAT_AREA), w = 2.0 * widest[l];
      if (area >= kStrokeElongation * w * w) strokes.push_back(l), stroke_area += area;
    }
    std::sort(strokes.begin(), strokes.end(), [&](int a, int b) {
      const int aa = stats.at<int>(a, cv::CC_STAT_AREA), ab = stats.at<int>(b, cv::CC_STAT_AREA);
      return aa != ab ? aa > ab : a < b;
    });
    std::vector<char> is_stroke(n, 0);
    double taken = 0;
    for (const int l : strokes) {
      if (taken >= stroke_area / 2) break;
      is_stroke[l] = 1;
      taken += stats.at<int>(l, cv::CC_STAT_AREA);
    }
    std::vector<float> stroke;
    for (const auto& [l, v] : axis)
      if (is_stroke[l]) stroke.push_back(v);
    if (!stroke.empty()) {
      std::nth_element(stroke.begin(), stroke.begin() + stroke.size() / 2, stroke.end());
      out.stroke_radius = stroke[stroke.size() / 2];
    }
    const double r = std::max(kThickPerStroke * out.stroke_radius, kMinThickRadius);
    out.thick_radius = r;
    // The pixels within r of a pixel at least r from the page: the ink's opening by a disc of radius r.
    cv::Mat not_core(d.size(), CV_8U, cv::Scalar(255));
    bool any = false;
    for (int l = 1; l < n; ++l) any |= widest[l] >= kWidestPerThick * r;
    for (int y = 0; any && y < d.rows; ++y)
      for (int x = 0; x < d.cols; ++x)
        if (d.at<float>(y, x) >= r) not_core.at<uint8_t>(y, x) = 0;
    d.release();  // before the second distance image
    if (any) {
      const cv::Mat to_core = page_distance(not_core);
      std::vector<size_t> thick(n, 0);
      for (int y = 0; y < labels.rows; ++y)
        for (int x = 0; x < labels.cols; ++x) {
          const int l = labels.at<int>(y, x);
          if (l != 0 && to_core.at<float>(y, x) <= r) ++thick[l];
        }
      // Mostly thick, and its thick part not a stroke itself (a thick lace among thin lines).
      for (int l = 1; l < n; ++l) {
        const double w = 2.0 * widest[l];
        filled[l] = widest[l] >= kWidestPerThick * r && thick[l] > kThickShare * stats.at<int>(l, cv::CC_STAT_AREA) &&
                    thick[l] < kStrokeElongation * w * w;
      }
    }
  }
  for (int l = 1; l < n; ++l)
    if (filled[l]) ++out.regions, out.pixels += stats.at<int>(l, cv::CC_STAT_AREA);
  if (out.regions == 0) return out;
  out.fill.assign(mask.ink.size(), 0);
  for (int y = 0; y < mask.height; ++y)
    for (int x = 0; x < mask.width; ++x)
      out.fill[static_cast<size_t>(y) * mask.width + x] = filled[labels.at<int>(y, x)];
  return out;
}

} // namespace otvec::detail
