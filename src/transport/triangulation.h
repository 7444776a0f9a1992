#pragma once
// The CGAL triangulation the engine works on, and the local operations it needs.

#include <CGAL/Delaunay_triangulation_2.h>
#include <CGAL/Exact_predicates_inexact_constructions_kernel.h>
#include <CGAL/Triangulation_face_base_with_info_2.h>
#include <CGAL/Triangulation_vertex_base_with_info_2.h>

#include <array>
#include <vector>

namespace otvec::detail {

using Kernel = CGAL::Exact_predicates_inexact_constructions_kernel;
using Point = Kernel::Point_2;
// Vertex info: the vertex id (-1 for the infinite vertex).
using VertexBase = CGAL::Triangulation_vertex_base_with_info_2<int, Kernel>;
// Face info: the id of the edge record of each of the face's three edges (-1 when infinite).
using FaceBase = CGAL::Triangulation_face_base_with_info_2<std::array<int, 3>, Kernel>;
using Tds = CGAL::Triangulation_data_structure_2<VertexBase, FaceBase>;
using Delaunay = CGAL::Delaunay_triangulation_2<Kernel, Tds>;
using Triangulation = CGAL::Triangulation_2<Kernel, Tds>;
using VertexHandle = Delaunay::Vertex_handle;
using FaceHandle = Delaunay::Face_handle;

// Is (a, b, c) a strict counterclockwise turn? Exact.
inline bool is_ccw(const Point& a, const Point& b, const Point& c) {
  return CGAL::orientation(a, b, c) == CGAL::LEFT_TURN;
}

// The one-ring of an interior vertex: ring[k] and ring[k+1] (cyclically) span face faces[k],
// counterclockwise; in faces[k] the vertex sits at index at[k].
struct Star {
  std::vector<VertexHandle> ring;
  std::vector<FaceHandle> faces;
  std::vector<int> at;
  void clear() { ring.clear(); faces.clear(); at.clear(); }
};

// Fills `star` with the one-ring of v (which must not be on the convex hull).
void collect_star(VertexHandle v, Star& star);

// A triangle to create, counterclockwise.
struct NewTriangle {
  std::array<VertexHandle, 3> v;
};

// What replace_star works in (kept by the caller: no allocation per collapse once warmed up).
struct ReplaceScratch {
  struct Border { VertexHandle a, b; FaceHandle outside; int outside_index; int record; };
  struct Inner { VertexHandle a, b; FaceHandle f; int i; };
  std::vector<Border> border;      // the ring edges, with the faces outside them
  std::vector<FaceHandle> created;
  std::vector<Inner> open;         // new inner edges not yet matched with their twin
};

// Replaces the faces of `star` (around `center`, which is deleted) by `triangles`, which must
// tile the same polygon. Stitches neighbours and vertex-face links. Edge records: the ring
// edges keep theirs; `new_edge_record(a, b)` gives the record of each new inner edge.
template <class NewEdgeRecord>
void replace_star(Tds& tds, VertexHandle center, const Star& star, const std::vector<NewTriangle>& triangles,
                  NewEdgeRecord&& new_edge_record, ReplaceScratch& scratch);

} // namespace otvec::detail

#include "transport/triangulation_impl.h"
