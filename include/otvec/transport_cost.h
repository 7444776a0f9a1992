#pragma once
//! \file transport_cost.h
//! Exact W2 transport costs from weighted points to a vertex or an edge (thesis Sec. 2.3-2.4, 3.5).
//!
//! All costs here are squared (N^2, T^2, W2(v)^2): they add up over simplices, and Eq. 2.6 takes
//! the square root of their sum. None of these functions allocates.

#include "otvec/geometry.h"
#include "otvec/point_set.h"

#include <cstddef>
#include <span>

namespace otvec {

//! A point seen from an edge (a, b): its projection clamped to the segment, and its mass.
struct EdgeSample {
  double t = 0;  //!< coordinate of the clamped projection along the edge, in [0, |e|]
  double d = 0;  //!< signed distance to the segment (positive on the left of a->b)
  double m = 0;  //!< mass
};

//! A mass at a coordinate of a line.
struct Atom1d {
  double x = 0;  //!< coordinate
  double m = 0;  //!< mass
};

//! The squared costs of transporting an edge's points onto its uniform measure.
struct EdgeCost {
  double mass = 0;        //!< M_e, the mass on the edge
  double normal = 0;      //!< N^2 (Eq. 2.4, or its width-aware form when width > 0)
  double tangential = 0;  //!< T^2 (Eq. 2.5)
  double width = 0;       //!< w_e, the width of the edge's measure (0: the thesis's bare segment)
  double ink_width = 0;   //!< mass-weighted stroke width the points carry (0: unknown)
  //! N^2 + T^2.
  double total() const { return normal + tangential; }
};

//! The cheaper of the two assignments of Sec. 2.4 for one edge.
struct EdgePlan {
  EdgeCost edge;             //!< costs when the points stay on the edge
  double endpoint_cost = 0;  //!< squared cost when each point goes to its nearest endpoint
  bool solid = false;        //!< true when keeping the points on the edge is cheaper
  //! The squared cost of the chosen assignment.
  double cost() const { return solid ? edge.total() : endpoint_cost; }
};

//! Squared vertex cost, Eq. 2.3: sum of m_i |p_i - v|^2.
double vertex_cost(std::span<const WeightedPoint> points, Vec2 v);

//! The segment (a, b) prepared for projecting many points onto it.
struct EdgeFrame {
  EdgeFrame(Vec2 a, Vec2 b);                      //!< the frame of segment (a, b)
  EdgeSample project(const WeightedPoint& p) const; //!< p's clamped projection and signed distance
  Vec2 a, b;
  double ex, ey, len, inv_len2, inv_len;
};

//! Projects one point onto the segment (a, b), clamped to it.
EdgeSample project_onto_edge(Vec2 a, Vec2 b, const WeightedPoint& p);

//! \brief Squared cost of the optimal 1-D transport of atoms onto a uniform measure of the same mass
//! spread over [-width/2, width/2]: bins of length (m_i / M) width in the atoms' order, each atom
//! paying m_i (l_i^2 / 12 + c_i^2) with c_i its offset from its bin's centre.
//! \param sorted atoms sorted by coordinate, coordinates relative to the centre of the support
//! \param width length of the support, >= 0 (0 gives sum of m_i x_i^2)
double uniform_transport_1d(std::span<const Atom1d> sorted, double width);

//! \brief The width minimizing uniform_transport_1d over width >= 0 (closed form, see the .cpp).
//! \param sorted atoms sorted by coordinate
double optimal_width_1d(std::span<const Atom1d> sorted);

//! \brief A lower bound of uniform_transport_1d from the atoms' first two moments, unsorted:
//! M ((mean - 0)^2 + (deviation - width / sqrt 12)^2) (Gelbrich's bound on W2 with a uniform measure).
//! \param mass M, the atoms' total mass (> 0)
//! \param moment1 sum of m_i x_i, coordinates relative to the centre of the support
//! \param moment2 sum of m_i x_i^2
//! \param width length of the support, >= 0
double uniform_transport_1d_bound(double mass, double moment1, double moment2, double width);

//! The widths an edge's measure may take (width-aware transport); {0, 0} is the thesis's bare segment.
struct WidthRange {
  double min = 0;  //!< smallest width, >= 0
  double max = 0;  //!< largest width, >= min
};

//! \brief Normal and tangential costs of an edge of length `length` for its samples (Eq. 2.4-2.5).
//! \param samples the edge's points, projected; reordered by this call
//! \param widths the widths w_e the edge's measure may take: the normal cost is the 1-D transport
//!        of the signed offsets onto [-w_e/2, w_e/2], with w_e the optimal width clamped to the
//!        range; {0, 0} gives Eq. 2.4
//! \param scratch room for samples.size() atoms
EdgeCost edge_cost(std::span<EdgeSample> samples, double length, WidthRange widths, std::span<Atom1d> scratch);

//! \brief Sec. 2.4 for one edge: the cheaper of keeping its points and sending each to its
//! nearest endpoint (ties go to the endpoints, so that a point exactly on a vertex stays there).
//! \param endpoint_cost squared cost of sending each point to its nearest endpoint
EdgePlan choose_edge_or_endpoints(const EdgeCost& edge, double endpoint_cost);

//! Relevance r_e = M_e |e|^2 / (N^2 + T^2) of Sec. 3.5 (infinite for a cost of zero).
double relevance(const EdgeCost& edge, double length);

} // namespace otvec
