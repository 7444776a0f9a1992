#pragma once
//! \file point_set.h
//! Mass-weighted 2D point sets and their plain-text form.

#include "otvec/geometry.h"

#include <cstddef>
#include <cstdint>
#include <iosfwd>
#include <random>
#include <string>
#include <vector>

namespace otvec {

//! A weighted point set with the frame it came from.
struct PointSet {
  std::vector<WeightedPoint> points;  //!< the points
  double width = 0;   //!< frame width (image width in pixels), 0 when the input had no frame
  double height = 0;  //!< frame height (image height in pixels), 0 when the input had no frame

  //! Sum of all masses.
  double total_mass() const;
  //! True when the set came from an image (it has a frame).
  bool has_frame() const { return width > 0 && height > 0; }
};

//! A uniform random subset of at most `max_points` of the points offered one by one (reservoir
//! sampling), seeded: the subset read_point_set keeps.
class PointReservoir {
 public:
  PointReservoir(size_t max_points, uint64_t seed);  //!< max_points 0: keep all
  void offer(const WeightedPoint& p);               //!< the next point
  std::vector<WeightedPoint> take() { return std::move(kept_); }  //!< the points kept, once
 private:
  size_t max_ = 0, seen_ = 0;
  std::mt19937_64 rng_;
  std::vector<WeightedPoint> kept_;
};

//! \brief Reads a text point set: one point a line, `x y` or `x y mass`, separated by
//! spaces, tabs or commas; `#` starts a comment; blank lines are skipped.
//! \param name the file name used in error messages
//! \throw InvalidInput naming the file and line for a non-number, a missing coordinate,
//!        NaN or infinity, a mass <= 0, or an empty set
//! \param max_points when > 0, keep a seeded uniform random subset of at most this many points,
//!        streaming (memory bounded by max_points, whatever the file's size)
PointSet read_point_set(std::istream& in, const std::string& name, size_t max_points = 0, uint64_t seed = 1);

//! \brief Reads a text point set from a file (see the stream overload).
//! \throw IoError when the file cannot be opened; InvalidInput as the stream overload
PointSet read_point_set_file(const std::string& path, size_t max_points = 0, uint64_t seed = 1);

//! Writes a point set in the format read_point_set accepts (`x y mass` a line).
void write_point_set(std::ostream& out, const PointSet& set);

} // namespace otvec
