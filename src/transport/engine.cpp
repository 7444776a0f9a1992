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

namespace {

using Clock = std::chrono::steady_clock;
double seconds_since(Clock::time_point t0) {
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
// The grid T0 takes one point per cell of twice its side where the cell's points lie along a
// line crossing it: spread across under this share of its side, along it as wide as a segment
// this share of the wide cell's side long (on the benchmark's page: T0 56,000 -> 34,600
// vertices, the page a quarter faster, and nearer the drawn lines).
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
double segment_distance2(double px, double py, const Point& a, const Point& b) {
  const double ex = b.x() - a.x(), ey = b.y() - a.y();
  const double qx = px - a.x(), qy = py - a.y();
  const double len2 = ex * ex + ey * ey;
  double u = len2 > 0 ? (qx * ex + qy * ey) / len2 : 0;
  u = std::clamp(u, 0.0, 1.0);
  const double dx = qx - u * ex, dy = qy - u * ey;
  return dx * dx + dy * dy;
}

double distance2(double px, double py, const Point& a) {
  const double dx = px - a.x(), dy = py - a.y();
  return dx * dx + dy * dy;
}

// Where the supporting line of (a, b) meets the line (src, dst): distance from dst (Sec. 3.3.1).
double blocking_distance(const Point& src, const Point& dst, const Point& a, const Point& b) {
  const double dx = src.x() - dst.x(), dy = src.y() - dst.y();
  const double ex = b.x() - a.x(), ey = b.y() - a.y();
  const double den = dx * ey - dy * ex;
  if (den == 0) return 0;
  const double s = ((a.x() - dst.x()) * ey - (a.y() - dst.y()) * ex) / den;
  return std::abs(s) * std::sqrt(dx * dx + dy * dy);
}

// The threads of a run: those asked for, or the cores (at most 8).
int thread_count(const ReconstructOptions& o) {
  const unsigned cores = std::max(1u, std::thread::hardware_concurrency());
  return static_cast<int>(o.threads > 0 ? o.threads : std::min(cores, 8u));
}

} // namespace

Engine::Engine(const std::vector<WeightedPoint>& points, const ReconstructOptions& options)
    : opt_(options), rng_(options.seed), ws_(thread_count(options)), parallel_(thread_count(options)) {
  input_points_ = points.size();
  if (points.empty()) throw InvalidInput("reconstruct: the point set is empty");
  if (opt_.target_vertices == 0 && !(opt_.tolerance > 0) && !(opt_.tangential_tolerance > 0))
    throw InvalidInput("reconstruct: give a target vertex count or a tolerance");
  if (!(opt_.tolerance >= 0) || !(opt_.tangential_tolerance >= 0) || !(opt_.max_width >= 0) ||
      !(opt_.relevance >= 0) || !(opt_.width_slack >= 0 && opt_.width_slack <= 1))
    throw InvalidInput("reconstruct: tolerances, max_width and relevance must be >= 0, width_slack in [0, 1]");
  // Merge coincident points (sorted lexicographically), checking the input as we go.
  std::vector<int> order(points.size());
  for (size_t i = 0; i < points.size(); ++i) {
    const WeightedPoint& p = points[i];
    if (!std::isfinite(p.x) || !std::isfinite(p.y))
      throw InvalidInput("reconstruct: point " + std::to_string(i) + " has a non-finite coordinate");
    if (std::abs(p.x) > kMaxCoordinate || std::abs(p.y) > kMaxCoordinate)
      throw InvalidInput("reconstruct: point " + std::to_string(i) + " has a coordinate beyond 1e150 in magnitude (its squared distances would overflow)");
    if (!(p.mass > 0) || !std::isfinite(p.mass))
      throw InvalidInput("reconstruct: point " + std::to_string(i) + " has a mass that is not positive and finite");
  }
  {
    // Sorted with their coordinates beside them (no indirection to the points): the comparisons
    // are those of a sort of the indices alone, so std::sort gives the same order, ties too.
    struct Key { double x, y; int i; };
    std::vector<Key> keys(points.size());
    for (size_t i = 0; i < points.size(); ++i) keys[i] = {points[i].x, points[i].y, static_cast<int>(i)};
    std::sort(keys.begin(), keys.end(), [](const Key& a, const Key& b) { return a.x < b.x || (a.x == b.x && a.y < b.y); });
    for (size_t i = 0; i < keys.size(); ++i) order[i] = keys[i].i;
  }
  reserve_on_huge_pages(samples_, points.size());
  for (int i : order) {
    const WeightedPoint& p = points[i];
    const double wm = std::isfinite(p.width) && p.width > 0 ? p.width * p.mass : 0;
    if (!samples_.empty() && samples_.back().x == p.x && samples_.back().y == p.y) {
      samples_.back().m += p.mass;
      samples_.back().wm += wm;
    } else {
      samples_.push_back({p.x, p.y, p.mass, wm});
    }
    total_mass_ += p.mass;
  }
  // Masses and coordinates whose costs would overflow or vanish in doubles are refused, not
  // turned into an empty result (masses of 1e308 summed to infinity; 1e-320 gave no edge).
  {
    double x0 = samples_[0].x, x1 = x0, y0 = samples_[0].y, y1 = y0, lightest = samples_[0].m;
    for (const Sample& q : samples_) {
      x0 = std::min(x0, q.x), x1 = std::max(x1, q.x), y0 = std::min(y0, q.y), y1 = std::max(y1, q.y);
      lightest = std::min(lightest, q.m);
    }
    const double extent = std::max(x1 - x0, y1 - y0);
    if (!(total_mass_ <= kMaxMass)) throw InvalidInput("reconstruct: the masses add up to over 1e100: scale them down");
    if (lightest < kMinMass) throw InvalidInput("reconstruct: a mass is below 1e-100: scale the masses up");
    if (extent > 0 && extent < kMinExtent)
      throw InvalidInput("reconstruct: the points span less than 1e-100: scale the coordinates up");
    if (!(total_mass_ * extent * extent <= 1e300))
      throw InvalidInput("reconstruct: the transport costs would overflow (total mass times the squared extent over 1e300): "
                         "scale the masses or the coordinates down");
  }
  // Keep the samples in Hilbert order: the points of one edge then sit close in memory, and
  // the walks over an edge's list of points hit the cache.
  {
    // Each point beside its index (the sort moves them together: no look-up through an index);
    // the comparisons, hence the order, are those of a sort of the indices.
    std::vector<std::pair<Point, std::size_t>> where;
    reserve_on_huge_pages(where, samples_.size());
    for (std::size_t i = 0; i < samples_.size(); ++i) where.emplace_back(Point(samples_[i].x, samples_[i].y), i);
    using Traits = CGAL::Spatial_sort_traits_adapter_2<Kernel, CGAL::First_of_pair_property_map<std::pair<Point, std::size_t>>>;
    // On TBB's threads: the same splits as one thread's, the four quarters of each of the first
    // splits sorted side by side.
    CGAL::hilbert_sort<CGAL::Parallel_tag>(where.begin(), where.end(), Traits(), CGAL::Hilbert_sort_median_policy());
    std::vector<Sample> sorted;
    reserve_on_huge_pages(sorted, samples_.size());
    for (const auto& w : where) sorted.push_back(samples_[w.second]);
    samples_.swap(sorted);
  }
  distinct_ = samples_.size();
  stats_.input_points = points.size();
  stats_.distinct_points = distinct_;
}

int Engine::new_record(int a, int b) {
  int r;
  if (!free_records_.empty()) {
    r = free_records_.back();
    free_records_.pop_back();
    records_[r] = EdgeRecord{};
  } else {
    r = static_cast<int>(records_.size());
    records_.emplace_back();
  }
  records_[r].a = a;
  records_[r].b = b;
  records_[r].used = true;
  return r;
}

void Engine::free_record(int r) {
  records_[r].used = false;
  records_[r].count = 0;
  free_records_.push_back(r);
}

// Puts the samples into the pool record by record, sample s going to record record_of[s]
// (each record's run in decreasing s).
void Engine::lay_out_samples(const std::vector<int>& record_of) {
  for (EdgeRecord& rec : records_) rec.count = 0;
  for (int r : record_of) records_[r].count++;
  int first = 0;
  for (EdgeRecord& rec : records_) { rec.first = first; first += rec.count; rec.count = 0; }
  std::vector<Sample> laid;
  reserve_on_huge_pages(laid, 3 * distinct_ + 1024);  // a commit adds at most distinct_ before compaction
  laid.resize(samples_.size());
  for (size_t s = samples_.size(); s-- > 0;) {
    EdgeRecord& rec = records_[record_of[s]];
    laid[rec.first + rec.count++] = samples_[s];
  }
  samples_.swap(laid);
}

// Drops the runs of the pool that no record holds any more, keeping every run's order (hence
// every sum over it, and the results).
void Engine::compact_samples() {
  std::vector<Sample>& laid = spare_samples_;  // the pool before last, its pages still mapped
  laid.clear();
  reserve_on_huge_pages(laid, 3 * distinct_ + 1024);
  for (EdgeRecord& rec : records_) {
    if (!rec.used || rec.count == 0) continue;
    const int first = static_cast<int>(laid.size());
    laid.insert(laid.end(), samples_.begin() + rec.first, samples_.begin() + rec.first + rec.count);
    rec.first = first;
  }
  if (laid.size() != distinct_) throw std::logic_error("compact_samples: a sample is on no edge, or on two");
  samples_.swap(laid);
  ++version_;  // the workspaces' collected points name samples by their old places
  ++compactions_;
}

// --- Set-up (Sec. 3.2 and 3.6.1) ------------------------------------------------------------

// How many points make T0: those asked for, or all, or for a vertex target on a large input a
// multiple of the largest vertex count asked for (Sec. 3.6.1: relocation makes up for it).
size_t Engine::initial_point_count() const {
  const size_t n = samples_.size();
  if (opt_.init_points > 0) return std::min(opt_.init_points, n);
  if (opt_.target_vertices == 0 || opt_.init_per_vertex == 0) return n;
  size_t largest = opt_.target_vertices;
  for (size_t level : opt_.levels) largest = std::max(largest, level);
  return std::min(n, std::max(opt_.init_min, opt_.init_per_vertex * largest));
}

// The grid cell of T0 when stopping by tolerance: the one asked for, or on a large input four
// times the tolerance (a vertex every few tolerances along a line is as good a start as every
// point: the collapses remove the others and relocation places corners; on the 4000 x 3000
// benchmark page, 1.05 M points, it leaves the cost unchanged and takes a third of the time).
double Engine::initial_cell() const {
  if (opt_.init_cell != 0) return opt_.init_cell;
  if (opt_.target_vertices > 0 || !(opt_.tolerance > 0) || samples_.size() <= opt_.init_cell_min_points) return 0;
  return 4 * opt_.tolerance;
}

// The cell of coordinate x on a grid of side c, clamped to 32 bits (a cell tiny against the
// coordinates merges the far ones).
static uint64_t grid_cell(double x, double c) {
  const double q = std::clamp(std::floor(x / c), -2147483648.0, 2147483647.0);
  return static_cast<uint64_t>(static_cast<int64_t>(q) + (int64_t{1} << 31));
}

// Keys each (cell, sample) pair of `keyed` by the sample's cell on a grid of side `side`, sorts
// them, and calls fn(b, e) on the pairs [b, e) of each cell in turn.
template <class Fn>
static void for_each_cell(const std::vector<Sample>& samples, std::vector<std::pair<uint64_t, int>>& keyed,
                          double side, Fn&& fn) {
  for (auto& k : keyed) {
    const Sample& s = samples[k.second];
    k.first = (grid_cell(s.x, side) << 32) | grid_cell(s.y, side);
  }
  std::sort(keyed.begin(), keyed.end());
  for (size_t i = 0; i < keyed.size();) {
    size_t j = i;
    while (j < keyed.size() && keyed[j].first == keyed[i].first) ++j;
    fn(keyed.data() + i, keyed.data() + j);
    i = j;
  }
}

// Of the samples keyed[b, e), the one nearest their mass centroid.
int Engine::nearest_centroid(const std::pair<uint64_t, int>* b, const std::pair<uint64_t, int>* e) const {
  double m = 0, x = 0, y = 0;
  for (auto* k = b; k != e; ++k) {
    const Sample& s = samples_[k->second];
    m += s.m; x += s.m * s.x; y += s.m * s.y;
  }
  if (m > 0) { x /= m; y /= m; }
  int best = b->second;
  double best_d = kInf;
  for (auto* k = b; k != e; ++k) {
    const Sample& s = samples_[k->second];
    const double d = (s.x - x) * (s.x - x) + (s.y - y) * (s.y - y);
    if (d < best_d) { best_d = d; best = k->second; }
  }
  return best;
}

// Do the samples keyed[b, e) of a cell of side 2 c lie along a line that crosses it: their
// spread across their main direction (mass-weighted) under kStraightSpread c, and along it as
// wide as a uniform segment kStraightCover 2 c long.
bool Engine::straight_run(const std::pair<uint64_t, int>* b, const std::pair<uint64_t, int>* e, double c) const {
  double m = 0, x = 0, y = 0, xx = 0, xy = 0, yy = 0;
  for (auto* k = b; k != e; ++k) {
    const Sample& s = samples_[k->second];
    m += s.m; x += s.m * s.x; y += s.m * s.y;
    xx += s.m * s.x * s.x; xy += s.m * s.x * s.y; yy += s.m * s.y * s.y;
  }
  if (!(m > 0)) return false;
  x /= m; y /= m;
  const double a = xx / m - x * x, ab = xy / m - x * y, d = yy / m - y * y;
  const double half = 0.5 * (a + d), root = std::sqrt(std::max(0.0, 0.25 * (a - d) * (a - d) + ab * ab));
  const double along = half + root, across = std::max(0.0, half - root);  // the covariance's eigenvalues
  const double spread = kStraightSpread * c, cover = kStraightCover * 2 * c;
  return across <= spread * spread && along >= cover * cover / 12;
}

// One point per occupied grid cell of side c (the one nearest the mass centroid of the cell's
// points), or one per cell of side 2 c where its points lie along a line crossing it (a straight
// run: the collapses would remove the second one, and a stroke's corners, ends and junctions
// keep the finer cells); in increasing index order. The cells of 2 c are four of c each.
std::vector<int> Engine::cell_representatives(double c) const {
  std::vector<std::pair<uint64_t, int>> keyed(samples_.size()), fine;
  for (size_t s = 0; s < keyed.size(); ++s) keyed[s].second = static_cast<int>(s);
  std::vector<int> chosen;
  for_each_cell(samples_, keyed, 2 * c, [&](const std::pair<uint64_t, int>* b, const std::pair<uint64_t, int>* e) {
    if (straight_run(b, e, c)) return chosen.push_back(nearest_centroid(b, e));
    fine.assign(b, e);
    for_each_cell(samples_, fine, c, [&](const std::pair<uint64_t, int>* fb, const std::pair<uint64_t, int>* fe) {
      chosen.push_back(nearest_centroid(fb, fe));
    });
  });
  std::sort(chosen.begin(), chosen.end());
  return chosen;
}

void Engine::build_initial_triangulation() {
  const size_t n = samples_.size();
  double xmin = kInf, ymin = kInf, xmax = -kInf, ymax = -kInf;
  for (const Sample& s : samples_) {
    xmin = std::min(xmin, s.x); xmax = std::max(xmax, s.x);
    ymin = std::min(ymin, s.y); ymax = std::max(ymax, s.y);
  }
  // A loose bounding box, as CGAL's package makes it: half the larger side on every side.
  double dl = 0.5 * std::max(xmax - xmin, ymax - ymin);
  if (!(dl > 0)) dl = std::max({1.0, std::abs(xmin), std::abs(ymin)});
  const Point corners[4] = {{xmin - dl, ymin - dl}, {xmax + dl, ymin - dl}, {xmax + dl, ymax + dl}, {xmin - dl, ymax + dl}};

  // The points of T0: all of them, or a seeded random subset (Sec. 3.6.1).
  std::vector<int> chosen(n);
  std::iota(chosen.begin(), chosen.end(), 0);
  const size_t init = initial_point_count();
  if (init < n) {
    for (size_t i = 0; i < init; ++i) {
      std::uniform_int_distribution<size_t> pick(i, n - 1);
      std::swap(chosen[i], chosen[pick(rng_)]);
    }
    chosen.resize(init);
    std::sort(chosen.begin(), chosen.end());
  } else if (const double cell = initial_cell(); cell > 0) {
    chosen = cell_representatives(cell);
  }
  std::vector<std::pair<Point, int>> sites;
  sites.reserve(chosen.size() + 4);
  for (int i = 0; i < 4; ++i) sites.push_back({corners[i], i});
  for (size_t k = 0; k < chosen.size(); ++k)
    sites.push_back({Point(samples_[chosen[k]].x, samples_[chosen[k]].y), static_cast<int>(4 + k)});
  dt_.insert(sites.begin(), sites.end());
  dt_.infinite_vertex()->info() = -1;

  const size_t nv = chosen.size() + 4;
  vh_.assign(nv, VertexHandle());
  for (auto v = dt_.finite_vertices_begin(); v != dt_.finite_vertices_end(); ++v) vh_[v->info()] = v;
  alive_.assign(nv, 1);
  dense_.clear();
  dense_pos_.assign(nv, -1);
  for (size_t v = 4; v < nv; ++v) {
    dense_pos_[v] = static_cast<int>(dense_.size());
    dense_.push_back(static_cast<int>(v));
  }
  stats_.initial_vertices = nv - 4;

  // One record per finite edge, referenced from both of its faces, numbered in the order of the
  // faces (CGAL's edge iterator picks each edge's face by comparing addresses, which would make
  // the numbering, and with it sums over records, differ from run to run).
  records_.clear();
  reserve_on_huge_pages(records_, 3 * nv);
  for (auto f = dt_.all_faces_begin(); f != dt_.all_faces_end(); ++f) f->info() = {-1, -1, -1};
  for (auto f = dt_.all_faces_begin(); f != dt_.all_faces_end(); ++f) {
    for (int i = 0; i < 3; ++i) {
      if (f->info()[i] >= 0) continue;
      const VertexHandle va = f->vertex(Triangulation::ccw(i)), vb = f->vertex(Triangulation::cw(i));
      if (dt_.is_infinite(va) || dt_.is_infinite(vb)) continue;
      const int r = new_record(va->info(), vb->info());
      f->info()[i] = r;
      FaceHandle g = f->neighbor(i);
      g->info()[g->index(f)] = r;
    }
  }

  // The initial plan: each point of T0 on its own vertex, at cost zero (through an incident
  // edge sent to its endpoints); the others on the nearest edge of the face that holds them.
  // The points are located by blocks on all threads, each block walking from its last point's
  // face: a point inside a face has that face whatever the walk, and one on an edge takes that
  // edge from either of its faces (it is nearest, at distance 0), so the plan is the same.
  std::vector<int> vertex_of(n, -1);  // the T0 vertex of a sample, or -1
  for (size_t k = 0; k < chosen.size(); ++k) vertex_of[chosen[k]] = static_cast<int>(4 + k);
  std::vector<int> record_of(n);
  // The record of an edge out of v (its face's edge that follows v): where a point on v goes.
  auto spoke_record = [](VertexHandle v) {
    FaceHandle f = v->face();
    return f->info()[Triangulation::cw(f->index(v))];
  };
  const int blocks = static_cast<int>((n + kLocateBlock - 1) / kLocateBlock);
  parallel_.run(blocks, [&](int b, int) {
    FaceHandle hint;
    const size_t end = std::min(n, (b + 1) * kLocateBlock);
    for (size_t s = b * kLocateBlock; s < end; ++s) {
      if (vertex_of[s] >= 0) {
        record_of[s] = spoke_record(vh_[vertex_of[s]]);
        continue;
      }
      const Point p(samples_[s].x, samples_[s].y);
      FaceHandle f = dt_.locate(p, hint);
      hint = f;
      int best = -1;
      double best_d = kInf;
      if (!dt_.is_infinite(f)) {
        for (int i = 0; i < 3; ++i) {
          const int r = f->info()[i];
          if (r < 0 || (is_pin(records_[r].a) && is_pin(records_[r].b))) continue;
          const double d = segment_distance2(p.x(), p.y(), pos(records_[r].a), pos(records_[r].b));
          if (d < best_d) { best_d = d; best = r; }
        }
      }
      if (best < 0) best = spoke_record(dt_.nearest_vertex(p));
      record_of[s] = best;
    }
  });
  lay_out_samples(record_of);
  // Every record's plan, by blocks of records on all threads (each plan its own record's).
  const int record_blocks = static_cast<int>((records_.size() + kRecordBlock - 1) / kRecordBlock);
  parallel_.run(record_blocks, [&](int b, int t) {
    const size_t end = std::min(records_.size(), (b + 1) * kRecordBlock);
    for (size_t r = b * kRecordBlock; r < end; ++r) refresh_record(ws_[t], static_cast<int>(r));
  });
  stamp_.assign(nv, 0);
  changed_at_.assign(nv, 0);
  failed_at_.assign(nv, 0);
  failed_mask_.assign(nv, 0);
  relocation_failed_at_.assign(nv, 0);
  best_target_.assign(nv, -1);
  dirty_.assign(nv, 0);
}

// --- Costs (Sec. 2.3-2.4) --------------------------------------------------------------------

EdgePlan Engine::plan_edge(Workspace& w, int a, int b, const int* list, int n) {
  const Point pa = pos(w, a), pb = pos(w, b);
  const bool a_ok = !is_pin(a), b_ok = !is_pin(b);
  if (static_cast<int>(w.edge_samples.size()) < n) {
    w.edge_samples.resize(2 * n);
    w.atoms.resize(2 * n);
  }
  const EdgeFrame frame({pa.x(), pa.y()}, {pb.x(), pb.y()});
  double endpoint = 0, mass = 0, wm = 0;
  for (int k = 0; k < n; ++k) {
    const Sample& s = samples_[list[k]];
    mass += s.m;
    wm += s.wm;
    const double da = a_ok ? distance2(s.x, s.y, pa) : kInf;
    const double db = b_ok ? distance2(s.x, s.y, pb) : kInf;
    endpoint += s.m * std::min(da, db);
    if (a_ok && b_ok) w.edge_samples[k] = frame.project(WeightedPoint{s.x, s.y, s.m});
  }
  if (!(a_ok && b_ok)) {
    EdgePlan plan;
    for (int k = 0; k < n; ++k) plan.edge.mass += samples_[list[k]].m;
    plan.endpoint_cost = endpoint;
    plan.solid = false;
    return plan;
  }
  const double len = frame.len;
  // Width-aware transport: the stroke width of the edge's points (with some slack), or the free
  // range [0, max_width] for points without one.
  const double ink_width = mass > 0 ? wm / mass : 0;
  WidthRange widths;
  if (opt_.width_model == WidthModel::Free) widths = {0, opt_.max_width};
  if (opt_.width_model == WidthModel::Prior && ink_width > 0)
    widths = {(1 - opt_.width_slack) * ink_width, (1 + opt_.width_slack) * ink_width};
  EdgeCost cost = edge_cost(std::span<EdgeSample>(w.edge_samples.data(), n), len, widths,
                            std::span<Atom1d>(w.atoms.data(), n));
  cost.ink_width = ink_width;
  return choose_edge_or_endpoints(cost, endpoint);
}

// The plan of a record's edge for the points it holds.
EdgePlan Engine::plan_record(Workspace& w, const EdgeRecord& rec) {
  w.edge_points.clear();
  for (int s = rec.first; s < rec.first + rec.count; ++s) w.edge_points.push_back(s);
  return plan_edge(w, rec.a, rec.b, w.edge_points.data(), static_cast<int>(w.edge_points.size()));
}

void Engine::refresh_record(Workspace& w, int r) {
  EdgeRecord& rec = records_[r];
  if (!rec.used) return;
  const EdgePlan plan = plan_record(w, rec);
  rec.squared_cost = plan.cost();
  rec.solid = plan.solid;
  rec.tolerable = tolerable(plan);
}

// Assigns every collected sample to its nearest edge of w.region (Sec. 2.4, first step), then
// chooses each edge's plan (second step). Returns the squared cost of the region.
double Engine::evaluate_region(Workspace& w, bool& within_tolerance) {
  if (!assign_region(w)) {
    within_tolerance = false;
    return kInf;
  }
  return plan_region(w, w.region, w.assign, w.collected, within_tolerance);
}

// The first step of evaluate_region: each collected sample to its nearest edge of w.region,
// giving each region edge its count, mass and sum of squared distances. Returns false when the
// region already breaks the normal tolerance (or has points and no edge to take them).
bool Engine::assign_region(Workspace& w) {
  const int ne = static_cast<int>(w.region.size());
  const int ns = static_cast<int>(w.collected.size());
  w.assign.resize(ns);
  // The candidate segments, precomputed; edges between two pins take no points, and edges with
  // a pin come after the others so that ties (a point on a vertex) go to an edge carrying mass.
  w.segments.clear();
  for (int pass = 0; pass < 2; ++pass) {
    for (int e = 0; e < ne; ++e) {
      RegionEdge& re = w.region[e];
      const bool pa = is_pin(re.a), pb = is_pin(re.b);
      if ((pa && pb) || (pass == 0) == (pa || pb)) continue;
      const Point a = pos(w, re.a), b = pos(w, re.b);
      const double ex = b.x() - a.x(), ey = b.y() - a.y(), len2 = ex * ex + ey * ey;
      w.segments.push_back({a.x(), a.y(), ex, ey, len2 > 0 ? 1 / len2 : 0, e});
    }
  }
  if (w.segments.empty() && ns > 0) return false;  // points, and only edges between pins to take them
  for (RegionEdge& e : w.region) {
    e.count = 0; e.mass = 0; e.bound = 0;
    e.kept = e.record >= 0 && e.a != w.moved && e.b != w.moved;
  }
  w.best_d.resize(ns);
  w.best_segment.resize(ns);
  double* __restrict bd = w.best_d.data();
  int64_t* __restrict bi = w.best_segment.data();
  const double* __restrict xs = w.collected_x.data();
  const double* __restrict ys = w.collected_y.data();
  nearest_segments(w.segments.data(), static_cast<int>(w.segments.size()), xs, ys, ns, bd, bi);
  for (int k = 0; k < ns; ++k) {
    const int best = w.segments[bi[k]].edge;
    w.assign[k] = best;
    RegionEdge& e = w.region[best];
    const double m = samples_[w.collected[k]].m;
    // An edge that keeps its endpoints and exactly its points keeps its plan (and its
    // tolerance test): here, every point it gets must come from its record.
    if (e.record != w.collected_record[k]) e.kept = false;
    e.count++;
    e.mass += m;
    e.bound += m * bd[k];
  }
  const double tn2 = opt_.tolerance * opt_.tolerance;
  // Without bands, an edge's normal cost is its points' squared distances to the segment, and
  // sending them to the endpoints costs no less: a region that breaks the normal tolerance is
  // known before any edge is planned.
  if (tn2 > 0 && opt_.width_model == WidthModel::None) {
    for (const RegionEdge& e : w.region)
      if (e.count > 0 && e.bound > tn2 * e.mass) return false;
  }
  int first = 0;
  for (RegionEdge& e : w.region) {
    if (e.kept && e.count != records_[e.record].count) e.kept = false;  // and all of them
    e.first = first; first += e.count; e.count = 0;
  }
  return true;
}

// After assign_region, without bands: a lower bound of the squared cost plan_region would give,
// without sorting. A kept edge costs what its record says. Another edge costs at least the
// cheaper of its two plans' bounds: the endpoints' plan exactly (each point to the nearer end);
// the solid plan its points' squared distances to the segment (the normal part) plus a lower
// bound of the tangential part, the 1-D transport of their projections onto the uniform measure
// on the segment: for two measures of means m1, m2 and deviations s1, s2, W2^2 >= M ((m1 - m2)^2
// + (s1 - s2)^2) (Gelbrich's bound), here with m2 = |e| / 2, s2 = |e| / sqrt(12).
double Engine::region_bound(Workspace& w) {
  const int ns = static_cast<int>(w.collected.size());
  const int64_t* bi = w.best_segment.data();
  const double* xs = w.collected_x.data();
  const double* ys = w.collected_y.data();
  for (RegionEdge& e : w.region) { e.su = 0; e.suu = 0; e.ends = 0; }
  for (int k = 0; k < ns; ++k) {
    const Segment& g = w.segments[bi[k]];
    RegionEdge& e = w.region[g.edge];
    const double m = samples_[w.collected[k]].m;
    const double qx = xs[k] - g.ax, qy = ys[k] - g.ay;
    const double u = std::clamp((qx * g.ex + qy * g.ey) * g.inv_len2, 0.0, 1.0);
    const double rx = qx - g.ex, ry = qy - g.ey;
    e.su += m * u;
    e.suu += m * u * u;
    e.ends += m * std::min(qx * qx + qy * qy, rx * rx + ry * ry);
  }
  double bound = 0;
  for (const RegionEdge& e : w.region) {
    if (e.kept) { bound += records_[e.record].cost(); continue; }
    if (!(e.mass > 0) || is_pin(e.a) || is_pin(e.b)) { bound += e.bound; continue; }
    // In units of the edge's length, about its middle: sum m (u - 1/2) and sum m (u - 1/2)^2.
    const double len2 = CGAL::squared_distance(pos(e.a), pos(e.b));
    const double m1 = e.su - 0.5 * e.mass, m2 = e.suu - e.su + 0.25 * e.mass;
    const double tangential = len2 * uniform_transport_1d_bound(e.mass, m1, m2, 1.0);
    bound += std::min(e.bound + tangential, e.ends);
  }
  return bound;
}

// The second step of evaluate_region, after assign_region: each region edge's plan for its
// samples (w's own region, or one a bounded simulation kept). Returns the squared cost of the
// region, or infinity (and within_tolerance false) once an edge breaks a tolerance.
double Engine::plan_region(Workspace& w, std::vector<RegionEdge>& region, const std::vector<int>& assign,
                           const std::vector<int>& collected, bool& within_tolerance) {
  const int ns = static_cast<int>(collected.size());
  w.bucket.resize(ns);
  for (int k = 0; k < ns; ++k) {
    RegionEdge& e = region[assign[k]];
    w.bucket[e.first + e.count++] = collected[k];
  }
  // The first edge that breaks a tolerance decides: the others are not planned.
  double total = 0;
  within_tolerance = true;
  for (RegionEdge& e : region) {
    if (e.kept) {
      const EdgeRecord& rec = records_[e.record];
      total += rec.cost();
      within_tolerance = rec.tolerable;
    } else {
      e.plan = plan_edge(w, e.a, e.b, w.bucket.data() + e.first, e.count);
      e.tolerable = tolerable(e.plan);
      total += e.plan.cost();
      within_tolerance = e.tolerable;
    }
    if (!within_tolerance) return kInf;
  }
  return total;
}

// Whether an edge's plan keeps the tolerances: the RMS normal (and, for a solid edge, tangential)
// distance of its points within the tolerance beyond the ink's own half-width (0 but for a band).
bool Engine::tolerable(const EdgePlan& plan) const {
  const double m = plan.edge.mass;
  if (!(m > 0)) return true;
  if (opt_.tolerance > 0) {
    const double allowed = opt_.tolerance + 0.5 * plan.edge.width;
    const double normal = plan.solid ? plan.edge.normal : plan.endpoint_cost;
    if (normal > allowed * allowed * m) return false;
  }
  if (opt_.tangential_tolerance > 0 && plan.solid) {
    const double allowed = opt_.tangential_tolerance + 0.5 * plan.edge.width;
    if (plan.edge.tangential > allowed * allowed * m) return false;
  }
  return true;
}

// Writes the evaluated region into the records (each region edge must have one by now).
void Engine::commit_region(Workspace& w) {
  ++version_;
  winner_ready_ = false;  // the plan changes: a kept simulation is stale
  for (RegionEdge& e : w.region) {
    if (e.kept) continue;
    EdgeRecord& rec = records_[e.record];
    // A new run at the end of the pool, in the bucket's order reversed.
    rec.first = static_cast<int>(samples_.size());
    rec.count = e.count;
    for (int k = e.count; k-- > 0;) {
      const Sample q = samples_[w.bucket[e.first + k]];
      samples_.push_back(q);
    }
    rec.squared_cost = e.plan.cost();
    rec.solid = e.plan.solid;
    rec.tolerable = e.tolerable;
  }
  if (samples_.size() > 2 * distinct_ + 1024) compact_samples();
}

// --- Collapse (Sec. 3.3 and 3.3.1) -------------------------------------------------------------

// The flip procedure of Sec. 3.3.1 on the ring polygon of src (in w.poly): while some ring edge
// blocks dst, remove the blocking edge farthest from dst (distance D) by flipping one of the
// two spokes at its ends, the one whose new ring edge has the smaller D. Records the triangles
// the flips leave outside the star in w.flips. Returns false when no flip can unblock it.
bool Engine::make_collapsible(Workspace& w, int src, int dst) {
  const Point ps = pos(src), pd = pos(dst);
  for (;;) {
    const int k = static_cast<int>(w.poly.size());
    w.blocking.clear();
    for (int i = 0; i < k; ++i) {
      const int a = w.poly[i], b = w.poly[(i + 1) % k];
      if (a == dst || b == dst) continue;
      if (!is_ccw(pd, pos(a), pos(b))) w.blocking.push_back({i, blocking_distance(ps, pd, pos(a), pos(b))});
    }
    if (w.blocking.empty()) return true;
    if (k <= 3) return false;
    std::sort(w.blocking.begin(), w.blocking.end(), [](const Workspace::Blocking& x, const Workspace::Blocking& y) { return x.d > y.d; });
    // Can the spoke (src, w.poly[i]) be flipped? Its quadrilateral must be strictly convex.
    auto flippable = [&](int i) {
      const int c = w.poly[i];
      if (c == dst) return false;
      const Point& p = pos(w.poly[(i + k - 1) % k]);
      const Point& n = pos(w.poly[(i + 1) % k]);
      return is_ccw(p, pos(c), n) && is_ccw(ps, p, n);
    };
    // D of the ring edge (p, n) a flip would create (0 when it does not block).
    auto chord_d = [&](int p, int n) {
      if (p == dst || n == dst || is_ccw(pd, pos(p), pos(n))) return 0.0;
      return blocking_distance(ps, pd, pos(p), pos(n));
    };
    int flip_at = -1;
    for (const Workspace::Blocking& bl : w.blocking) {
      const int i = bl.index, j = (bl.index + 1) % k;
      double best = kInf;
      if (flippable(i)) {
        const double d = chord_d(w.poly[(i + k - 1) % k], w.poly[j]);
        if (d < best) { best = d; flip_at = i; }
      }
      if (flippable(j)) {
        const double d = chord_d(w.poly[i], w.poly[(j + 1) % k]);
        if (d < best) { best = d; flip_at = j; }
      }
      if (flip_at >= 0) break;
    }
    if (flip_at < 0) return false;
    w.flips.push_back({w.poly[(flip_at + k - 1) % k], w.poly[flip_at], w.poly[(flip_at + 1) % k]});
    w.poly.erase(w.poly.begin() + flip_at);
  }
}

// Collects into w.collected the points of the edges in w.star_records, those of the star of
// `src`, and returns those edges' cost. The points of the last call stand when it was for the
// same src and the plan has not changed since (the half-edges of one vertex share its star);
// src -1: collected afresh.
double Engine::collect_points(Workspace& w, int src) {
  if (src >= 0 && w.collected_src == src && w.collected_version == version_) return w.collected_cost;
  size_t total = 0;
  for (int r : w.star_records) total += records_[r].count;
  w.collected.resize(total);
  w.collected_record.resize(total);
  w.collected_x.resize(total);
  w.collected_y.resize(total);
  w.collected_cost = 0;
  size_t k = 0;
  for (int r : w.star_records) {
    const EdgeRecord& rec = records_[r];
    w.collected_cost += rec.cost();
    const Sample* run = samples_.data() + rec.first;
    for (int j = 0; j < rec.count; ++j, ++k) {
      w.collected[k] = rec.first + j;
      w.collected_record[k] = r;
      w.collected_x[k] = run[j].x;
      w.collected_y[k] = run[j].y;
    }
  }
  w.collected_src = src;
  w.collected_version = version_;
  return w.collected_cost;
}

// Simulates the collapse of src onto dst: fills the work area and gives delta, the change of
// the squared total cost. Returns false when the collapse is not possible or not within tolerance.
// With `pending` (no bands): delta is only a lower bound of it, found before the edges are
// planned and lowered by a margin for rounding, and `pending` keeps what complete_collapse needs.
bool Engine::simulate_collapse(Workspace& w, int src, int dst, double& delta, PendingCollapse* pending) {
  collect_star(vh_[src], w.star);
  return simulate_in_star(w, src, dst, delta, pending);
}

// simulate_collapse with src's star already in w.star (and the triangulation unchanged since).
bool Engine::simulate_in_star(Workspace& w, int src, int dst, double& delta, PendingCollapse* pending) {
  if (!pending) ++w.simulations;
  const int k = static_cast<int>(w.star.ring.size());
  w.poly.resize(k);
  int j = -1;
  for (int i = 0; i < k; ++i) {
    w.poly[i] = w.star.ring[i]->info();
    if (w.poly[i] == dst) j = i;
  }
  if (j < 0) return false;
  // The edges of the star: spokes and ring edges (the ring edges stay in the region).
  w.region.clear();
  w.star_records.clear();
  for (int i = 0; i < k; ++i) {
    FaceHandle f = w.star.faces[i];
    const int c = w.star.at[i];
    for (int r : {f->info()[Triangulation::cw(c)], f->info()[c]}) w.star_records.push_back(r);
    w.region.push_back({w.poly[i], w.poly[(i + 1) % k], f->info()[c]});
  }
  w.flips.clear();
  if (!make_collapsible(w, src, dst)) {
    ++w.blocked;
    return false;
  }
  w.moved = -1;
  const double old_cost = collect_points(w, src);
  // The new triangles: those the flips left outside, then the fan from dst.
  w.triangles.clear();
  for (const auto& t : w.flips) {
    w.triangles.push_back({{vh_[t[0]], vh_[t[1]], vh_[t[2]]}});
    w.region.push_back({t[0], t[2], -1});  // the chord the flip created
  }
  const int m = static_cast<int>(w.poly.size());
  int jd = static_cast<int>(std::find(w.poly.begin(), w.poly.end(), dst) - w.poly.begin());
  for (int i = 0; i < m; ++i) {
    const int a = w.poly[i], b = w.poly[(i + 1) % m];
    if (a != dst && b != dst) w.triangles.push_back({{vh_[dst], vh_[a], vh_[b]}});
    if (i != jd && i != (jd + 1) % m && i != (jd + m - 1) % m) w.region.push_back({dst, a, -1});
  }
  if (pending) {
    if (!assign_region(w)) {
      ++w.tolerance_rejections;
      return false;
    }
    const double bound = region_bound(w);
    delta = bound - old_cost - 1e-6 * (std::abs(bound) + std::abs(old_cost));
    pending->region = w.region;
    pending->assign = w.assign;
    pending->collected = w.collected;
    pending->old_cost = old_cost;
    return true;
  }
  bool ok = true;
  const double new_cost = evaluate_region(w, ok);
  if (!ok) {
    ++w.tolerance_rejections;
    return false;
  }
  delta = new_cost - old_cost;
  return true;
}

// Completes a simulation that simulate_collapse bounded: plans the edges, gives the delta.
bool Engine::complete_collapse(Workspace& w, PendingCollapse& pending, double& delta) {
  ++w.simulations;
  bool ok = true;
  const double new_cost = plan_region(w, pending.region, pending.assign, pending.collected, ok);
  if (!ok) {
    ++w.tolerance_rejections;
    return false;
  }
  delta = new_cost - pending.old_cost;
  return true;
}

// Simulates every collapse of candidates_, on several threads when stars hold enough points to
// pay for it. The results do not depend on the thread count. Without bands, a cheap lower bound
// of every candidate's delta comes first; then the candidates are simulated in full in the order
// of their bounds, until the next bound exceeds the best delta found: those left cannot be the
// best (nor tie with it), so the choice is the same as if all had been simulated.
void Engine::simulate_candidates() {
  // Those that failed before with nothing changed near them fail again: not simulated.
  todo_.clear();
  for (int i = 0; i < static_cast<int>(candidates_.size()); ++i) {
    Candidate& c = candidates_[i];
    c.ok = false;
    c.pruned = false;
    if (known_to_fail(c.src, c.ring_index)) ++stats_.known_failures;
    else todo_.push_back(i);
  }
  const int n = static_cast<int>(todo_.size());
  // About four edges' points are reassigned per simulation.
  const double star_points = 4.0 * static_cast<double>(distinct_) / static_cast<double>(std::max<size_t>(1, dense_.size()));
  const bool by_target = !by_tolerance_;
  // Multiple-choice rounds by tolerance stay on one thread: most of their simulations stop at the
  // first edge that breaks the tolerance, the wake-ups cost more than that work, and one thread
  // keeps the winner's simulation for apply_collapse (the benchmark's page: that phase 2.9 s ->
  // 2.2 s, the median of four interleaved runs, same SVG).
  const bool parallel = parallel_.threads() > 1 && distinct_ >= kParallelMinPoints &&
                        star_points >= kParallelStarPoints && (exhaustive_ || by_target);
  // mode 0: simulations in full; 1: bounded ones; 2: their completions.
  auto each = [&](const std::vector<int>& which, int mode) {
    auto one = [&](int i, int t) {
      Candidate& c = candidates_[which[i]];
      if (mode == 0) c.ok = simulate_collapse(ws_[t], c.src, c.dst, c.delta);
      else if (mode == 1) c.ok = simulate_collapse(ws_[t], c.src, c.dst, c.bound, &pending_[which[i]]);
      else c.ok = complete_collapse(ws_[t], pending_[which[i]], c.delta);
    };
    const int k = static_cast<int>(which.size());
    if (parallel && k > 1) {
      parallel_.run(k, one);
      return;
    }
    // One thread, in full: the work area of the best so far (the first of the lowest delta, as
    // the callers choose) is set aside for apply_collapse.
    double best = kInf;
    for (int i = 0; i < k; ++i) {
      one(i, 0);
      const Candidate& c = candidates_[which[i]];
      if (mode != 0 || !opt_.reuse_simulations || !c.ok || !(c.delta < best)) continue;
      best = c.delta;
      std::swap(ws_[0], winner_ws_);
      winner_ready_ = true;
      winner_src_ = c.src;
      winner_dst_ = c.dst;
    }
  };
  winner_ready_ = false;
  // Bounds first only to a vertex target, without tolerances: with them (measured on the
  // samples' pages) the candidates of lowest bound often break the tolerance once planned, and
  // the bounds cost more than the planning they save.
  if (!opt_.prune_by_bounds || opt_.width_model != WidthModel::None || n < 3 || !by_target) {
    each(todo_, 0);
  } else {
    if (pending_.size() < candidates_.size()) pending_.resize(candidates_.size());
    each(todo_, 1);
    by_bound_.clear();
    for (int i : todo_)
      if (candidates_[i].ok) by_bound_.push_back(i);
    std::sort(by_bound_.begin(), by_bound_.end(), [&](int a, int b) {
      return candidates_[a].bound < candidates_[b].bound || (candidates_[a].bound == candidates_[b].bound && a < b);
    });
    double best = kInf;
    size_t next = 0;
    // Two at a time whatever the thread count, so that the counters do not depend on it.
    constexpr size_t batch = 2;
    for (;;) {
      batch_.clear();
      while (next < by_bound_.size() && batch_.size() < batch && !(candidates_[by_bound_[next]].bound > best))
        batch_.push_back(by_bound_[next++]);
      if (batch_.empty()) break;
      each(batch_, 2);
      for (int i : batch_)
        if (candidates_[i].ok) best = std::min(best, candidates_[i].delta);
    }
    for (size_t k = next; k < by_bound_.size(); ++k) {
      Candidate& c = candidates_[by_bound_[k]];
      c.ok = false;
      c.pruned = true;
    }
    ws_[0].pruned += by_bound_.size() - next;
  }
  for (int i : todo_)
    if (!candidates_[i].ok && !candidates_[i].pruned) remember_failure(candidates_[i].src, candidates_[i].ring_index);
}

bool Engine::known_to_fail(int src, int ring_index) const {
  return ring_index < 64 && failed_at_[src] >= changed_at_[src] && ((failed_mask_[src] >> ring_index) & 1);
}

void Engine::remember_failure(int src, int ring_index) {
  if (ring_index >= 64) return;
  if (failed_at_[src] < changed_at_[src]) failed_mask_[src] = 0;
  failed_at_[src] = epoch_;
  failed_mask_[src] |= uint64_t{1} << ring_index;
}

bool Engine::apply_collapse(int src, int dst) {
  double delta;
  Workspace& w = ws_[0];
  if (winner_ready_ && src == winner_src_ && dst == winner_dst_) {
    // Simulated in the last round, with nothing committed since: its work area is the one.
    std::swap(w, winner_ws_);
    ++w.simulations;  // counted as before, when it was simulated again here
  } else if (!simulate_collapse(w, src, dst, delta)) {
    return false;
  }
  winner_ready_ = false;
  // Before the star goes: the vertices whose best collapse this may change (Fig. 3.4, right),
  // that is dst, the ring, and the vertices beyond the ring edges; and the old spokes' records.
  collect_affected(src);
  dead_records_.clear();
  for (size_t i = 0; i < w.star.faces.size(); ++i)
    dead_records_.push_back(w.star.faces[i]->info()[Triangulation::cw(w.star.at[i])]);
  auto record_for = [&](VertexHandle a, VertexHandle b) {
    const int ia = a->info(), ib = b->info();
    for (RegionEdge& e : w.region)
      if ((e.a == ia && e.b == ib) || (e.a == ib && e.b == ia)) {
        if (e.record < 0) e.record = new_record(e.a, e.b);
        return e.record;
      }
    throw std::logic_error("otvec: apply_collapse: a new edge is missing from the region");
  };
  replace_star(dt_.tds(), vh_[src], w.star, w.triangles, record_for, replace_scratch_);
  for (int r : dead_records_) free_record(r);
  for (RegionEdge& e : w.region)
    if (e.record < 0) throw std::logic_error("otvec: apply_collapse: a region edge is in no triangle");
  commit_region(w);
  stats_.flips += w.flips.size();
  ++stats_.collapses;
  alive_[src] = 0;
  vh_[src] = VertexHandle();
  const int p = dense_pos_[src];
  dense_[p] = dense_.back();
  dense_pos_[dense_[p]] = p;
  dense_.pop_back();
  dense_pos_[src] = -1;
  if (exhaustive_) heap_.remove(src);
  return true;
}

// --- Relocation (Sec. 3.4) ---------------------------------------------------------------------

// v* minimizing the normal cost of v's star under the current assignment (closed form of Sec. 3.4).
bool Engine::optimal_position(const Workspace& w, int v, Vec2& out) const {
  const Point pv = pos(v);
  double nx = 0, ny = 0, den = 0;
  for (size_t i = 0; i < w.star.faces.size(); ++i) {
    const int r = w.star.faces[i]->info()[Triangulation::cw(w.star.at[i])];  // spoke (v, ring[i])
    const EdgeRecord& rec = records_[r];
    const int b = w.star.ring[i]->info();
    const Point pb = pos(b);
    for (int s = rec.first; s < rec.first + rec.count; ++s) {
      const Sample& q = samples_[s];
      if (!rec.solid) {
        // Points sent to v: Eq. 2.3.
        if (is_pin(b) || distance2(q.x, q.y, pv) <= distance2(q.x, q.y, pb)) {
          nx += q.m * q.x; ny += q.m * q.y; den += q.m;
        }
        continue;
      }
      // q's projection is (1 - lambda) v + lambda b.
      const double ex = pb.x() - pv.x(), ey = pb.y() - pv.y();
      const double len2 = ex * ex + ey * ey;
      double lambda = len2 > 0 ? ((q.x - pv.x()) * ex + (q.y - pv.y()) * ey) / len2 : 0;
      lambda = std::clamp(lambda, 0.0, 1.0);
      const double w = q.m * (1 - lambda);
      nx += w * (q.x - lambda * pb.x());
      ny += w * (q.y - lambda * pb.y());
      den += w * (1 - lambda);
    }
  }
  if (!(den > 0)) return false;
  out = {nx / den, ny / den};
  return std::isfinite(out.x) && std::isfinite(out.y);
}

// Whether moving v to v* (or part of the way) lowers its star's cost, v* in the kernel of its
// ring (Sec. 3.4): then w holds the evaluated star, w.moved = v and w.moved_to where it goes.
// Leaves the triangulation as it is: callable from any thread.
bool Engine::evaluate_relocation(Workspace& w, int v) {
  if (is_pin(v) || !alive_[v]) return false;
  collect_star(vh_[v], w.star);
  Vec2 target;
  if (!optimal_position(w, v, target)) return false;
  const Point old = pos(v);
  const int k = static_cast<int>(w.star.ring.size());
  w.region.clear();
  w.star_records.clear();
  for (int i = 0; i < k; ++i) {
    FaceHandle f = w.star.faces[i];
    const int c = w.star.at[i];
    const int spoke = f->info()[Triangulation::cw(c)], ring = f->info()[c];
    w.star_records.push_back(spoke);
    w.star_records.push_back(ring);
    w.region.push_back({v, w.star.ring[i]->info(), spoke});
    w.region.push_back({w.star.ring[i]->info(), w.star.ring[(i + 1) % k]->info(), ring});
  }
  w.moved = -1;
  const double old_cost = collect_points(w, -1);
  // v*, then closer to v when the normal-cost optimum does not lower the whole cost (the
  // tangential part and the reassignment are not in the closed form).
  for (double step : {1.0, 0.5, 0.25}) {
    const Point moved(old.x() + step * (target.x - old.x()), old.y() + step * (target.y - old.y()));
    if (moved == old) return false;
    bool in_kernel = true;
    for (int i = 0; i < k && in_kernel; ++i)
      in_kernel = is_ccw(moved, w.star.ring[i]->point(), w.star.ring[(i + 1) % k]->point());
    if (!in_kernel) continue;
    w.moved = v;
    w.moved_to = moved;
    bool ok = true;
    const double new_cost = evaluate_region(w, ok);
    if (ok && new_cost < old_cost) return true;
  }
  w.moved = -1;
  return false;
}

// Moves w.moved where evaluate_relocation found it should go; w must be ws_[0].
void Engine::commit_relocation(Workspace& w) {
  const int v = w.moved;
  vh_[v]->set_point(w.moved_to);
  w.moved = -1;
  commit_region(w);
  collect_affected(v);
  ++stats_.relocations;
}

// Relocates the vertices of `order` one after another (those whose last attempt failed with
// their neighbourhood the same since left out when `skip_unchanged`; the exhaustive queue
// touched around each move when `touch_queue`). With `in_blocks`, blocks of them are evaluated
// at once on all threads against the triangulation as it stands, then taken in order: one whose
// neighbourhood a move of its block changed (or after a compaction of the pool) is evaluated
// again, so the moves are those of one vertex at a time. (Not for a ring: its vertices are each
// other's neighbours, so a move voids the next one's evaluation; on the benchmark's page the
// rings took 0.24 s that way, 0.21 s one at a time.) Returns how many moved.
size_t Engine::relocate_in_order(const std::vector<int>& order, bool skip_unchanged, bool touch_queue, bool in_blocks) {
  const size_t T = static_cast<size_t>(parallel_.threads());
  const size_t block = T > 1 && in_blocks ? kRelocationBlock : 1;
  const size_t used = std::min(block, order.size());  // work areas grow to the stars they see
  if (relocation_ws_.size() < used) relocation_ws_.resize(used);
  relocation_ok_.resize(used);
  auto stays = [&](int v) { return skip_unchanged && relocation_failed_at_[v] > changed_at_[v]; };
  size_t moved = 0;
  for (size_t b0 = 0; b0 < order.size(); b0 += block) {
    const size_t n = std::min(block, order.size() - b0);
    const uint64_t epoch = epoch_;
    const size_t compactions = compactions_;
    if (n > 1) {
      parallel_.run(static_cast<int>(n), [&](int i, int) {
        const int v = order[b0 + i];
        relocation_ok_[i] = !stays(v) && evaluate_relocation(relocation_ws_[i], v);
      });
    }
    for (size_t i = 0; i < n; ++i) {
      const int v = order[b0 + i];
      if (stays(v)) continue;
      bool ok;
      if (n > 1 && changed_at_[v] <= epoch && compactions_ == compactions) {
        ok = relocation_ok_[i];
        if (ok) std::swap(ws_[0], relocation_ws_[i]);
      } else {
        ok = evaluate_relocation(ws_[0], v);
      }
      if (!ok) {
        if (skip_unchanged) relocation_failed_at_[v] = epoch_ + 1;
        continue;
      }
      commit_relocation(ws_[0]);
      ++moved;
      if (touch_queue)
        for (int u : affected_) touch(u);  // collected by commit_relocation
    }
  }
  return moved;
}

// --- Queues (Sec. 3.3 and 3.6.2) ---------------------------------------------------------------

// A random number below n from a splitmix64 stream (state advanced).
static size_t random_below(uint64_t& state, size_t n) {
  uint64_t z = (state += 0x9e3779b97f4a7c15ull);
  z = (z ^ (z >> 30)) * 0xbf58476d1ce4e5b9ull;
  z = (z ^ (z >> 27)) * 0x94d049bb133111ebull;
  z ^= z >> 31;
  return static_cast<size_t>((static_cast<unsigned __int128>(z) * n) >> 64);
}

// A random half-edge from an alive vertex to a neighbour that is not a pin, its star left in w;
// below(n) draws a number in [0, n).
template <class Below>
bool Engine::pick_with(Workspace& w, Below&& below, int& src, int& dst, int& ring_index) const {
  if (dense_.empty()) return false;
  for (int tries = 0; tries < 8; ++tries) {
    src = dense_[below(dense_.size())];
    collect_star(vh_[src], w.star);
    ring_index = static_cast<int>(below(w.star.ring.size()));
    dst = w.star.ring[ring_index]->info();
    if (!is_pin(dst)) return true;
  }
  return false;
}

// Picks and simulates the candidates of the next batch_rounds multiple-choice rounds at once, on
// all threads, against the triangulation as it stands: each candidate has its own random stream
// (drawn from rng_ in order), so the picks do not depend on the thread count.
void Engine::simulate_batch() {
  const size_t k = opt_.sample_size;
  batch_next_ = 0;
  batch_epoch_ = epoch_;
  const size_t n = opt_.batch_rounds * k;
  batch_candidates_.assign(n, Candidate{-1, -1, -1, 0, false});
  batch_seeds_.resize(n);
  for (uint64_t& s : batch_seeds_) s = rng_();
  const size_t T = static_cast<size_t>(parallel_.threads());
  batch_best_ws_.resize(opt_.batch_rounds * T);
  batch_best_.assign(opt_.batch_rounds * T, -1);
  batch_compactions_ = compactions_;
  parallel_.run(static_cast<int>(n), [&](int i, int t) {
    Candidate& c = batch_candidates_[i];
    uint64_t state = batch_seeds_[i];
    auto below = [&state](size_t m) { return random_below(state, m); };
    if (!pick_with(ws_[t], below, c.src, c.dst, c.ring_index)) {
      c.src = -1;
      return;
    }
    if (known_to_fail(c.src, c.ring_index)) {
      c.pruned = true;  // (here: known to fail)
      return;
    }
    c.ok = simulate_in_star(ws_[t], c.src, c.dst, c.delta);  // (pick_with left src's star there)
    // A thread takes its candidates in increasing order: it keeps the first of its lowest.
    const size_t slot = (i / k) * T + t;
    if (!c.ok || !opt_.reuse_simulations) return;
    if (batch_best_[slot] >= 0 && !(c.delta < batch_candidates_[batch_best_[slot]].delta)) return;
    std::swap(ws_[t], batch_best_ws_[slot]);
    batch_best_[slot] = i;
  });
  for (const Candidate& c : batch_candidates_) {
    if (c.src < 0) continue;
    if (c.pruned) ++stats_.known_failures;
    else if (!c.ok) remember_failure(c.src, c.ring_index);
  }
}

// The best candidate of the batch's next round (src -1: none): those whose star changed since
// the batch was simulated are simulated again first, so the choice is the one their own round
// would make.
void Engine::best_of_batch_round(int& src, int& dst) {
  const size_t k = opt_.sample_size;
  double best = kInf;
  src = dst = -1;
  int best_i = -1;
  bool best_again = false;  // the best was simulated again here, its work area in winner_ws_
  for (size_t i = batch_next_ * k; i < (batch_next_ + 1) * k; ++i) {
    Candidate& c = batch_candidates_[i];
    if (c.src < 0 || !alive_[c.src] || !alive_[c.dst]) continue;
    const bool again = changed_at_[c.src] > batch_epoch_;
    if (again) c.ok = simulate_collapse(ws_[0], c.src, c.dst, c.delta);
    if (!c.ok || !(c.delta < best)) continue;
    best = c.delta;
    src = c.src;
    dst = c.dst;
    best_i = static_cast<int>(i);
    best_again = again;
    if (again && opt_.reuse_simulations) std::swap(ws_[0], winner_ws_);
  }
  // apply_collapse takes the winner's work area when it still stands: simulated again here, or
  // in the batch with its star unchanged since and the pool not compacted (its samples' places).
  winner_ready_ = false;
  if (best_i >= 0 && opt_.reuse_simulations) {
    if (best_again) {
      winner_ready_ = true;
    } else if (compactions_ == batch_compactions_) {
      const size_t T = static_cast<size_t>(parallel_.threads());
      for (size_t t = 0; t < T && !winner_ready_; ++t) {
        const size_t slot = batch_next_ * T + t;
        if (batch_best_[slot] != best_i) continue;
        std::swap(winner_ws_, batch_best_ws_[slot]);
        batch_best_[slot] = -1;
        winner_ready_ = true;
      }
    }
    winner_src_ = src;
    winner_dst_ = dst;
  }
  ++batch_next_;
}

// A random pick of the run's generator, into ws_[0].
bool Engine::pick_random(int& src, int& dst, int& ring_index) {
  auto below = [this](size_t n) { return std::uniform_int_distribution<size_t>(0, n - 1)(rng_); };
  return pick_with(ws_[0], below, src, dst, ring_index);
}

// Re-evaluates the best collapse out of v for the exhaustive queue.
// Marks v for evaluation again: now, or lazily when it reaches the top of the queue.
// A vertex that had no possible collapse goes in at the top, so that it is evaluated before the
// next collapse but once however often it was touched meanwhile.
void Engine::touch(int v) {
  if (!opt_.lazy_updates) return update_vertex(v);
  if (is_pin(v) || !alive_[v]) return;
  if (!heap_.contains(v)) {
    heap_.set(v, -kInf);
    if (by_tolerance_) fresh_.push_back(v);
  }
  dirty_[v] = 1;
}

// The best collapse out of v (its target, -1 when none is possible) and its delta, simulated
// on w alone: callable from any thread, each vertex on one (its failures are its own).
int Engine::best_collapse(Workspace& w, int v, double& delta) {
  collect_star(vh_[v], w.star);
  w.ring_ids.clear();
  for (VertexHandle u : w.star.ring) w.ring_ids.push_back(u->info());
  delta = kInf;
  int best = -1;
  for (int i = 0; i < static_cast<int>(w.ring_ids.size()); ++i) {
    const int u = w.ring_ids[i];
    if (is_pin(u)) continue;
    if (known_to_fail(v, i)) {
      ++w.known_failures;
      continue;
    }
    double d;
    if (!simulate_in_star(w, v, u, d)) remember_failure(v, i);  // (w.star stays v's)
    else if (d < delta) { delta = d; best = u; }
  }
  return best;
}

// Evaluates the vertices of fresh_ at once, on all threads, as update_vertex would one by one
// when each reached the top of the queue (they all would before the next collapse; the queue's
// order of equal keys is by id, so the order of evaluation does not matter).
void Engine::update_fresh() {
  fresh_best_.resize(fresh_.size());
  parallel_.run(static_cast<int>(fresh_.size()), [&](int i, int t) {
    const int v = fresh_[i];
    fresh_best_[i].target = is_pin(v) || !alive_[v] || !dirty_[v] ? -2 : best_collapse(ws_[t], v, fresh_best_[i].delta);
  });
  for (size_t i = 0; i < fresh_.size(); ++i) {
    const int v = fresh_[i];
    const Evaluation& e = fresh_best_[i];
    if (e.target == -2) continue;
    dirty_[v] = 0;
    if (e.target < 0) {
      heap_.remove(v);
    } else {
      best_target_[v] = e.target;
      heap_.set(v, e.delta);
    }
  }
  fresh_.clear();
}

void Engine::update_vertex(int v) {
  dirty_[v] = 0;
  if (is_pin(v) || !alive_[v]) return;
  Star& star = ws_[0].star;
  collect_star(vh_[v], star);
  candidates_.clear();
  for (int i = 0; i < static_cast<int>(star.ring.size()); ++i)
    if (!is_pin(star.ring[i]->info())) candidates_.push_back({v, star.ring[i]->info(), i, 0, false});
  simulate_candidates();
  double best = kInf;
  int best_w = -1;
  for (const Candidate& c : candidates_)
    if (c.ok && c.delta < best) { best = c.delta; best_w = c.dst; }
  if (best_w < 0) {
    heap_.remove(v);
    return;
  }
  best_target_[v] = best_w;
  heap_.set(v, best);
}

// Collects into affected_ the vertices whose best collapse may change with the star of
// `center` (which must be in w.star, its change in w.region): center, its ring and the vertices
// beyond its ring edges; called when that star changes, it also voids their remembered
// failures. A vertex beyond a ring edge that keeps its points (RegionEdge::kept) is left out:
// its own star, faces, positions and records, is all as it was.
void Engine::collect_affected(int center) {
  const Workspace& w = ws_[0];
  auto kept = [&](int record) {
    for (const RegionEdge& e : w.region)
      if (e.record == record) return e.kept;
    return false;
  };
  affected_.clear();
  if (++stamp_now_ == 0) { std::fill(stamp_.begin(), stamp_.end(), 0); stamp_now_ = 1; }
  auto add = [&](VertexHandle u) {
    const int id = u->info();
    if (id < 4 || !alive_[id] || stamp_[id] == stamp_now_) return;
    stamp_[id] = stamp_now_;
    affected_.push_back(id);
  };
  if (alive_[center] && stamp_[center] != stamp_now_ && center >= 4) {
    stamp_[center] = stamp_now_;
    affected_.push_back(center);
  }
  for (size_t i = 0; i < w.star.faces.size(); ++i) {
    add(w.star.ring[i]);
    if (opt_.trim_stencil && kept(w.star.faces[i]->info()[w.star.at[i]])) continue;
    FaceHandle o = w.star.faces[i]->neighbor(w.star.at[i]);
    add(o->vertex(o->index(w.star.faces[i])));
  }
  // Their neighbourhoods change: their remembered failures are void.
  ++epoch_;
  for (int v : affected_) changed_at_[v] = epoch_;
}

void Engine::switch_to_exhaustive() {
  exhaustive_ = true;
  exhaustive_since_ = Clock::now();
  stats_.exhaustive_from = dense_.size();
  heap_.resize(vh_.size());
  if (!by_tolerance_) {
    for (int v : std::vector<int>(dense_)) update_vertex(v);
    return;
  }
  fresh_.assign(dense_.begin(), dense_.end());
  for (int v : fresh_) dirty_[v] = 1;
  update_fresh();
}

bool Engine::relocation_active() const {
  if (opt_.relocate_every_step) return true;
  if (opt_.relocation_steps == 0) return false;
  if (target_ > 0) return dense_.size() <= target_ + opt_.relocation_steps;
  return exhaustive_;
}

// --- The run --------------------------------------------------------------------------------

ReconstructResult Engine::run() {
  ReconstructResult out;
  by_tolerance_ = opt_.tolerance > 0 || opt_.tangential_tolerance > 0;
  auto t0 = Clock::now();
  build_initial_triangulation();
  stats_.seconds_triangulate = seconds_since(t0);

  // Levels, coarsest last; the target is the smallest count asked for.
  std::vector<size_t> levels = opt_.levels;
  if (opt_.target_vertices > 0) levels.push_back(opt_.target_vertices);
  target_ = levels.empty() ? 0 : *std::min_element(levels.begin(), levels.end());
  std::vector<size_t> pending(opt_.levels.begin(), opt_.levels.end());
  std::sort(pending.begin(), pending.end(), std::greater<>());
  pending.erase(std::unique(pending.begin(), pending.end()), pending.end());
  std::vector<std::pair<size_t, Reconstruction>> snapshots;
  const size_t stop_at = opt_.target_vertices;  // 0: until no collapse is within tolerance

  auto t1 = Clock::now();
  const size_t initial = dense_.size();
  const size_t expected = initial > stop_at ? initial - stop_at : 0;
  auto take_levels = [&]() {
    while (!pending.empty() && dense_.size() <= pending.front()) {
      auto te = Clock::now();
      snapshots.push_back({pending.front(), extract(pending.front())});
      stats_.seconds_extract += seconds_since(te);
      pending.erase(pending.begin());
    }
  };
  take_levels();
  if (opt_.sample_size == 0 || (target_ > 0 && dense_.size() <= 5 * target_)) switch_to_exhaustive();
  // The share of multiple-choice rounds that find a collapse, as a moving average: once it is
  // low, random picks waste their simulations and the exhaustive queue takes over.
  double success_rate = 1;
  size_t next_report = 0;
  std::vector<int> ring_ids;
  // Multiple choice by tolerance goes by batches of rounds (simulate_batch); to a vertex target,
  // a round at a time, its candidates bounded first.
  if (opt_.batch_rounds == 0) opt_.batch_rounds = distinct_ > kBatchMinPoints ? kBatchRounds : 1;
  const bool batched = opt_.batch_rounds > 1 && opt_.sample_size > 0 && by_tolerance_;
  while (dense_.size() > stop_at) {
    int src = -1, dst = -1;
    if (!exhaustive_) {
      if (batched) {
        if (batch_candidates_.empty() || batch_next_ == opt_.batch_rounds) simulate_batch();
        best_of_batch_round(src, dst);
      } else {
        candidates_.clear();
        for (size_t s = 0; s < opt_.sample_size; ++s) {
          int u, w, i;
          if (pick_random(u, w, i)) candidates_.push_back({u, w, i, 0, false});
        }
        simulate_candidates();
        double best = kInf;
        for (const Candidate& c : candidates_)
          if (c.ok && c.delta < best) { best = c.delta; src = c.src; dst = c.dst; }
      }
      if (src < 0) {
        success_rate *= 1 - kRateWindow;
        if (success_rate < kMinSuccessRate) switch_to_exhaustive();
        continue;
      }
      success_rate = (1 - kRateWindow) * success_rate + kRateWindow;
    } else {
      // Lazy updates: a vertex whose neighbourhood changed is evaluated again only when it
      // reaches the top (its old key standing in meanwhile).
      if (!fresh_.empty()) update_fresh();
      while (!heap_.empty() && dirty_[heap_.top()]) update_vertex(heap_.top());
      if (heap_.empty()) break;
      src = heap_.top();
      dst = best_target_[src];
    }
    if (!apply_collapse(src, dst)) {
      // A stale choice (only the exhaustive queue can hold one): evaluate it again.
      if (exhaustive_) update_vertex(src);
      continue;
    }
    // The vertices of the old ring are N_{i,1}; their neighbourhoods make the update stencil.
    ring_ids.clear();
    for (VertexHandle u : ws_[0].star.ring) ring_ids.push_back(u->info());
    if (exhaustive_) {
      for (int v : affected_) touch(v);  // (touch never collects)
    }
    if (relocation_active()) relocate_in_order(ring_ids, false, exhaustive_, false);
    if (opt_.validate) check_validity();
    if (!exhaustive_ && target_ > 0 && dense_.size() <= 5 * target_) switch_to_exhaustive();
    take_levels();
    if (opt_.progress && stats_.collapses >= next_report) {
      opt_.progress(stats_.collapses, expected);
      next_report = stats_.collapses + std::max<size_t>(1, expected / 200);
    }
  }
  // A few rounds of relocation of every vertex at the end (each move lowers the cost).
  if (opt_.relocation_steps > 0 || opt_.relocate_every_step) {
    for (size_t round = 0; round < opt_.final_relocation_rounds; ++round)
      if (relocate_in_order(dense_, true, false, true) == 0) break;
  }
  if (opt_.progress) opt_.progress(stats_.collapses, expected);
  auto count = [&](const Workspace& w) {
    stats_.simulations += w.simulations;
    stats_.blocked += w.blocked;
    stats_.tolerance_rejections += w.tolerance_rejections;
    stats_.pruned += w.pruned;
    stats_.known_failures += w.known_failures;
  };
  for (const Workspace& w : ws_) count(w);
  count(winner_ws_);  // the work areas trade places with it and with those of batches
  for (const Workspace& w : batch_best_ws_) count(w);
  for (const Workspace& w : relocation_ws_) count(w);
  stats_.seconds_simplify = seconds_since(t1);
  if (exhaustive_) stats_.seconds_exhaustive = seconds_since(exhaustive_since_);

  auto te = Clock::now();
  out.result = extract(opt_.target_vertices);
  out.result.complete = dense_.size() <= opt_.target_vertices || opt_.target_vertices == 0;
  for (size_t level : opt_.levels) {
    auto it = std::find_if(snapshots.begin(), snapshots.end(), [&](const auto& s) { return s.first == level; });
    if (it != snapshots.end()) {
      out.levels.push_back(it->second);
    } else {
      Reconstruction r = extract(level);
      r.complete = false;
      out.levels.push_back(std::move(r));
    }
  }
  stats_.seconds_extract += seconds_since(te);
  out.stats = stats_;
  return out;
}

// --- Results (Sec. 3.5) ------------------------------------------------------------------------

Reconstruction Engine::extract(size_t target) {
  Reconstruction res;
  res.target = target;
  res.total_mass = total_mass_;
  std::vector<int> index(vh_.size(), -1);
  for (int v : dense_) {
    index[v] = static_cast<int>(res.vertices.size());
    res.vertices.push_back({pos(v).x(), pos(v).y()});
  }
  res.vertex_mass.assign(res.vertices.size(), 0);
  double normal = 0, tangential = 0;
  std::vector<int> degree(res.vertices.size(), 0);
  for (const EdgeRecord& rec : records_) {
    if (!rec.used) continue;
    if (rec.solid) {
      const EdgeCost c = plan_record(ws_[0], rec).edge;
      normal += c.normal;
      tangential += c.tangential;
      ResultEdge e;
      e.a = index[rec.a];
      e.b = index[rec.b];
      e.mass = c.mass;
      e.normal = c.normal;
      e.tangential = c.tangential;
      e.width = c.width > 0 ? c.width : c.ink_width;
      const double len = std::sqrt(CGAL::to_double(CGAL::squared_distance(pos(rec.a), pos(rec.b))));
      e.relevance = relevance(c, len);
      if (e.relevance < opt_.relevance) {
        res.filtered_edges.push_back(e);
      } else {
        res.edges.push_back(e);
        degree[e.a]++;
        degree[e.b]++;
      }
      continue;
    }
    normal += rec.squared_cost;
    if (rec.count == 0) continue;
    const Point pa = pos(rec.a), pb = pos(rec.b);
    for (int s = rec.first; s < rec.first + rec.count; ++s) {
      const Sample& q = samples_[s];
      const double da = is_pin(rec.a) ? kInf : distance2(q.x, q.y, pa);
      const double db = is_pin(rec.b) ? kInf : distance2(q.x, q.y, pb);
      res.vertex_mass[index[da <= db ? rec.a : rec.b]] += q.m;
    }
  }
  if (opt_.component_relevance > 0) drop_weak_components(res, degree);
  for (size_t v = 0; v < res.vertices.size(); ++v)
    if (res.vertex_mass[v] > 0 && degree[v] == 0) res.isolated.push_back({res.vertices[v], res.vertex_mass[v]});
  res.normal_cost = std::sqrt(normal);
  res.tangential_cost = std::sqrt(tangential);
  res.cost = std::sqrt(normal + tangential);
  res.complete = dense_.size() <= target || target == 0;
  if (opt_.keep_triangulation) {
    // Every finite edge carries a record: in record order (not CGAL's address-dependent one).
    for (const EdgeRecord& rec : records_) {
      if (!rec.used || rec.solid) continue;
      const Point a = pos(rec.a), b = pos(rec.b);
      res.ghost_edges.push_back({{a.x(), a.y()}, {b.x(), b.y()}});
    }
  }
  return res;
}

// Outliers chained by short edges (specks): a connected component of kept edges none of whose
// edges reaches the relevance threshold carries no line; its edges move to the filtered ones,
// unless it holds kComponentShare of the edges' mass (a short stroke of a small drawing, an icon:
// relevance grows with a stroke's length over its width, whatever its share of the ink).
void Engine::drop_weak_components(Reconstruction& res, std::vector<int>& degree) const {
  const int nv = static_cast<int>(res.vertices.size());
  std::vector<int> parent(nv);
  std::iota(parent.begin(), parent.end(), 0);
  auto find = [&](int v) {
    while (parent[v] != v) v = parent[v] = parent[parent[v]];
    return v;
  };
  for (const ResultEdge& e : res.edges) parent[find(e.a)] = find(e.b);
  std::vector<double> best(nv, 0), mass(nv, 0);
  double total = 0;
  for (const ResultEdge& e : res.edges) {
    best[find(e.a)] = std::max(best[find(e.a)], e.relevance);
    mass[find(e.a)] += e.mass;
    total += e.mass;
  }
  std::vector<ResultEdge> kept;
  for (const ResultEdge& e : res.edges) {
    if (best[find(e.a)] >= opt_.component_relevance || mass[find(e.a)] >= kComponentShare * total) {
      kept.push_back(e);
    } else {
      res.filtered_edges.push_back(e);
      degree[e.a]--;
      degree[e.b]--;
    }
  }
  res.edges.swap(kept);
}

void Engine::check_validity() const {
  const Triangulation& t = dt_;
  if (!t.is_valid()) throw std::logic_error("otvec: the triangulation is no longer valid");
  for (auto f = dt_.finite_faces_begin(); f != dt_.finite_faces_end(); ++f)
    if (!is_ccw(f->vertex(0)->point(), f->vertex(1)->point(), f->vertex(2)->point()))
      throw std::logic_error("otvec: a face is not counterclockwise");
}

} // namespace otvec::detail
