#pragma once
// The transport-simplification engine (thesis chapter 3): a triangulation, a point-to-simplex
// assignment kept on its edges, and greedy half-edge collapses ordered by transport cost.

#include "otvec/reconstruct.h"
#include "transport/indexed_heap.h"
#include "transport/nearest_segment.h"
#include "transport/parallel_for.h"
#include "transport/triangulation.h"

#include <chrono>
#include <random>
#include <vector>

namespace otvec::detail {

// An input point (coincident ones merged), threaded on the list of the edge it is assigned to.
struct Sample {
  double x, y, m;
  double wm;  // mass times the point's stroke width (0 without widths)
};

// What an edge of the triangulation carries: its points and the plan of Sec. 2.4 for them.
// (Kept small: there are about three per input point. The parts of a solid edge's cost are
// computed again when the result is extracted.)
struct EdgeRecord {
  int first = 0;   // its samples: samples_[first, first + count)
  int count = 0;
  int a = -1, b = -1;  // vertex ids
  double squared_cost = 0;  // of the chosen plan
  bool solid = false;
  bool used = false;
  bool tolerable = true;  // its plan keeps the tolerances
  double cost() const { return squared_cost; }
};

// An edge of a region being re-triangulated, and the samples the simulation gives it.
struct RegionEdge {
  int a, b;        // vertex ids
  int record;      // existing record, or -1 for a new edge
  int first = 0;   // its samples: bucket_[first, first + count)
  int count = 0;
  double mass = 0;   // of those samples
  double bound = 0;  // sum of mass times squared distance to the segment
  double su = 0, suu = 0, ends = 0;  // region_bound: sums of m u, m u^2 (u along the segment in [0, 1]) and m times squared distance to the nearer end
  bool kept = false; // keeps its record's endpoints and points, hence its plan
  EdgePlan plan = {};  // (when not kept)
  bool tolerable = true;
};

// What a bounded simulation keeps for Engine::complete_collapse: the region as assign_region
// left it, and the samples and their edges.
struct PendingCollapse {
  std::vector<RegionEdge> region;
  std::vector<int> assign, collected;
  double old_cost = 0;
};

// The work area of one simulation (no allocation once warmed up); one per thread.
struct Workspace {
  Star star;
  std::vector<int> star_records;             // the star's spokes and ring edges
  std::vector<int> poly;                     // ring after flips
  std::vector<std::array<int, 3>> flips;     // triangles left outside by flips
  std::vector<int> collected;                // samples to reassign (collect_points)
  std::vector<int> collected_record;         // the record each came from
  std::vector<double> collected_x, collected_y;  // their coordinates
  int moved = -1;                            // the vertex a relocation moves (-1: none)
  Point moved_to;                            // and where: its position in this work area
  std::vector<double> best_d;                // per collected sample: squared distance to the nearest segment so far
  std::vector<int64_t> best_segment;         // and that segment (as wide as a double, for vector selects)
  int collected_src = -1;                    // the vertex whose star they are (-1: none)
  uint64_t collected_version = 0;            // Engine::version_ when collected
  double collected_cost = 0;                 // the old cost of that star's edges
  std::vector<int> edge_points;              // the samples of one edge
  std::vector<int> assign;                   // region edge of each collected sample
  std::vector<int> bucket;                   // collected samples grouped by region edge
  std::vector<RegionEdge> region;
  std::vector<Segment> segments;             // assign_region: the region's edges that take points
  std::vector<NewTriangle> triangles;
  std::vector<EdgeSample> edge_samples;
  std::vector<Atom1d> atoms;
  struct Blocking { int index; double d; };
  std::vector<Blocking> blocking;
  std::vector<int> ring_ids;                 // best_collapse: the ring of the vertex
  size_t simulations = 0, blocked = 0, tolerance_rejections = 0, pruned = 0, known_failures = 0;  // counters, summed at the end
};

class Engine {
public:
  Engine(const std::vector<WeightedPoint>& points, const ReconstructOptions& options);
  ReconstructResult run();

private:
  // --- set-up (Sec. 3.2, 3.6.1)
  size_t initial_point_count() const;
  double initial_cell() const;
  std::vector<int> cell_representatives(double c) const;
  int nearest_centroid(const std::pair<uint64_t, int>* b, const std::pair<uint64_t, int>* e) const;
  bool straight_run(const std::pair<uint64_t, int>* b, const std::pair<uint64_t, int>* e, double c) const;
  void build_initial_triangulation();
  int new_record(int a, int b);
  void free_record(int r);
  void lay_out_samples(const std::vector<int>& record_of);
  void compact_samples();
  void refresh_record(Workspace& w, int r);
  EdgePlan plan_record(Workspace& w, const EdgeRecord& rec);

  // --- costs of one edge, and of a region (Sec. 2.3-2.4)
  EdgePlan plan_edge(Workspace& w, int a, int b, const int* samples, int n);
  double evaluate_region(Workspace& w, bool& within_tolerance);
  bool assign_region(Workspace& w);
  double region_bound(Workspace& w);
  double plan_region(Workspace& w, std::vector<RegionEdge>& region, const std::vector<int>& assign,
                     const std::vector<int>& collected, bool& within_tolerance);
  bool tolerable(const EdgePlan& plan) const;
  void commit_region(Workspace& w);

  // --- collapse (Sec. 3.3, 3.3.1)
  double collect_points(Workspace& w, int src);
  bool simulate_collapse(Workspace& w, int src, int dst, double& delta, PendingCollapse* pending = nullptr);
  bool simulate_in_star(Workspace& w, int src, int dst, double& delta, PendingCollapse* pending = nullptr);
  bool complete_collapse(Workspace& w, PendingCollapse& pending, double& delta);
  void simulate_candidates();
  bool make_collapsible(Workspace& w, int src, int dst);
  bool apply_collapse(int src, int dst);

