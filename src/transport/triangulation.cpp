// Local operations on the engine's triangulation.
#include "transport/triangulation.h"

namespace otvec::detail {

void collect_star(VertexHandle v, Star& star) {
  star.clear();
  FaceHandle start = v->face();
  FaceHandle f = start;
  do {
    const int i = f->index(v);
    star.faces.push_back(f);
    star.at.push_back(i);
    star.ring.push_back(f->vertex(Triangulation::ccw(i)));
    f = f->neighbor(Triangulation::ccw(i));
  } while (f != start);
}

} // namespace otvec::detail
