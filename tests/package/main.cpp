// Reads an image through the installed library and reconstructs it: prints the edge count.
#include <otvec/raster.h>
#include <otvec/reconstruct.h>

#include <cstdio>

int main(int argc, char** argv) {
  if (argc != 2) return 2;
  const otvec::RasterPoints rp = otvec::read_image_points(argv[1], {});
  otvec::ReconstructOptions o;
  o.tolerance = 1;
  const otvec::ReconstructResult res = otvec::reconstruct(rp.points.points, o);
  std::printf("edges %zu\n", res.result.edges.size());
  return res.result.edges.empty() ? 1 : 0;
}
