#include <clbc/model/potential.h>

#include <sstream>
#include <stdexcept>

#if defined(__AVX2__) && defined(CLBC_HAVE_LIBMVEC)
#  include <immintrin.h>
// glibc's vector exp (libmvec), 4 doubles, AVX2 ABI
extern "C" __m256d _ZGVdN4v_exp(__m256d);
#  if defined(__AVX512F__)
// 8 doubles, AVX-512 ABI
extern "C" __m512d _ZGVeN8v_exp(__m512d);
#  endif
#endif

namespace clbc::model
{
  namespace
  {
    [[noreturn]] void
    reject(const std::string &name, const double value, const std::string &why)
    {
      std::ostringstream m;
      m << name << " = " << value << " is invalid: " << why;
      throw std::invalid_argument(m.str());
    }

#if defined(__AVX2__) && defined(CLBC_HAVE_LIBMVEC)
    // x^k for an integer k >= 0, by squaring
    __m256d
    ipow(__m256d x, int k)
    {
      __m256d r = _mm256_set1_pd(1.);
      for (; k > 0; k >>= 1, x = _mm256_mul_pd(x, x))
        if (k & 1)
          r = _mm256_mul_pd(r, x);
      return r;
    }
#  if defined(__AVX512F__)
    __m512d
    ipow(__m512d x, int k)
    {
      __m512d r = _mm512_set1_pd(1.);
      for (; k > 0; k >>= 1, x = _mm512_mul_pd(x, x))
        if (k & 1)
          r = _mm512_mul_pd(r, x);
      return r;
    }
#  endif
#endif
  } // namespace

  void
  validate(const NonlinearShape &s)
  {
    if (!(s.q > 0.) || !std::isfinite(s.q))
      reject("Potential/q",
             s.q,
             "the attractive exponent must be a finite number > 0");
    if (!(s.p > s.q) || !std::isfinite(s.p))
      reject("Potential/p",
             s.p,
             "the repulsive exponent must be finite and larger than q = " +
               std::to_string(s.q));
    if (!(s.r0 > 1.) || !std::isfinite(s.r0))
      reject(
        "Potential/Cut-off",
        s.r0,
        "the normalised cut-off must be finite and > 1 (the reference bond length is 1)");
    if (!(s.gamma > 0.) || !std::isfinite(s.gamma))
      reject("Potential/gamma",
             s.gamma,
             "the angle-term decay must be a finite number > 0");
  }

  void
  validate_elastic_constants(const double E, const double nu)
  {
    if (!(E > 0.) || !std::isfinite(E))
      reject("Material/Young modulus", E, "must be a finite number > 0 (Pa)");
    if (!(nu > -1. && nu < 0.5))
      reject("Material/Poisson ratio",
             nu,
             "an isotropic solid needs -1 < nu < 1/2");
  }

  NonlinearSW::NonlinearSW(const NonlinearShape  &shape,
                           const PostPeakStretch &stretch)
    : s(shape)
    , st(stretch)
  {
    validate(s);
    if (st.active() &&
        !(st.rt_p > 1. && st.rt_q > st.rt_p && st.rt_q < s.r0 &&
          std::isfinite(st.share) && st.pre > 0. && st.mid > 0. &&
          st.post > 0. && std::isfinite(st.pre + st.mid + st.post) &&
          st.s_min > 0. && st.s_min <= 1.))
      throw std::invalid_argument(
        "NonlinearSW: a post-peak stretch needs 1 < rt_p < rt_q < r0, "
        "energies pre, mid, post > 0 and 0 < s_min <= 1");
    h0                = 1. - s.r0;
    ih0               = 1. / h0;
    const double ih02 = ih0 * ih0;
    B_                = (ih02 + s.q) / (ih02 + s.p);
    const double ih03 = ih02 * ih0;
    if (s.p == std::floor(s.p) && s.q == std::floor(s.q) && s.p <= 64.)
      {
        p_int = static_cast<int>(s.p);
        q_int = static_cast<int>(s.q);
      }
    c1_ = B_ * (s.p * s.p + s.p + s.p * ih02 + 2. * ih03) -
          (s.q * s.q + s.q + s.q * ih02 + 2. * ih03);
    if (st.active())
      {
        P_p = pair(st.rt_p).v;
        P_q = pair(st.rt_q).v;
      }
  }

