#pragma once
// The colour of each kept edge's ink, from the image's colours.
#include "otvec/raster.h"
#include "otvec/reconstruction.h"

namespace otvec::detail {

// r.edge_colors: for each kept edge, the mean colour of the inkiest pixel (the farthest from the
// paper's colour) near each of its samples, one every 2 px, weighted by how far it is.
void colour_edges(Reconstruction& r, const ColourImage& image);

} // namespace otvec::detail
