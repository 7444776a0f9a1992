// The clean-up (tidy): its passes, run in a fixed order by a table, on one graph.
#include "tidy/tidy_graph.h"

namespace otvec {
namespace {

using tidy_detail::Graph;
using tidy_detail::PointGrid;

// What a pass sees: the graph, the options, the ink (may be empty) and the counters it adds to.
struct Run {
  Graph& g;
  const TidyOptions& o;
  std::span<const WeightedPoint> ink;
  TidyStats& stats;
};

struct Pass {
  const char* name;
  bool (*on)(const TidyOptions&);  // whether the options ask for it
  void (*run)(Run&);
};

// The order matters: ends first (strays out, then joins), then junctions, doubles
// and spurs, then the shape of the chains, specks last; curves on what is left.
constexpr Pass kPasses[] = {
    {"strays", [](const TidyOptions& o) { return o.undouble > 0; }, [](Run& r) { r.stats.strays = r.g.drop_strays(); }},
    {"snap", [](const TidyOptions& o) { return o.snap > 0; },
     [](Run& r) {
       r.stats.snapped = r.g.snap_ends();
       r.stats.light = r.g.light_ends();
     }},
    {"bridge", [](const TidyOptions& o) { return o.bridge > 0; }, [](Run& r) { r.stats.bridged = r.g.bridge_ends(); }},
    {"cross", [](const TidyOptions& o) { return o.cross > 0; }, [](Run& r) { r.stats.crossed = r.g.join_crossings(); }},
    {"merge", [](const TidyOptions& o) { return o.merge > 0; }, [](Run& r) { r.stats.merged = r.g.merge_junctions(); }},
    {"undouble", [](const TidyOptions& o) { return o.undouble > 0; }, [](Run& r) { r.stats.undoubled = r.g.undouble(); }},
    {"spurs", [](const TidyOptions& o) { return o.spur > 0; }, [](Run& r) { r.stats.pruned = r.g.prune_spurs(); }},
    {"forks", [](const TidyOptions& o) { return o.fork; },
     [](Run& r) {
       r.stats.forks = r.g.close_forks();
       if (r.stats.forks > 0 && r.o.merge > 0) r.stats.merged += r.g.merge_junctions();  // the moved junctions
     }},
    {"loops", [](const TidyOptions& o) { return o.undouble > 0; }, [](Run& r) { r.stats.loops = r.g.drop_loops(); }},
    {"straighten", [](const TidyOptions& o) { return o.straighten > 0; },
     [](Run& r) { r.stats.straightened = r.g.straighten(r.o.straighten); }},
    {"unfold", [](const TidyOptions& o) { return o.fold > 0; }, [](Run& r) { r.stats.unfolded = r.g.unfold(); }},
    {"specks", [](const TidyOptions& o) { return o.speck > 0; }, [](Run& r) { r.stats.specks = r.g.drop_specks(); }},
    {"curves", [](const TidyOptions& o) { return o.curve_offset > 0; },
     [](Run& r) {
       if (r.ink.empty()) return;
       const PointGrid grid(r.ink, 4.0);  // the ink, for both steps
       if (r.o.bend_min_turn > 0) r.stats.rounded = r.g.round_bends(r.ink, grid, r.stats.settled);
       r.stats.curved = r.g.follow_curves(r.ink, grid);
     }},
};

} // namespace

TidyStats tidy(Reconstruction& r, const TidyOptions& options, std::span<const WeightedPoint> ink,
               const std::function<bool(double, double)>& on_ink, const std::function<double(double, double)>& darkness) {
  TidyStats stats;
  if (r.edges.empty()) return stats;
  Graph g(r, options, on_ink, darkness);
  Run run{g, options, ink, stats};
  for (const Pass& p : kPasses)
    if (p.on(options)) p.run(run);
  g.compact();
  return stats;
}

} // namespace otvec