  void
  NonlinearSW::edge_terms_batch(const double      *rt,
                                const unsigned int n,
                                double            *dP,
                                double            *G,
                                double            *dG) const
  {
    unsigned int e = 0;
#if defined(__AVX2__) && defined(CLBC_HAVE_LIBMVEC)
    const __m256d r0 = _mm256_set1_pd(s.r0), one = _mm256_set1_pd(1.),
                  vih0 = _mm256_set1_pd(ih0);
    const __m256d g = _mm256_set1_pd(s.gamma), B = _mm256_set1_pd(B_),
                  p = _mm256_set1_pd(s.p), q = _mm256_set1_pd(s.q),
                  minus_one = _mm256_set1_pd(-1.), zero = _mm256_setzero_pd(),
                  sign = _mm256_set1_pd(-0.),
                  nan =
                    _mm256_set1_pd(std::numeric_limits<double>::quiet_NaN());
    const int  pq_int      = p_int - q_int;
    const bool same_powers = pq_int == q_int;
#  if defined(__AVX512F__)
    // 8 lanes first, the same terms and special values as the 4-lane loop
    if (p_int > 0)
      {
        const __m512d r0v = _mm512_set1_pd(s.r0), onev = _mm512_set1_pd(1.),
                      ih0v = _mm512_set1_pd(ih0), gv = _mm512_set1_pd(s.gamma),
                      Bv = _mm512_set1_pd(B_), pv = _mm512_set1_pd(s.p),
                      qv = _mm512_set1_pd(s.q), zerov = _mm512_setzero_pd(),
                      nanv = _mm512_set1_pd(
                        std::numeric_limits<double>::quiet_NaN());
        for (; e + 8 <= n; e += 8)
          {
            const __m512d  rt_in  = _mm512_loadu_pd(rt + e);
            const __mmask8 broken = _mm512_cmp_pd_mask(rt_in, r0v, _CMP_GE_OQ);
            const __mmask8 invalid =
              _mm512_cmp_pd_mask(rt_in, zerov, _CMP_NGE_UQ);
            const __m512d r    = _mm512_abs_pd(rt_in);
            const __m512d h    = _mm512_mask_blend_pd(broken,
                                                   _mm512_sub_pd(r, r0v),
                                                   _mm512_set1_pd(-1.));
            const __m512d ih   = _mm512_div_pd(onev, h);
            const __m512d x    = _mm512_sub_pd(ih, ih0v);
            const __m512d ex   = _ZGVeN8v_exp(x);
            const __m512d Gv   = _ZGVeN8v_exp(_mm512_mul_pd(gv, x));
            const __m512d irt  = _mm512_div_pd(onev, r);
            const __m512d rq   = ipow(irt, q_int);
            const __m512d rpq  = same_powers ? rq : ipow(irt, pq_int);
            const __m512d Brpq = _mm512_mul_pd(Bv, rpq);
            const __m512d ih2  = _mm512_mul_pd(ih, ih);
            const __m512d t1 =
              _mm512_mul_pd(_mm512_fnmadd_pd(pv, Brpq, qv), irt);
            const __m512d br =
              _mm512_fnmadd_pd(_mm512_sub_pd(Brpq, onev), ih2, t1);
            const __m512d dPv = _mm512_mul_pd(_mm512_mul_pd(ex, rq), br);
            const __m512d dGv =
              _mm512_mul_pd(_mm512_mul_pd(_mm512_sub_pd(zerov, gv), ih2), Gv);
            // broken: 0; not a length: NaN
            const auto out = [&](const __m512d v) {
              return _mm512_mask_blend_pd(invalid,
                                          _mm512_maskz_mov_pd(~broken, v),
                                          nanv);
            };
            _mm512_storeu_pd(dP + e, out(dPv));
            _mm512_storeu_pd(G + e, out(Gv));
            _mm512_storeu_pd(dG + e, out(dGv));
          }
      }
#  endif
    if (p_int > 0)
      for (; e + 4 <= n; e += 4)
        {
          const __m256d rt_in = _mm256_loadu_pd(rt + e);
          // the cases of edge_terms(): broken (rt >= r0, +inf) gives 0; not a
          // length (rt < 0, NaN) gives NaN; -0 is +0
          const __m256d broken  = _mm256_cmp_pd(rt_in, r0, _CMP_GE_OQ);
          const __m256d invalid = _mm256_cmp_pd(rt_in, zero, _CMP_NGE_UQ);
          const __m256d r       = _mm256_andnot_pd(sign, rt_in);
          // broken: any finite h, the results are masked to 0
          const __m256d h =
            _mm256_blendv_pd(_mm256_sub_pd(r, r0), minus_one, broken);
          const __m256d ih   = _mm256_div_pd(one, h);
          const __m256d x    = _mm256_sub_pd(ih, vih0);
          const __m256d ex   = _ZGVdN4v_exp(x);
          const __m256d Gv   = _ZGVdN4v_exp(_mm256_mul_pd(g, x));
          const __m256d irt  = _mm256_div_pd(one, r);
          const __m256d rq   = ipow(irt, q_int);
          const __m256d rpq  = same_powers ? rq : ipow(irt, pq_int);
          const __m256d Brpq = _mm256_mul_pd(B, rpq);
          const __m256d ih2  = _mm256_mul_pd(ih, ih);
          // (q - p B rpq) / rt - (B rpq - 1) / h^2, as in edge_terms()
          const __m256d t1 = _mm256_mul_pd(_mm256_fnmadd_pd(p, Brpq, q), irt);
          const __m256d br =
            _mm256_fnmadd_pd(_mm256_sub_pd(Brpq, one), ih2, t1);
          const __m256d dPv = _mm256_mul_pd(_mm256_mul_pd(ex, rq), br);
          const __m256d dGv = _mm256_mul_pd(
            _mm256_mul_pd(_mm256_sub_pd(_mm256_setzero_pd(), g), ih2), Gv);
          _mm256_storeu_pd(dP + e,
                           _mm256_blendv_pd(_mm256_andnot_pd(broken, dPv),
                                            nan,
                                            invalid));
          _mm256_storeu_pd(G + e,
                           _mm256_blendv_pd(_mm256_andnot_pd(broken, Gv),
                                            nan,
                                            invalid));
          _mm256_storeu_pd(dG + e,
                           _mm256_blendv_pd(_mm256_andnot_pd(broken, dGv),
                                            nan,
                                            invalid));
        }
#endif
    for (; e < n; ++e)
      edge_terms(rt[e], dP[e], G[e], dG[e]);
  }

