#pragma once
//! \file geometry.h
//! The plane's core types: points, and points carrying mass.

namespace otvec {

//! A point of the plane.
struct Vec2 {
  double x = 0;
  double y = 0;
};

//! A point of the plane carrying a positive mass.
struct WeightedPoint {
  double x = 0;     //!< abscissa, input units
  double y = 0;     //!< ordinate, input units (for images: pixels, y pointing down)
  double mass = 1;  //!< mass, > 0
  double width = 0; //!< local stroke width of the ink here (0: unknown); edges take it as their width
};

} // namespace otvec
