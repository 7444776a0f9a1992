// reconstruct(): the library's entry point to the transport-simplification engine.
#include "otvec/reconstruct.h"

#include "transport/engine.h"

namespace otvec {

ReconstructResult reconstruct(const std::vector<WeightedPoint>& points, const ReconstructOptions& options) {
  detail::Engine engine(points, options);
  return engine.run();
}

} // namespace otvec
