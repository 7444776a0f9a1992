#pragma once
// The transport-simplification engine: thesis chapter 3 on CGAL's 2D triangulation.
//
// State. Every input point (coincident points merged) is assigned to one edge of the
// triangulation, its nearest among the edges considered when it was last reassigned (Sec. 2.4);
// each edge record keeps its points (a run of the sample pool) and the cheaper of the two plans of Sec. 2.4:
// "solid" (the points go onto the edge's uniform measure) or "to endpoints" (each point goes to
// its nearest endpoint, which makes it part of that vertex's measure). Since both plans are local
// to one edge, the squared total cost of Eq. 2.6 is the sum of the records' costs. An edge with
// a pin (a bounding-box corner) as an endpoint is never solid and sends its points to its other
// endpoint, so that pins never carry mass.
//
// A half-edge collapse (src -> dst) re-triangulates the star polygon of src without src: first
// the flips of Sec. 3.3.1 (on the ring polygon alone), then a fan from dst. The points of every
// edge of the old star are reassigned to their nearest edge of the new triangles, and the change
// of cost is delta = (new cost of those edges) - (old cost of the star's edges). To a vertex
// target, candidates are first bounded (their points assigned, no edge planned) and planned in
// the order of their bounds until no bound is below the best delta found. By tolerance, on large
// inputs, the multiple-choice rounds are picked and simulated several at a time on all threads
// (a round's candidates whose star changed meanwhile simulated again), and the exhaustive
// queue's vertices that lost every possible collapse are evaluated again all at once.
//
// This header holds what the engine's parts (engine_*.cpp, one per section of the thesis)
// share: the constants of the engine and small geometric helpers.
#include "transport/engine.h"
#include "memory/huge_pages.h"
#include "otvec/errors.h"
#include <CGAL/Spatial_sort_traits_adapter_2.h>
#include <CGAL/hilbert_sort.h>
#include <algorithm>
#include <chrono>
#include <cmath>
#include <limits>
#include <numeric>
#include <stdexcept>
#include <thread>

namespace otvec::detail {
using otvec::reserve_on_huge_pages;

using Clock = std::chrono::steady_clock;
inline double seconds_since(Clock::time_point t0) {
  return std::chrono::duration<double>(Clock::now() - t0).count();
}

constexpr double kInf = std::numeric_limits<double>::infinity();
constexpr double kMaxCoordinate = 1e150;  // squared distances of such coordinates stay finite
constexpr double kMaxMass = 1e100, kMinMass = 1e-100;  // total and least mass: costs stay in range
constexpr double kMinExtent = 1e-100;     // below this the squared distances underflow
// Multiple choice gives way to the exhaustive queue when fewer than this share of its recent
// rounds (a moving average over about 1 / kRateWindow rounds) found a collapse.
constexpr double kMinSuccessRate = 0.15;
constexpr double kRateWindow = 0.02;
// To a vertex target, the exhaustive queue takes over at this many times the target (Sec. 3.6.2).
constexpr size_t kExhaustivePerTarget = 5;
// The grid T0 takes one point per cell of twice its side where the cell's points lie along a
// line crossing it: spread across under this share of its side, along it as wide as a segment
// this share of the wide cell's side long (a straight run's second vertex per cell would only
// be collapsed).
constexpr double kStraightSpread = 0.075;
constexpr double kStraightCover = 0.8;
// A connected group of edges with at least this share of all edges' mass is never a speck.
constexpr double kComponentShare = 0.02;
// Simulations run on several threads once a star holds about this many points, on inputs of at
// least kParallelMinPoints (below, a thread's wake-up costs more than the work it takes over).
constexpr double kParallelStarPoints = 32;
constexpr size_t kParallelMinPoints = 5000;
// Multiple choice by tolerance goes by batches of this many rounds on inputs of more than
// kBatchMinPoints distinct points (on smaller ones, one thread keeps up and a batch would only
// change the random picks).
constexpr size_t kBatchRounds = 8;
constexpr size_t kBatchMinPoints = 200000;
// The first plans of the records are made, and the points of T0's faces found, by blocks of
// this many records and points.
constexpr size_t kRecordBlock = 1024;
constexpr size_t kLocateBlock = 4096;
// The final relocation rounds evaluate this many vertices at once (on several threads).
constexpr size_t kRelocationBlock = 32;

// Squared distance from (px, py) to the segment (a, b).
inline double segment_distance2(double px, double py, const Point& a, const Point& b) {
  const double ex = b.x() - a.x(), ey = b.y() - a.y();
  const double qx = px - a.x(), qy = py - a.y();
  const double len2 = ex * ex + ey * ey;
  double u = len2 > 0 ? (qx * ex + qy * ey) / len2 : 0;
  u = std::clamp(u, 0.0, 1.0);
  const double dx = qx - u * ex, dy = qy - u * ey;
  return dx * dx + dy * dy;
}

inline double distance2(double px, double py, const Point& a) {
  const double dx = px - a.x(), dy = py - a.y();
  return dx * dx + dy * dy;
}

// Where the supporting line of (a, b) meets the line (src, dst): distance from dst (Sec. 3.3.1).
inline double blocking_distance(const Point& src, const Point& dst, const Point& a, const Point& b) {
  const double dx = src.x() - dst.x(), dy = src.y() - dst.y();
  const double ex = b.x() - a.x(), ey = b.y() - a.y();
  const double den = dx * ey - dy * ex;
  if (den == 0) return 0;
  const double s = ((a.x() - dst.x()) * ey - (a.y() - dst.y()) * ex) / den;
  return std::abs(s) * std::sqrt(dx * dx + dy * dy);
}

// The threads of a run: those asked for, or the cores (at most 8).
inline int thread_count(const ReconstructOptions& o) {
  const unsigned cores = std::max(1u, std::thread::hardware_concurrency());
  return static_cast<int>(o.threads > 0 ? o.threads : std::min(cores, 8u));
}

} // namespace otvec::detail