  void
  NonlinearSW::pair_values_batch(const double      *rt,
                                 const unsigned int n,
                                 const double      *il,
                                 double            *P) const
  {
    unsigned int e = 0;
#if defined(__AVX2__) && defined(CLBC_HAVE_LIBMVEC)
    if (p_int > 0)
      {
        const __m256d r0 = _mm256_set1_pd(s.r0), one = _mm256_set1_pd(1.),
                      vih0 = _mm256_set1_pd(ih0), B = _mm256_set1_pd(B_),
                      zero      = _mm256_setzero_pd(),
                      minus_one = _mm256_set1_pd(-1.),
                      peak      = _mm256_set1_pd(st.rt_p);
        const int pq_int        = p_int - q_int;
        for (; e + 4 <= n; e += 4)
          {
            const __m256d r = _mm256_loadu_pd(rt + e);
            // lanes pair() takes itself: no length, or past the peak
            const __m256d own =
              _mm256_or_pd(_mm256_cmp_pd(r, zero, _CMP_NGT_UQ),
                           _mm256_cmp_pd(r, peak, _CMP_GT_OQ));
            const __m256d broken = _mm256_cmp_pd(r, r0, _CMP_GE_OQ);
            const __m256d h =
              _mm256_blendv_pd(_mm256_sub_pd(r, r0), minus_one, broken);
            const __m256d ex =
              _ZGVdN4v_exp(_mm256_sub_pd(_mm256_div_pd(one, h), vih0));
            const __m256d irt = _mm256_div_pd(one, r);
            const __m256d rq  = ipow(irt, q_int);
            const __m256d rpq = ipow(irt, pq_int);
            // P = rt^-q (B rt^-(p-q) - 1) exp(1/h - 1/h0), as in edge_terms()
            const __m256d Pv = _mm256_mul_pd(_mm256_mul_pd(ex, rq),
                                             _mm256_fmsub_pd(B, rpq, one));
            _mm256_storeu_pd(P + e, _mm256_andnot_pd(broken, Pv));
            if (_mm256_movemask_pd(own) != 0)
              for (unsigned int k = e; k < e + 4; ++k)
                if (!(rt[k] > 0.) || rt[k] > st.rt_p)
                  P[k] = pair(rt[k], il[k]).v;
          }
      }
#endif
    for (; e < n; ++e)
      P[e] = pair(rt[e], il[e]).v;
  }

  void
  NonlinearSW::calibrate(const double E,
                         const double nu,
                         const double V,
                         const int    N,
                         double      &a,
                         double      &b) const
  {
    validate_elastic_constants(E, nu);
    const double n2 = N * (N - 1.);
    const double n3 = n2 * (N - 2.);
    // Eq. 22 with the exponentials folded into a and b.
    a = 2. * V / (n2 * c1_) * 3. * E / (1. - 2. * nu);
    b = 45. * E * (1. - 4. * nu) * V / (16. * (1. + nu) * (1. - 2. * nu) * n3);
  }

  void
  LinearSW::calibrate(const double E,
                      const double nu,
                      const double V,
                      const int    N,
                      double      &a,
                      double      &b) const
  {
    validate_elastic_constants(E, nu);
    const double n2 = N * (N - 1.);
    const double n3 = n2 * (N - 2.);
    a               = 6. * V * E / (n2 * (1. - 2. * nu));
    b = 9. * E * (1. - 4. * nu) * V / (2. * (1. + nu) * (1. - 2. * nu) * n3);
  }
} // namespace clbc::model
