// otvec's engine against CGAL's Optimal_transportation_reconstruction_2 on the same inputs.
#include "helpers.h"
#include "otvec/cgal_baseline.h"
#include "otvec/reconstruct.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cstdio>
#include <string>

using namespace otvec;
using namespace otvec::test;

namespace {

struct Shape {
  std::string name;
  std::vector<WeightedPoint> points;
  size_t target;
};

std::vector<Shape> shapes() {
  std::vector<Shape> out;
  auto star = sample_polyline(star_corners(5, 10, 4, {0, 0}), true, 1500);
  add_noise(star, 0.15, 1);
  out.push_back({"noisy star", star, 10});
  auto skyline = sample_polyline({{0, 0}, {0, 8}, {4, 8}, {4, 12}, {9, 12}, {9, 5}, {14, 5}, {14, 0}}, false, 1200);
  add_noise(skyline, 0.1, 2);
  add_outliers(skyline, 80, -2, -2, 16, 14, 3);
  out.push_back({"skyline with outliers", skyline, 8});
  auto cross = sample_polyline({{-10, -10}, {10, 10}}, false, 500);
  auto other = sample_polyline({{-10, 10}, {10, -10}}, false, 500);
  cross.insert(cross.end(), other.begin(), other.end());
  add_noise(cross, 0.2, 4);
  out.push_back({"crossing lines", cross, 5});
  auto square = sample_polyline({{0, 0}, {10, 0}, {10, 10}, {0, 10}}, true, 800);
  add_noise(square, 0.3, 5);
  out.push_back({"noisy square", square, 4});
  return out;
}

} // namespace

// Our total transport cost is no worse than CGAL's (a few percent of slack for random choices),
// with the multiple-choice queue and with the exhaustive one. Multiple choice is random on both
// sides (and CGAL's results also depend on memory addresses), so each engine's cost there is
// the median over three seeds.
TEST(CgalAgreement, CostNoWorseThanCgal) {
  auto median = [](std::vector<double> v) {
    std::sort(v.begin(), v.end());
    return v[v.size() / 2];
  };
  // Under the sanitizers the exhaustive queues are left out: CGAL's is quadratic, 125 of the
  // sanitizer suite's 185 s (our exhaustive queue runs there in the property and reconstruct tests).
#ifdef OTVEC_SANITIZED
  for (size_t sample : {size_t(10)}) {
#else
  for (size_t sample : {size_t(10), size_t(0)}) {
#endif
    std::vector<double> ratios;
    const std::vector<uint64_t> seeds = sample ? std::vector<uint64_t>{3, 4, 5} : std::vector<uint64_t>{3};
    for (const Shape& s : shapes()) {
      std::vector<double> ours, theirs;
      for (uint64_t seed : seeds) {
        ReconstructOptions o;
        o.target_vertices = s.target;
        o.sample_size = sample;
        o.seed = seed;
        const ReconstructResult a = reconstruct(s.points, o);
        const ReconstructResult b = reconstruct_with_cgal(s.points, o);
        EXPECT_EQ(a.result.vertices.size(), b.result.vertices.size()) << s.name;
        ours.push_back(a.result.cost);
        theirs.push_back(b.result.cost);
      }
      const double ratio = median(ours) / median(theirs);
      ratios.push_back(ratio);
      std::printf("[ cost ] %-22s sample %2zu: otvec %.4f  cgal %.4f  ratio %.3f  (medians of %zu seeds)\n",
                  s.name.c_str(), sample, median(ours), median(theirs), ratio, seeds.size());
      EXPECT_LE(ratio, 1.15) << s.name;  // CGAL itself varies by about 10% from run to run
    }
    std::sort(ratios.begin(), ratios.end());
    EXPECT_LE(ratios[ratios.size() / 2], 1.03) << "median ratio, sample " << sample;
  }
}
