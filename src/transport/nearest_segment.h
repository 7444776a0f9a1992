#pragma once
// The first step of the point-to-simplex assignment (Sec. 2.4): each point's nearest segment.

#include <cstdint>
#include <vector>

namespace otvec::detail {

// A segment a + u e, u in [0, 1], with 1 / |e|^2 (0 for a point) and the region edge it stands for.
struct Segment {
  double ax, ay, ex, ey, inv_len2;
  int edge;
};

// For each point (xs[k], ys[k]), k < n: d[k] its squared distance to the nearest of the
// segments, and s[k] that segment's index (the first of equals; 0 and infinity with no segment).
// The same results on every processor (for finite coordinates): vector versions where it has
// them, with the same arithmetic.
void nearest_segments(const Segment* segments, int count, const double* xs, const double* ys, int n, double* d,
                      int64_t* s);

// The same, one point and segment at a time (the reference the vector versions must match).
void nearest_segments_scalar(const Segment* segments, int count, const double* xs, const double* ys, int n,
                             double* d, int64_t* s);

// Every version of nearest_segments this processor runs, by name (for tests).
using NearestSegments = void (*)(const Segment*, int, const double*, const double*, int, double*, int64_t*);
struct NearestSegmentsVersion {
  const char* name;
  NearestSegments run;
};
std::vector<NearestSegmentsVersion> nearest_segments_versions();

} // namespace otvec::detail
