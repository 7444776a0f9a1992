// Each point's nearest segment: a few segments (a star's edges) against some dozens of points.
// Points go in groups held in registers while every segment passes over them, so that each
// point is loaded and stored once. Built with -ffp-contract=off (CMakeLists.txt): every product
// and sum is rounded on its own in every version, so all give the same bits.
#include "transport/nearest_segment.h"

#include <algorithm>
#include <limits>

#if defined(__x86_64__) && defined(__GNUC__)
#include <immintrin.h>
#define OTVEC_X86_KERNELS 1
#endif

namespace otvec::detail {

namespace {
constexpr double kInf = std::numeric_limits<double>::infinity();

// One point against every segment.
inline void nearest_one(const Segment* segments, int count, double x, double y, double& d, int64_t& s) {
  double best = kInf;
  int64_t at = 0;
  for (int i = 0; i < count; ++i) {
    const Segment& g = segments[i];
    const double qx = x - g.ax, qy = y - g.ay;
    const double u = std::clamp((qx * g.ex + qy * g.ey) * g.inv_len2, 0.0, 1.0);
    const double dx = qx - u * g.ex, dy = qy - u * g.ey;
    const double e = dx * dx + dy * dy;
    if (e < best) { best = e; at = i; }
  }
  d = best;
  s = at;
}
} // namespace

void nearest_segments_scalar(const Segment* segments, int count, const double* xs, const double* ys, int n,
                             double* d, int64_t* s) {
  for (int k = 0; k < n; ++k) nearest_one(segments, count, xs[k], ys[k], d[k], s[k]);
}

#ifdef OTVEC_X86_KERNELS
namespace {

// Four points at a time (AVX2); the last few one at a time.
__attribute__((target("avx2"))) void nearest_avx2(const Segment* segments, int count, const double* xs,
                                                  const double* ys, int n, double* d, int64_t* s) {
  const __m256d zero = _mm256_setzero_pd(), one = _mm256_set1_pd(1.0);
  int k = 0;
  for (; k + 4 <= n; k += 4) {
    const __m256d x = _mm256_loadu_pd(xs + k), y = _mm256_loadu_pd(ys + k);
    __m256d best = _mm256_set1_pd(kInf);
    __m256i at = _mm256_setzero_si256();
    for (int i = 0; i < count; ++i) {
      const Segment& g = segments[i];
      const __m256d ex = _mm256_set1_pd(g.ex), ey = _mm256_set1_pd(g.ey);
      const __m256d qx = _mm256_sub_pd(x, _mm256_set1_pd(g.ax)), qy = _mm256_sub_pd(y, _mm256_set1_pd(g.ay));
      __m256d u = _mm256_mul_pd(_mm256_add_pd(_mm256_mul_pd(qx, ex), _mm256_mul_pd(qy, ey)), _mm256_set1_pd(g.inv_len2));
      u = _mm256_min_pd(_mm256_max_pd(u, zero), one);
      const __m256d dx = _mm256_sub_pd(qx, _mm256_mul_pd(u, ex)), dy = _mm256_sub_pd(qy, _mm256_mul_pd(u, ey));
      const __m256d e = _mm256_add_pd(_mm256_mul_pd(dx, dx), _mm256_mul_pd(dy, dy));
      const __m256d closer = _mm256_cmp_pd(e, best, _CMP_LT_OQ);
      best = _mm256_blendv_pd(best, e, closer);
      at = _mm256_blendv_epi8(at, _mm256_set1_epi64x(i), _mm256_castpd_si256(closer));
    }
    _mm256_storeu_pd(d + k, best);
    _mm256_storeu_si256(reinterpret_cast<__m256i*>(s + k), at);
  }
  for (; k < n; ++k) nearest_one(segments, count, xs[k], ys[k], d[k], s[k]);
}

// Eight points at a time (AVX-512), the last group masked.
__attribute__((target("avx512f"))) void nearest_avx512(const Segment* segments, int count, const double* xs,
                                                       const double* ys, int n, double* d, int64_t* s) {
  const __m512d zero = _mm512_setzero_pd(), one = _mm512_set1_pd(1.0);
  const __mmask8 all = 0xff;
  for (int k = 0; k < n; k += 8) {
    const __mmask8 live = n - k >= 8 ? __mmask8(0xff) : __mmask8((1u << (n - k)) - 1);
    const __m512d x = _mm512_maskz_loadu_pd(live, xs + k), y = _mm512_maskz_loadu_pd(live, ys + k);
    __m512d best = _mm512_set1_pd(kInf);
    __m512i at = _mm512_setzero_si512();
    for (int i = 0; i < count; ++i) {
      const Segment& g = segments[i];
      const __m512d ex = _mm512_set1_pd(g.ex), ey = _mm512_set1_pd(g.ey);
      const __m512d qx = _mm512_sub_pd(x, _mm512_set1_pd(g.ax)), qy = _mm512_sub_pd(y, _mm512_set1_pd(g.ay));
      __m512d u = _mm512_mul_pd(_mm512_add_pd(_mm512_mul_pd(qx, ex), _mm512_mul_pd(qy, ey)), _mm512_set1_pd(g.inv_len2));
      // (maskz_ with every lane on: plain _mm512_min_pd trips GCC 12's -Wmaybe-uninitialized)
      u = _mm512_maskz_min_pd(all, _mm512_maskz_max_pd(all, u, zero), one);
      const __m512d dx = _mm512_sub_pd(qx, _mm512_mul_pd(u, ex)), dy = _mm512_sub_pd(qy, _mm512_mul_pd(u, ey));
      const __m512d e = _mm512_add_pd(_mm512_mul_pd(dx, dx), _mm512_mul_pd(dy, dy));
      const __mmask8 closer = _mm512_cmp_pd_mask(e, best, _CMP_LT_OQ);
      best = _mm512_mask_mov_pd(best, closer, e);
      at = _mm512_mask_mov_epi64(at, closer, _mm512_set1_epi64(i));
    }
    _mm512_mask_storeu_pd(d + k, live, best);
    _mm512_mask_storeu_epi64(s + k, live, at);
  }
}

// Asked once (__builtin_cpu_init first: a static initializer may run before libgcc's own).
NearestSegments best_kernel() {
  __builtin_cpu_init();
  if (__builtin_cpu_supports("avx512f")) return nearest_avx512;
  if (__builtin_cpu_supports("avx2")) return nearest_avx2;
  return nearest_segments_scalar;
}

} // namespace
#endif

void nearest_segments(const Segment* segments, int count, const double* xs, const double* ys, int n, double* d,
                      int64_t* s) {
#ifdef OTVEC_X86_KERNELS
  static const NearestSegments kernel = best_kernel();
  kernel(segments, count, xs, ys, n, d, s);
#else
  nearest_segments_scalar(segments, count, xs, ys, n, d, s);
#endif
}

std::vector<NearestSegmentsVersion> nearest_segments_versions() {
  std::vector<NearestSegmentsVersion> all = {{"scalar", nearest_segments_scalar}};
#ifdef OTVEC_X86_KERNELS
  __builtin_cpu_init();
  if (__builtin_cpu_supports("avx2")) all.push_back({"avx2", nearest_avx2});
  if (__builtin_cpu_supports("avx512f")) all.push_back({"avx512", nearest_avx512});
#endif
  return all;
}

} // namespace otvec::detail
