// otvec: the command line.
#include "otvec/errors.h"
#include "otvec/point_set.h"
#include "otvec/reconstruct.h"

#include <CLI/CLI.hpp>

#include <cstdio>
#include <iostream>

int main(int argc, char** argv) {
  CLI::App app{"otvec: vectorize line art by optimal-transport reconstruction"};
  std::string input;
  size_t vertices = 0;
  app.add_option("input", input, "point set (x y [mass] a line)")->required();
  app.add_option("-n,--vertices", vertices, "target vertex count");
  CLI11_PARSE(app, argc, argv);
  try {
    otvec::PointSet set = otvec::read_point_set_file(input);
    std::printf("%s: %zu points, total mass %g\n", input.c_str(), set.points.size(), set.total_mass());
    if (vertices > 0) {
      otvec::ReconstructOptions o;
      o.target_vertices = vertices;
      const auto res = otvec::reconstruct(set.points, o);
      std::printf("%zu vertices, %zu edges, %zu isolated, cost %g\n", res.result.vertices.size(),
                  res.result.edges.size(), res.result.isolated.size(), res.result.cost);
    }
  } catch (const otvec::InvalidInput& e) {
    std::fprintf(stderr, "otvec: %s\n", e.what());
    return 2;
  } catch (const otvec::IoError& e) {
    std::fprintf(stderr, "otvec: %s\n", e.what());
    return 2;
  }
  return 0;
}
