#pragma once
// The order of open paths that keeps a pen's travel between them short.
#include "otvec/geometry.h"

#include <vector>

namespace otvec::detail {

// Which item goes where, and which are drawn from their end to their start.
struct PenOrder {
  std::vector<int> order;      // item indices, in drawing order
  std::vector<char> reversed;  // per item: drawn end to start
};

// Items i are drawn from starts[i] to ends[i] (or back); the order starts at the item end
// nearest the top left, goes on to the nearest free end (nearest neighbour), then is improved
// by 2-opt moves (a stretch of the order reversed, each of its items turned) and or-opt moves
// (one item put elsewhere, either way round) between each end and its nearest few, until no
// move shortens the travel.
PenOrder pen_order(const std::vector<Vec2>& starts, const std::vector<Vec2>& ends);

} // namespace otvec::detail
