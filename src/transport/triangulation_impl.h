#pragma once
// Template part of triangulation.h.

#include <stdexcept>
#include <utility>

namespace otvec::detail {

template <class NewEdgeRecord>
void replace_star(Tds& tds, VertexHandle center, const Star& star, const std::vector<NewTriangle>& triangles,
                  NewEdgeRecord&& new_edge_record, ReplaceScratch& scratch) {
  const size_t k = star.ring.size();
  // Outside neighbours across the ring edges, and their records.
  std::vector<ReplaceScratch::Border>& border = scratch.border;
  border.resize(k);
  for (size_t i = 0; i < k; ++i) {
    FaceHandle f = star.faces[i];
    int c = star.at[i];
    FaceHandle o = f->neighbor(c);
    border[i] = {star.ring[i], star.ring[(i + 1) % k], o, o->index(f), f->info()[c]};
  }
  std::vector<FaceHandle>& created = scratch.created;
  created.clear();
  for (const NewTriangle& t : triangles) {
    FaceHandle f = tds.create_face(t.v[0], t.v[1], t.v[2]);
    f->info() = {-1, -1, -1};
    created.push_back(f);
  }
  // Inner edges, matched in pairs.
  std::vector<ReplaceScratch::Inner>& open = scratch.open;
  open.clear();
  for (FaceHandle f : created) {
    for (int i = 0; i < 3; ++i) {
      VertexHandle a = f->vertex(Triangulation::ccw(i)), b = f->vertex(Triangulation::cw(i));
      bool done = false;
      for (ReplaceScratch::Border& e : border) {
        if ((e.a == a && e.b == b) || (e.a == b && e.b == a)) {
          f->set_neighbor(i, e.outside);
          e.outside->set_neighbor(e.outside_index, f);
          f->info()[i] = e.record;
          done = true;
          break;
        }
      }
      if (done) continue;
      for (size_t j = 0; j < open.size(); ++j) {
        if (open[j].a == b && open[j].b == a) {
          FaceHandle g = open[j].f;
          f->set_neighbor(i, g);
          g->set_neighbor(open[j].i, f);
          const int rec = new_edge_record(a, b);
          f->info()[i] = rec;
          g->info()[open[j].i] = rec;
          open[j] = open.back();
          open.pop_back();
          done = true;
          break;
        }
      }
      if (!done) open.push_back({a, b, f, i});
    }
  }
  if (!open.empty()) throw std::logic_error("otvec: replace_star: the new triangles do not tile the star");
  for (FaceHandle f : star.faces) tds.delete_face(f);
  tds.delete_vertex(center);
  for (FaceHandle f : created)
    for (int i = 0; i < 3; ++i) f->vertex(i)->set_face(f);
}

} // namespace otvec::detail
