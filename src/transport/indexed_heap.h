#pragma once
// A binary min-heap of ids keyed by double, with O(log n) update and removal of any id.

#include <cstdint>
#include <limits>
#include <utility>
#include <vector>

namespace otvec::detail {

class IndexedHeap {
public:
  // Makes room for ids in [0, n).
  void resize(size_t n) { pos_.assign(n, -1); heap_.clear(); key_.assign(n, 0); }
  bool empty() const { return heap_.empty(); }
  size_t size() const { return heap_.size(); }
  bool contains(int id) const { return pos_[id] >= 0; }
  int top() const { return heap_.front(); }
  double top_key() const { return key_[heap_.front()]; }

  // Inserts id or changes its key.
  void set(int id, double key) {
    key_[id] = key;
    if (pos_[id] < 0) {
      pos_[id] = static_cast<int>(heap_.size());
      heap_.push_back(id);
      up(pos_[id]);
    } else {
      up(pos_[id]);
      down(pos_[id]);
    }
  }

  // Removes id if present.
  void remove(int id) {
    int p = pos_[id];
    if (p < 0) return;
    int last = heap_.back();
    heap_.pop_back();
    pos_[id] = -1;
    if (last != id) {
      heap_[p] = last;
      pos_[last] = p;
      up(p);
      down(pos_[last]);
    }
  }

private:
  bool less(int a, int b) const { return key_[a] < key_[b] || (key_[a] == key_[b] && a < b); }
  void swap_at(int i, int j) {
    std::swap(heap_[i], heap_[j]);
    pos_[heap_[i]] = i;
    pos_[heap_[j]] = j;
  }
  void up(int i) {
    while (i > 0) {
      int p = (i - 1) / 2;
      if (!less(heap_[i], heap_[p])) break;
      swap_at(i, p);
      i = p;
    }
  }
  void down(int i) {
    const int n = static_cast<int>(heap_.size());
    for (;;) {
      int l = 2 * i + 1, r = l + 1, m = i;
      if (l < n && less(heap_[l], heap_[m])) m = l;
      if (r < n && less(heap_[r], heap_[m])) m = r;
      if (m == i) break;
      swap_at(i, m);
      i = m;
    }
  }
  std::vector<int> heap_;
  std::vector<int> pos_;
  std::vector<double> key_;
};

} // namespace otvec::detail
