// The engine's set-up (Sec. 3.2): the input checked and merged, the sample pool, the first triangulation T0 and its plans.
#include "transport/engine_internal.h"

namespace otvec::detail {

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
// point: the collapses remove the others and relocation places corners).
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

} // namespace otvec::detail
