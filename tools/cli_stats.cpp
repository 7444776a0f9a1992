// The statistics of one run, as --stats writes them.
#include "cli_stats.h"

#include "otvec/curves.h"
#include "otvec/export.h"
#include "otvec/polylines.h"

namespace otvec_cli {

nlohmann::ordered_json stats_json(const Settings& s, const std::string& input, const otvec::VectorizeResult& v, double seconds_export,
                                  double seconds_total) {
  const otvec::ReconstructResult& res = v.reconstruction;
  const otvec::Reconstruction& r = res.result;
  const otvec::ReconstructOptions& eo = v.engine;
  const otvec::TidyStats& tidied = v.tidy;
  nlohmann::ordered_json j;
  j["input"] = input;
  j["points"] = v.input.points.size();
  if (v.image) j["ink_pixels"] = v.ink_pixels;  // before contracted points within a cell merged
  j["total_mass"] = v.input.total_mass();
  j["vertices"] = r.vertices.size();
  j["edges"] = r.edges.size();
  j["isolated_vertices"] = r.isolated.size();
  const std::vector<otvec::Polyline> polylines = otvec::chain_polylines(r);
  j["polylines"] = polylines.size();
  size_t polyline_nodes = 0;
  for (const otvec::Polyline& p : polylines) polyline_nodes += p.vertices.size();
  j["polyline_nodes"] = polyline_nodes;  // vertices written, a junction once a polyline through it
  if (!r.curves.empty()) {
    size_t pieces = 0;
    for (const otvec::CurvePath& c : r.curves) pieces += c.pieces.size();
    j["curve_nodes"] = otvec::curve_nodes(r.curves);
    j["curve_pieces"] = pieces;
  }
  if (v.fill_regions > 0) {
    // The filled areas (only on pages that have them).
    size_t nodes = 0;
    for (const auto& ring : r.outlines) nodes += ring.size();
    j["fills"] = {{"regions", v.fill_regions}, {"share_of_ink", v.fill_share}, {"outlines", r.outlines.size()},
                  {"outline_nodes", nodes}, {"seconds", v.seconds_outlines}};
    if (!r.outline_curves.empty()) j["fills"]["outline_curve_nodes"] = otvec::curve_nodes(r.outline_curves);
  }
  // What the SVG draws: paths after joining (pen lifts), and the pen-up travel between them.
  const otvec::PlotPaths drawn = otvec::drawn_paths(otvec::Format::Svg, {r, v.input, input, ""}, export_options(s));
  j["paths"] = drawn.paths.size();
  j["pen_travel"] = drawn.travel;
  j["width_classes"] = drawn.class_widths;
  j["cost"] = r.cost;
  j["normal_cost"] = r.normal_cost;
  j["tangential_cost"] = r.tangential_cost;
  j["complete"] = r.complete;
  if (v.image) j["speck_fraction"] = v.speck_fraction;
  j["ink_left_out"] = v.ink_left_out;  // share of the mass in isolated vertices and filtered edges
  if (v.image) j["inverted"] = v.inverted;  // light ink on a dark page
  j["seconds"] = {{"load", v.seconds_load},
                  {"triangulate", res.stats.seconds_triangulate},
                  {"simplify", res.stats.seconds_simplify},
                  {"exhaustive", res.stats.seconds_exhaustive},
                  {"extract", res.stats.seconds_extract},
                  {"reconstruct", v.seconds_reconstruct},
                  {"tidy", v.seconds_tidy},
                  {"curves", v.seconds_curves},
                  {"export", seconds_export},
                  {"total", seconds_total}};
  j["engine"] = s.engine;
  j["collapses"] = res.stats.collapses;
  j["initial_vertices"] = res.stats.initial_vertices;
  j["exhaustive_from"] = res.stats.exhaustive_from;
  j["flips"] = res.stats.flips;
  j["relocations"] = res.stats.relocations;
  j["blocked_collapses"] = res.stats.blocked;
  j["tolerance_rejections"] = res.stats.tolerance_rejections;
  j["known_failures"] = res.stats.known_failures;
  j["simulations"] = res.stats.simulations;
  j["pruned_by_bounds"] = res.stats.pruned;
  if (v.tidied) j["tidy"] = {{"snapped", tidied.snapped}, {"light", tidied.light}, {"bridged", tidied.bridged}, {"crossed", tidied.crossed}, {"merged", tidied.merged}, {"undoubled", tidied.undoubled}, {"strays", tidied.strays}, {"loops", tidied.loops}, {"pruned", tidied.pruned}, {"forks", tidied.forks}, {"straightened", tidied.straightened}, {"unfolded", tidied.unfolded}, {"specks", tidied.specks}, {"rounded", tidied.rounded}, {"settled", tidied.settled}, {"curved", tidied.curved}};
  nlohmann::ordered_json levels = nlohmann::ordered_json::array();
  for (size_t i = 0; i < res.levels.size(); ++i)
    levels.push_back({{"level", s.levels[i]}, {"vertices", res.levels[i].vertices.size()},
                      {"edges", res.levels[i].edges.size()}, {"cost", res.levels[i].cost}});
  if (!res.levels.empty()) j["levels"] = levels;
  j["options"] = {{"vertices", eo.target_vertices}, {"tolerance", eo.tolerance}, {"sample", eo.sample_size},
                  {"relocation", eo.relocation_steps}, {"init_points", eo.init_points}, {"relevance", eo.relevance},
                  {"seed", eo.seed}, {"max_width", eo.max_width}, {"mode", s.mode}, {"threshold", s.threshold},
                  {"threshold_used", v.threshold}, {"max_points", s.max_points}, {"scale", s.scale}};
  return j;
}

} // namespace otvec_cli