  // --- relocation (Sec. 3.4)
  bool evaluate_relocation(Workspace& w, int v);
  void commit_relocation(Workspace& w);
  size_t relocate_in_order(const std::vector<int>& order, bool skip_unchanged, bool touch_queue, bool in_blocks);
  bool optimal_position(const Workspace& w, int v, Vec2& out) const;

  // --- queues (Sec. 3.3, 3.6.2)
  bool pick_random(int& src, int& dst, int& ring_index);
  template <class Below>
  bool pick_with(Workspace& w, Below&& below, int& src, int& dst, int& ring_index) const;
  void simulate_batch();
  void best_of_batch_round(int& src, int& dst);
  void update_vertex(int v);
  int best_collapse(Workspace& w, int v, double& delta);
  void update_fresh();
  void touch(int v);
  void collect_affected(int center_or_minus1);
  void switch_to_exhaustive();
  bool is_pin(int v) const { return v < 4; }
  Point pos(int v) const { return vh_[v]->point(); }
  // v's position in a work area's evaluation (a relocation's vertex where it would go).
  Point pos(const Workspace& w, int v) const { return v == w.moved ? w.moved_to : vh_[v]->point(); }
  bool relocation_active() const;

  // --- results (Sec. 3.5)
  Reconstruction extract(size_t target);
  void drop_weak_components(Reconstruction& res, std::vector<int>& degree) const;
  void check_validity() const;

  ReconstructOptions opt_;
  // Every edge's samples side by side, in one pool: an edge whose points change gets a new run
  // at the end, and compact_samples() drops the old runs once they take as much room as the live.
  std::vector<Sample> samples_;
  std::vector<Sample> spare_samples_;  // the other pool of compact_samples()
  size_t distinct_ = 0;  // live samples (distinct input points)
  double total_mass_ = 0;
  size_t input_points_ = 0;

  Delaunay dt_;
  std::vector<VertexHandle> vh_;  // by vertex id; ids 0-3 are the pins
  std::vector<char> alive_;
  std::vector<int> dense_;        // alive non-pin vertex ids, for random picks
  std::vector<int> dense_pos_;
  std::vector<EdgeRecord> records_;
  std::vector<int> free_records_;

  std::mt19937_64 rng_;
  IndexedHeap heap_;
  std::vector<int> best_target_;
  // Vertices touched while out of the exhaustive queue (they went in at the top), evaluated all
  // at once by update_fresh before the next collapse; and what that gives.
  std::vector<int> fresh_;
  struct Evaluation { int target; double delta; };
  std::vector<Evaluation> fresh_best_;
  std::vector<char> dirty_;
  bool exhaustive_ = false;
  bool by_tolerance_ = false;     // a tolerance is set: rounds go by batches, fresh vertices at once
  std::chrono::steady_clock::time_point exhaustive_since_;
  size_t target_ = 0;

  std::vector<Workspace> ws_;     // one per thread; ws_[0] is the main thread's
  // The work area of the best candidate of the last serial round, kept for apply_collapse (it
  // then need not simulate that collapse again), while winner_ready_ and nothing was committed.
  Workspace winner_ws_;
  bool winner_ready_ = false;
  int winner_src_ = -1, winner_dst_ = -1;
  ParallelFor parallel_;
  uint64_t version_ = 0;          // counts the changes of the plan (commits)
  std::vector<int> affected_;
  std::vector<int> todo_;         // candidates to simulate
  std::vector<int> dead_records_;
  ReplaceScratch replace_scratch_;  // apply_collapse's, for replace_star
  std::vector<unsigned> stamp_;
  unsigned stamp_now_ = 0;
  // Failed collapses, remembered until their vertex's neighbourhood changes: by vertex, the epoch
  // of its last change, and the ring positions (< 64) whose collapse failed since.
  uint64_t epoch_ = 0;
  std::vector<uint64_t> changed_at_, failed_at_, failed_mask_;
  std::vector<uint64_t> relocation_failed_at_;  // 1 + the epoch of the last failed relocation, 0: none
  bool known_to_fail(int src, int ring_index) const;
  void remember_failure(int src, int ring_index);
  struct Candidate {
    int src, dst, ring_index;
    double delta;
    bool ok;
    double bound = 0;     // a lower bound of delta (simulate_collapse with a PendingCollapse)
    bool pruned = false;  // not simulated in full: its bound exceeds another's delta
  };
  std::vector<int> by_bound_, batch_;
  std::vector<PendingCollapse> pending_;  // by candidate
  std::vector<Candidate> candidates_;
  // Multiple-choice rounds by tolerance, picked and simulated batch_rounds at a time against the
  // triangulation as it stood (batch_epoch_); a round's candidates whose star changed since are
  // simulated again when their round comes.
  std::vector<Candidate> batch_candidates_;
  std::vector<uint64_t> batch_seeds_;
  size_t batch_next_ = 0;   // the next round of the batch
  uint64_t batch_epoch_ = 0;
  // By round and thread, the work area of that thread's best candidate of the round, and which
  // candidate it is (-1: none), kept for apply_collapse while its star and the pool stand.
  std::vector<Workspace> batch_best_ws_;
  std::vector<int> batch_best_;
  std::vector<Workspace> relocation_ws_;  // relocate_in_order: by vertex of a block
  std::vector<char> relocation_ok_;
  size_t compactions_ = 0, batch_compactions_ = 0;

  ReconstructStats stats_;
};

} // namespace otvec::detail
