#pragma once
//! \file reconstruction.h
//! A reconstruction as plain data: vertices, edges with their costs, isolated vertices. What the
//! engine returns, the clean-up changes and the exporters draw, without the engine.

#include "otvec/geometry.h"

#include <cstddef>
#include <cstdint>
#include <vector>

namespace otvec {

//! A solid edge of the reconstruction.
struct ResultEdge {
  int a = 0;              //!< index of the first vertex
  int b = 0;              //!< index of the second vertex
  double mass = 0;        //!< M_e
  double normal = 0;      //!< N^2, squared normal cost
  double tangential = 0;  //!< T^2, squared tangential cost
  double relevance = 0;   //!< r_e of Sec. 3.5
  double width = 0;       //!< w_e, the edge's band width, else the stroke width of its points (0: unknown)
};

//! A vertex that carries mass and no kept edge.
struct IsolatedVertex {
  Vec2 position;   //!< where it is
  double mass = 0; //!< its mass M_v
};

//! A segment, for drawing the triangulation.
struct Segment {
  Vec2 a;  //!< one end
  Vec2 b;  //!< other end
};

//! A piece of a curve path, from where the previous piece ended (or the path's start): a cubic
//! Bezier through two control points, or a straight segment.
struct CurvePiece {
  Vec2 c1, c2;           //!< control points (a straight piece: its ends)
  Vec2 end;              //!< where the piece ends
  bool straight = false; //!< a straight segment
  bool corner = false;   //!< the path turns sharply at `end` (no tangent continuity there)
};

//! One polyline of the reconstruction as curves: the same ends and junctions, in order.
struct CurvePath {
  Vec2 start;                      //!< the first vertex
  std::vector<CurvePiece> pieces;  //!< at least one
  bool closed = false;             //!< ends where it starts
  double width = 0;                //!< the polyline's stroke width (polyline_width)
};

//! One reconstruction: plain data that exporters can use without the engine.
struct Reconstruction {
  std::vector<Vec2> vertices;          //!< vertex positions (pins excluded)
  std::vector<double> vertex_mass;     //!< M_v per vertex (points sent to that vertex)
  std::vector<ResultEdge> edges;       //!< kept solid edges
  std::vector<ResultEdge> filtered_edges; //!< solid edges dropped by the relevance threshold
  std::vector<IsolatedVertex> isolated;//!< vertices with mass and no kept edge
  std::vector<Segment> ghost_edges;    //!< triangulation edges carrying no mass (when asked)
  std::vector<uint32_t> edge_colors;   //!< per kept edge, 0xRRGGBB of its ink (when the colours were kept), else empty
  double cost = 0;             //!< W2 of the plan, Eq. 2.6
  double normal_cost = 0;      //!< sqrt of the normal parts (edges' N^2 and vertices' Eq. 2.3)
  double tangential_cost = 0;  //!< sqrt of the edges' T^2
  double total_mass = 0;       //!< mass of the input
  size_t target = 0;           //!< the vertex count this result was asked for (0: tolerance)
  bool complete = true;        //!< false when the run stopped before the vertex count
  //! The curve stage's fit (curves.h): one path a polyline, in chain_polylines' order; empty when
  //! not fitted. Written by the exporters that draw curves.
  std::vector<CurvePath> curves;
  //! Filled areas (outlines.h): closed outlines, each not repeating its first vertex, the area
  //! inside where an odd number of them enclose (even-odd rule; holes are outlines too).
  std::vector<std::vector<Vec2>> outlines;
  //! The curve stage's fit of the outlines (closed paths, in any order); empty when not fitted.
  std::vector<CurvePath> outline_curves;
};

} // namespace otvec
