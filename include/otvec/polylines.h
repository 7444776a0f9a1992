#pragma once
//! \file polylines.h
//! Chaining a reconstruction's edges into polylines.

#include "otvec/reconstruct.h"

#include <vector>

namespace otvec {

//! A chain of vertices joined by kept edges.
struct Polyline {
  std::vector<int> vertices;  //!< vertex indices in order (a closed one does not repeat its first)
  std::vector<int> edges;     //!< edge indices, edges[i] joins vertices[i] and vertices[i + 1] (cyclically when closed)
  bool closed = false;        //!< true when the chain is a cycle through vertices of degree 2
};

//! \brief Chains the kept edges through vertices of degree 2; junctions and endpoints end a chain.
//! Every edge is in exactly one polyline.
std::vector<Polyline> chain_polylines(const Reconstruction& r);

//! \brief Stroke width of a polyline from its edges: the mass-weighted mean of their widths when
//! the width model gave them one, else sqrt(12 N^2 / M) from the normal spread of its points.
double polyline_width(const Reconstruction& r, const Polyline& p);

} // namespace otvec
