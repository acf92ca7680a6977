// A minimal SIMD vocabulary for the force loop: GCC vector extensions (the
// arithmetic is written once, for any width) plus the two things they lack,
// unaligned loads and gathers. The width is a build-time choice: 8 doubles
// with AVX-512, else 4 (AVX2, or the compiler's emulation on older targets);
// -DCLBC_SIMD_WIDTH=4 forces 4 on an AVX-512 machine (to compare the two).
#ifndef clbc_model_simd_h
#define clbc_model_simd_h

#include <cmath>
#include <cstring>

#if defined(__AVX2__) || defined(__AVX512F__)
#  include <immintrin.h>
#endif

namespace clbc::model::simd
{
#if defined(CLBC_SIMD_WIDTH)
  constexpr int width = CLBC_SIMD_WIDTH;
#elif defined(__AVX512F__)
  constexpr int width = 8;
#else
  constexpr int width = 4;
#endif
  static_assert(width == 4 || width == 8, "CLBC_SIMD_WIDTH must be 4 or 8");

  typedef double vdouble __attribute__((vector_size(width * sizeof(double))));

  inline vdouble
  broadcast(const double a)
  {
    return vdouble{} + a;
  }

  /// width doubles from p (no alignment needed).
  inline vdouble
  load(const double *p)
  {
    vdouble v;
    std::memcpy(&v, p, sizeof(v));
    return v;
  }

  inline void
  store(double *p, const vdouble v)
  {
    std::memcpy(p, &v, sizeof(v));
  }

  /// {base[idx[0]], ..., base[idx[width - 1]]}.
  inline vdouble
  gather(const double *base, const int *idx)
  {
#if defined(__AVX512F__) && !(defined(CLBC_SIMD_WIDTH) && CLBC_SIMD_WIDTH == 4)
    // the masked form: the plain one reads an uninitialised register
    return (vdouble)_mm512_mask_i32gather_pd(
      _mm512_setzero_pd(),
      0xff,
      _mm256_loadu_si256(reinterpret_cast<const __m256i *>(idx)),
      base,
      8);
#elif defined(__AVX2__) && !(defined(CLBC_SIMD_WIDTH) && CLBC_SIMD_WIDTH == 8)
    return (vdouble)_mm256_i32gather_pd(
      base, _mm_loadu_si128(reinterpret_cast<const __m128i *>(idx)), 8);
#else
    vdouble v;
    for (int l = 0; l < width; ++l)
      v[l] = base[idx[l]];
    return v;
#endif
  }

  inline vdouble
  sqrt(const vdouble v)
  {
#if defined(__AVX512F__) && !(defined(CLBC_SIMD_WIDTH) && CLBC_SIMD_WIDTH == 4)
    return (vdouble)_mm512_sqrt_pd((__m512d)v);
#elif defined(__AVX2__) && !(defined(CLBC_SIMD_WIDTH) && CLBC_SIMD_WIDTH == 8)
    return (vdouble)_mm256_sqrt_pd((__m256d)v);
#else
    vdouble r;
    for (int l = 0; l < width; ++l)
      r[l] = std::sqrt(v[l]);
    return r;
#endif
  }

  inline double
  sum(const vdouble v)
  {
    double s = 0.;
    for (int l = 0; l < width; ++l)
      s += v[l];
    return s;
  }
} // namespace clbc::model::simd

#endif
