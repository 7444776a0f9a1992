// OpenCV buffers of a large image on transparent huge pages. A 12-megapixel page's front end
// touches about half a gigabyte of float and label maps once each; in 4 KB pages that is some
// 120,000 page faults, costly on a virtualized kernel; in 2 MB pages a few hundred. Small buffers stay with OpenCV's own allocator.
#include "image_allocator.h"
#include "memory/huge_pages.h"

#include <opencv2/core.hpp>

#include <cstdlib>
#include <mutex>

namespace otvec {
namespace {

constexpr size_t kLarge = size_t{4} << 20;  // buffers from this size go on huge pages

class HugePageAllocator final : public cv::MatAllocator {
public:
  cv::UMatData* allocate(int dims, const int* sizes, int type, void* data0, size_t* step, cv::AccessFlag flags,
                         cv::UMatUsageFlags usage) const override {
    size_t total = CV_ELEM_SIZE(type);
    for (int i = dims - 1; i >= 0; --i) {
      if (step) {
        if (data0 && step[i] != cv::Mat::AUTO_STEP) total = step[i];
        else step[i] = total;
      }
      total *= sizes[i];
    }
    if (data0 || total < kLarge) return std_->allocate(dims, sizes, type, data0, step, flags, usage);
    const size_t rounded = (total + kHugePage - 1) / kHugePage * kHugePage;
    void* data = std::aligned_alloc(kHugePage, rounded);
    if (!data) return std_->allocate(dims, sizes, type, data0, step, flags, usage);
    advise_huge_pages(data, rounded);  // advice only: without huge pages it still works
    cv::UMatData* u = new cv::UMatData(this);
    u->data = u->origdata = static_cast<uchar*>(data);
    u->size = total;
    return u;
  }
  bool allocate(cv::UMatData* u, cv::AccessFlag, cv::UMatUsageFlags) const override { return u != nullptr; }
  void deallocate(cv::UMatData* u) const override {
    if (!u) return;
    std::free(u->origdata);
    u->origdata = nullptr;
    delete u;
  }

private:
  cv::MatAllocator* std_ = cv::Mat::getStdAllocator();
};

} // namespace

void use_huge_pages_for_images() {
  static std::once_flag once;
  std::call_once(once, [] {
    static HugePageAllocator allocator;
    cv::Mat::setDefaultAllocator(&allocator);
  });
}

} // namespace otvec
