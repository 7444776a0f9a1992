#pragma once
// Small synthetic inputs and checks shared by the tests.

#include "otvec/reconstruct.h"

#include <cstdint>
#include <vector>

namespace otvec::test {

//! n points spread uniformly (evenly spaced by arc length) along a closed or open polyline.
std::vector<WeightedPoint> sample_polyline(const std::vector<Vec2>& corners, bool closed, int n);

//! Adds isotropic Gaussian noise of standard deviation sigma to every point (seeded).
void add_noise(std::vector<WeightedPoint>& points, double sigma, uint64_t seed);

//! Appends n uniform outliers in the box [x0, x1] x [y0, y1] (seeded).
void add_outliers(std::vector<WeightedPoint>& points, int n, double x0, double y0, double x1, double y1,
                  uint64_t seed);

//! Corners of a regular star with `tips` points, outer radius r, inner radius r_in, centred at c.
std::vector<Vec2> star_corners(int tips, double r, double r_in, Vec2 c);

//! True when two segments of the result cross anywhere but at a shared endpoint (exact predicates).
bool has_crossing_edges(const Reconstruction& r);

//! Sum of the masses of edges, filtered edges and vertices.
double result_mass(const Reconstruction& r);

//! Degree of every vertex in the kept edges.
std::vector<int> degrees(const Reconstruction& r);

} // namespace otvec::test
