#pragma once
// The ink's width and its centerline: pinholes filled, the stroke width at every kept pixel and
// each pixel's mass moved onto the stroke's medial ridge ("ink has width"), contracted points
// merged by cell, and the share of the ink in specks.
#include "otvec/point_set.h"

#include <opencv2/core.hpp>

#include <vector>

namespace otvec::detail {

//! Fills pinholes in the ink mask (CV_8U, nonzero: ink): small blobs of page deep in the ink.
void fill_pinholes(cv::Mat& ink);

//! The stroke width of every kept pixel's point (pts in row-major order of the kept pixels,
//! first_point[y] the points before row y), and with `contract` its mass moved onto the ridge.
//! `dist` is the distance transform of `ink`; `unit_len` a pixel's length in frame units.
void assign_stroke_widths(const cv::Mat& kept, const cv::Mat& ink, const cv::Mat& dist, double unit_len, bool contract,
                          const std::vector<size_t>& first_point, std::vector<WeightedPoint>& pts);

//! Merges the points within one square cell of side `cell` into one at their centre of mass.
void merge_close_points(std::vector<WeightedPoint>& pts, double cell);

//! Share of the kept pixels in specks: blobs no longer than twice their width.
double speck_fraction(const cv::Mat& kept, const cv::Mat& dist);

} // namespace otvec::detail
