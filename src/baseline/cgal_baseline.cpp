// CGAL's Optimal_transportation_reconstruction_2, wrapped to give otvec's plain result.
#include "otvec/cgal_baseline.h"

#include "otvec/errors.h"

#include <CGAL/Exact_predicates_inexact_constructions_kernel.h>
#include <CGAL/Optimal_transportation_reconstruction_2.h>
#include <CGAL/Random.h>
#include <CGAL/property_map.h>

#include <chrono>
#include <cmath>
#include <map>
#include <utility>

namespace otvec {
namespace {

using K = CGAL::Exact_predicates_inexact_constructions_kernel;
using PointMass = std::pair<K::Point_2, K::FT>;
using PointMap = CGAL::First_of_pair_property_map<PointMass>;
using MassMap = CGAL::Second_of_pair_property_map<PointMass>;
using Otr = CGAL::Optimal_transportation_reconstruction_2<K, PointMap, MassMap>;

// Reaches into the package's triangulation for its costs and masses (protected members).
class OpenOtr : public Otr {
public:
  using Otr::Otr;
  Reconstruction result(double relevance_threshold, double total_mass) const {
    Reconstruction res;
    res.total_mass = total_mass;
    std::map<const void*, int> index;
    for (auto v = m_dt.finite_vertices_begin(); v != m_dt.finite_vertices_end(); ++v) {
      if (v->pinned()) continue;
      index[&*v] = static_cast<int>(res.vertices.size());
      res.vertices.push_back({v->point().x(), v->point().y()});
    }
    res.vertex_mass.assign(res.vertices.size(), 0);
    std::vector<int> degree(res.vertices.size(), 0);
    double normal = 0, tangential = 0;
    for (auto e = m_dt.finite_edges_begin(); e != m_dt.finite_edges_end(); ++e) {
      const auto& cost = m_dt.get_cost(*e);
      normal += cost.norm();
      tangential += cost.tang();
      if (m_dt.is_ghost(*e)) continue;
      auto s = m_dt.source_vertex(*e), t = m_dt.target_vertex(*e);
      if (s->pinned() || t->pinned()) continue;
      ResultEdge re;
      re.a = index[&*s];
      re.b = index[&*t];
      re.mass = m_dt.get_mass(*e);
      re.normal = cost.norm();
      re.tangential = cost.tang();
      re.relevance = m_dt.get_edge_relevance(*e);
      if (re.relevance < relevance_threshold) {
        res.filtered_edges.push_back(re);
      } else {
        degree[re.a]++;
        degree[re.b]++;
        res.edges.push_back(re);
      }
    }
    for (auto v = m_dt.finite_vertices_begin(); v != m_dt.finite_vertices_end(); ++v) {
      if (v->pinned() || !v->has_sample_assigned()) continue;
      const int i = index[&*v];
      if (degree[i] == 0) res.isolated.push_back({res.vertices[i], 0.0});
    }
    res.normal_cost = std::sqrt(normal);
    res.tangential_cost = std::sqrt(tangential);
    res.cost = std::sqrt(normal + tangential);
    return res;
  }
};

} // namespace

ReconstructResult reconstruct_with_cgal(const std::vector<WeightedPoint>& points, const ReconstructOptions& options) {
  if (points.empty()) throw InvalidInput("reconstruct: the point set is empty");
  if (options.target_vertices == 0 && !(options.tolerance > 0))
    throw InvalidInput("reconstruct: give a target vertex count or a tolerance");
  std::vector<PointMass> input;
  input.reserve(points.size());
  double total = 0;
  for (const WeightedPoint& p : points) {
    if (!std::isfinite(p.x) || !std::isfinite(p.y) || !(p.mass > 0))
      throw InvalidInput("reconstruct: a point has a non-finite coordinate or a mass <= 0");
    input.push_back({K::Point_2(p.x, p.y), p.mass});
    total += p.mass;
  }
  CGAL::get_default_random() = CGAL::Random(static_cast<unsigned>(options.seed));
  using Clock = std::chrono::steady_clock;
  auto t0 = Clock::now();
  OpenOtr otr(input, PointMap(), MassMap());
  auto t1 = Clock::now();
  otr.set_random_sample_size(options.sample_size);
  if (options.relevance > 0) otr.set_relevance(options.relevance);
  if (options.target_vertices > 0)
    otr.run_until(options.target_vertices);
  else
    otr.run_under_wasserstein_tolerance(options.tolerance);
  auto t2 = Clock::now();
  ReconstructResult out;
  out.result = otr.result(options.relevance, total);
  out.result.target = options.target_vertices;
  out.result.complete = options.target_vertices == 0 || otr.number_of_vertices() <= options.target_vertices;
  out.stats.input_points = points.size();
  out.stats.seconds_triangulate = std::chrono::duration<double>(t1 - t0).count();
  out.stats.seconds_simplify = std::chrono::duration<double>(t2 - t1).count();
  return out;
}

} // namespace otvec
