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
#  define CLBC_SIMD_WIDTH_CHOSEN CLBC_SIMD_WIDTH
#elif defined(__AVX512F__)
#  define CLBC_SIMD_WIDTH_CHOSEN 8
#else
#  define CLBC_SIMD_WIDTH_CHOSEN 4
#endif
  constexpr int width = CLBC_SIMD_WIDTH_CHOSEN;
  static_assert(width == 4 || width == 8, "CLBC_SIMD_WIDTH must be 4 or 8");

  typedef double vdouble __attribute__((vector_size(width * sizeof(double))));

  /// 4 doubles (a node's padded row) at any width.
  typedef double vdouble4 __attribute__((vector_size(4 * sizeof(double))));

  inline vdouble4
  broadcast4(const double a)
  {
    // not vdouble4{} + a: adding +0 is no identity for -0, so the compiler
    // must do it
    return vdouble4{a, a, a, a};
  }

  inline vdouble4
  load4(const double *p)
  {
    vdouble4 v;
    std::memcpy(&v, p, sizeof(v));
    return v;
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

  /// Records of 8 doubles, one per lane, turned into fields (field f of
  /// every lane in out[f]): an 8 x 8 transposition in registers with width 8
  /// (24 shuffles), two 4 x 4 ones with width 4, where lane l's record is
  /// in[2 l] (fields 0-3) and in[2 l + 1] (fields 4-7). transpose_fields()
  /// goes back (with width 8 the same shuffles: a transposition is its own
  /// inverse).
  inline void
  transpose_records(const vdouble (&in)[8], vdouble (&out)[8])
  {
    using V = vdouble;
#if CLBC_SIMD_WIDTH_CHOSEN == 8
    V t[8], u[8];
    for (int l = 0; l < 8; l += 2)
      {
        // elements 0 2 4 6 and 1 3 5 7 of rows l, l + 1, interleaved
        t[l] =
          __builtin_shufflevector(in[l], in[l + 1], 0, 8, 2, 10, 4, 12, 6, 14);
        t[l + 1] =
          __builtin_shufflevector(in[l], in[l + 1], 1, 9, 3, 11, 5, 13, 7, 15);
      }
    for (int h = 0; h < 8; h += 4)
      {
        // elements (0, 4), (2, 6), (1, 5), (3, 7) of rows h .. h + 3
        u[h] =
          __builtin_shufflevector(t[h], t[h + 2], 0, 1, 8, 9, 4, 5, 12, 13);
        u[h + 1] =
          __builtin_shufflevector(t[h], t[h + 2], 2, 3, 10, 11, 6, 7, 14, 15);
        u[h + 2] =
          __builtin_shufflevector(t[h + 1], t[h + 3], 0, 1, 8, 9, 4, 5, 12, 13);
        u[h + 3] = __builtin_shufflevector(
          t[h + 1], t[h + 3], 2, 3, 10, 11, 6, 7, 14, 15);
      }
    constexpr int lo[4] = {0, 2, 1, 3}; // element of u[k]'s low half
    for (int k = 0; k < 4; ++k)
      {
        out[lo[k]] =
          __builtin_shufflevector(u[k], u[k + 4], 0, 1, 2, 3, 8, 9, 10, 11);
        out[lo[k] + 4] =
          __builtin_shufflevector(u[k], u[k + 4], 4, 5, 6, 7, 12, 13, 14, 15);
      }
#else
    // in[2 l + h] <-> out[4 h + l]: the 4 x 4 blocks of either half
    for (int h = 0; h < 2; ++h)
      {
        const V t0 = __builtin_shufflevector(in[h], in[2 + h], 0, 4, 2, 6);
        const V t1 = __builtin_shufflevector(in[h], in[2 + h], 1, 5, 3, 7);
        const V t2 = __builtin_shufflevector(in[4 + h], in[6 + h], 0, 4, 2, 6);
        const V t3 = __builtin_shufflevector(in[4 + h], in[6 + h], 1, 5, 3, 7);
        out[4 * h] = __builtin_shufflevector(t0, t2, 0, 1, 4, 5);
        out[4 * h + 1] = __builtin_shufflevector(t1, t3, 0, 1, 4, 5);
        out[4 * h + 2] = __builtin_shufflevector(t0, t2, 2, 3, 6, 7);
        out[4 * h + 3] = __builtin_shufflevector(t1, t3, 2, 3, 6, 7);
      }
#endif
  }

  /// The inverse of transpose_records() for width 4 maps out[4 h + l] back
  /// to in[2 l + h]; with width 8 it is transpose_records() itself.
  inline void
  transpose_fields(const vdouble (&in)[8], vdouble (&out)[8])
  {
#if CLBC_SIMD_WIDTH_CHOSEN == 8
    transpose_records(in, out);
#else
    using V = vdouble;
    for (int h = 0; h < 2; ++h)
      {
        const V *f  = in + 4 * h;
        const V  t0 = __builtin_shufflevector(f[0], f[1], 0, 4, 2, 6);
        const V  t1 = __builtin_shufflevector(f[0], f[1], 1, 5, 3, 7);
        const V  t2 = __builtin_shufflevector(f[2], f[3], 0, 4, 2, 6);
        const V  t3 = __builtin_shufflevector(f[2], f[3], 1, 5, 3, 7);
        out[h]      = __builtin_shufflevector(t0, t2, 0, 1, 4, 5);
        out[2 + h]  = __builtin_shufflevector(t1, t3, 0, 1, 4, 5);
        out[4 + h]  = __builtin_shufflevector(t0, t2, 2, 3, 6, 7);
        out[6 + h]  = __builtin_shufflevector(t1, t3, 2, 3, 6, 7);
      }
#endif
  }

  /// The 8 fields of `width` records of 8 doubles, the record of lane l at
  /// rec + idx[l]: field f of every lane in out[f]. One load per record (two
  /// with width 4) and a transposition in registers, instead of 8 gathers
  /// (on AMD Zen 4 a gather of 8 doubles costs about as much as 8 loads plus
  /// 3 shuffles).
  inline void
  load_records(const double *rec, const int *idx, vdouble (&out)[8])
  {
    vdouble r[8];
    if constexpr (width == 8)
      for (int l = 0; l < 8; ++l)
        std::memcpy(&r[l], rec + idx[l], sizeof(vdouble));
    else
      for (int l = 0; l < 4; ++l)
        for (int h = 0; h < 2; ++h)
          std::memcpy(&r[2 * l + h], rec + idx[l] + 4 * h, sizeof(vdouble));
    transpose_records(r, out);
  }

  /// Fields 0-3 of `width` records of 8 doubles (the record of lane l at
  /// rec + idx[l]) into out[0..3] and field 7 into out[4]: with width 8, two
  /// records per register (a 256-bit load and a masked 256-bit broadcast, no
  /// shuffle), a 4 x 8 transposition and 3 shuffles for field 7 (11 shuffles,
  /// where load_records() takes 21 for the same 5 fields); otherwise
  /// load_records().
  inline void
  load_record_heads(const double *rec, const int *idx, vdouble (&out)[5])
  {
#if defined(__AVX512F__) && CLBC_SIMD_WIDTH_CHOSEN == 8
    // z[j] = record j's 4 doubles from `field` (low half), record j + 4's
    // (high half)
    const auto pairs = [rec, idx](const int field, vdouble(&z)[4]) {
      for (int j = 0; j < 4; ++j)
        z[j] = (vdouble)_mm512_mask_broadcast_f64x4(
          _mm512_castpd256_pd512(_mm256_loadu_pd(rec + idx[j] + field)),
          0xf0,
          _mm256_loadu_pd(rec + idx[j + 4] + field));
    };
    vdouble z[4];
    pairs(0, z);
    // t0 = (r0f0 r1f0 r0f2 r1f2 | r4f0 r5f0 r4f2 r5f2), t1 the same with
    // f1, f3; t2, t3 for records 2, 3, 6, 7
    const vdouble t0 =
      __builtin_shufflevector(z[0], z[1], 0, 8, 2, 10, 4, 12, 6, 14);
    const vdouble t1 =
      __builtin_shufflevector(z[0], z[1], 1, 9, 3, 11, 5, 13, 7, 15);
    const vdouble t2 =
      __builtin_shufflevector(z[2], z[3], 0, 8, 2, 10, 4, 12, 6, 14);
    const vdouble t3 =
      __builtin_shufflevector(z[2], z[3], 1, 9, 3, 11, 5, 13, 7, 15);
    out[0] = __builtin_shufflevector(t0, t2, 0, 1, 8, 9, 4, 5, 12, 13);
    out[2] = __builtin_shufflevector(t0, t2, 2, 3, 10, 11, 6, 7, 14, 15);
    out[1] = __builtin_shufflevector(t1, t3, 0, 1, 8, 9, 4, 5, 12, 13);
    out[3] = __builtin_shufflevector(t1, t3, 2, 3, 10, 11, 6, 7, 14, 15);
    // field 7 from the upper halves
    vdouble y[4];
    pairs(4, y);
    const vdouble u =
      __builtin_shufflevector(y[0], y[1], 3, 11, 7, 15, 3, 11, 7, 15);
    const vdouble v =
      __builtin_shufflevector(y[2], y[3], 3, 11, 7, 15, 3, 11, 7, 15);
    out[4] = __builtin_shufflevector(u, v, 0, 1, 8, 9, 2, 3, 10, 11);
#else
    vdouble all[8];
    load_records(rec, idx, all);
    for (int f = 0; f < 4; ++f)
      out[f] = all[f];
    out[4] = all[7];
#endif
  }

  /// The inverse: lane l's record, at rec + idx[l], from field f of in[f].
  inline void
  store_records(double *rec, const int *idx, const vdouble (&in)[8])
  {
    vdouble r[8];
    transpose_fields(in, r);
    if constexpr (width == 8)
      for (int l = 0; l < 8; ++l)
        std::memcpy(rec + idx[l], &r[l], sizeof(vdouble));
    else
      for (int l = 0; l < 4; ++l)
        for (int h = 0; h < 2; ++h)
          std::memcpy(rec + idx[l] + 4 * h, &r[2 * l + h], sizeof(vdouble));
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
