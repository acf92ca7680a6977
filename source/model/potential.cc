#include <clbc/model/potential.h>

#include <cstring>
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
    // The vector operations the batched passes use that differ between
    // register widths (Lanes4: AVX2, Lanes8: AVX-512; +, -, *, / are GCC's
    // vector operators, loads and stores unaligned copies), so that each
    // pass is written once. Masks: m ? a : b is select(m, a, b).
    struct Lanes4
    {
      using V                       = __m256d;
      using M                       = __m256d;
      static constexpr unsigned int n = 4;
      static V
      set1(const double a)
      {
        return _mm256_set1_pd(a);
      }
      static M
      ge(const V a, const V b) // ordered: false for NaN
      {
        return _mm256_cmp_pd(a, b, _CMP_GE_OQ);
      }
      static M
      not_ge(const V a, const V b) // unordered: true for NaN
      {
        return _mm256_cmp_pd(a, b, _CMP_NGE_UQ);
      }
      static V
      select(const M m, const V a, const V b)
      {
        return _mm256_blendv_pd(b, a, m);
      }
      static V
      zero_where(const M m, const V a)
      {
        return _mm256_andnot_pd(m, a);
      }
      static V
      abs(const V a)
      {
        return _mm256_andnot_pd(_mm256_set1_pd(-0.), a);
      }
      static V
      fnmadd(const V a, const V b, const V c) // c - a b, one rounding
      {
        return _mm256_fnmadd_pd(a, b, c);
      }
      static V
      exp(const V x)
      {
        return _ZGVdN4v_exp(x);
      }
    };
#  if defined(__AVX512F__)
    struct Lanes8
    {
      using V                       = __m512d;
      using M                       = __mmask8;
      static constexpr unsigned int n = 8;
      static V
      set1(const double a)
      {
        return _mm512_set1_pd(a);
      }
      static M
      ge(const V a, const V b)
      {
        return _mm512_cmp_pd_mask(a, b, _CMP_GE_OQ);
      }
      static M
      not_ge(const V a, const V b)
      {
        return _mm512_cmp_pd_mask(a, b, _CMP_NGE_UQ);
      }
      static V
      select(const M m, const V a, const V b)
      {
        return _mm512_mask_blend_pd(m, b, a);
      }
      static V
      zero_where(const M m, const V a)
      {
        return _mm512_maskz_mov_pd(static_cast<__mmask8>(~m), a);
      }
      static V
      abs(const V a)
      {
        return _mm512_abs_pd(a);
      }
      static V
      fnmadd(const V a, const V b, const V c)
      {
        return _mm512_fnmadd_pd(a, b, c);
      }
      static V
      exp(const V x)
      {
        return _ZGVeN8v_exp(x);
      }
    };
#  endif

    template <class V>
    V
    load(const double *p)
    {
      V v;
      std::memcpy(&v, p, sizeof(V));
      return v;
    }

    template <class V>
    void
    store(double *p, const V v)
    {
      std::memcpy(p, &v, sizeof(V));
    }

    // x^k for an integer k >= 0, by squaring
    template <class L>
    typename L::V
    ipow(typename L::V x, int k)
    {
      typename L::V r = L::set1(1.);
      for (; k > 0; k >>= 1, x = x * x)
        if (k & 1)
          r = r * x;
      return r;
    }

    // What NonlinearSW::edge_terms_batch needs of the potential.
    struct EdgeConstants
    {
      double r0, ih0, gamma, B, p, q;
      int    p_int, q_int;
    };

    // The terms of edge_terms() for rt[e..] in vectors of L::n lanes, as
    // far as whole vectors go; returns the first edge not done. The cases
    // of edge_terms(): broken (rt >= r0, +inf) gives 0; not a length (rt <
    // 0, NaN) gives NaN; -0 is +0.
    template <class L>
    unsigned int
    edge_terms_lanes(const EdgeConstants &k,
                     const double        *rt,
                     const unsigned int   n,
                     unsigned int         e,
                     double              *dP,
                     double              *G,
                     double              *dG)
    {
      using V         = typename L::V;
      const V r0      = L::set1(k.r0);
      const V one     = L::set1(1.);
      const V ih0     = L::set1(k.ih0);
      const V g       = L::set1(k.gamma);
      const V B       = L::set1(k.B);
      const V p       = L::set1(k.p);
      const V q       = L::set1(k.q);
      const V zero    = L::set1(0.);
      const V nan     = L::set1(std::numeric_limits<double>::quiet_NaN());
      const int  pq_int      = k.p_int - k.q_int;
      const bool same_powers = pq_int == k.q_int;
      for (; e + L::n <= n; e += L::n)
        {
          const V    rt_in   = load<V>(rt + e);
          const auto broken  = L::ge(rt_in, r0);
          const auto invalid = L::not_ge(rt_in, zero);
          const V    r       = L::abs(rt_in);
          // broken: any finite h, the results are masked to 0
          const V h    = L::select(broken, L::set1(-1.), r - r0);
          const V ih   = one / h;
          const V x    = ih - ih0;
          const V ex   = L::exp(x);
          const V Gv   = L::exp(g * x);
          const V irt  = one / r;
          const V rq   = ipow<L>(irt, k.q_int);
          const V rpq  = same_powers ? rq : ipow<L>(irt, pq_int);
          const V Brpq = B * rpq;
          const V ih2  = ih * ih;
          // (q - p B rpq) / rt - (B rpq - 1) / h^2, as in edge_terms()
          const V t1  = L::fnmadd(p, Brpq, q) * irt;
          const V br  = L::fnmadd(Brpq - one, ih2, t1);
          const V dPv = ex * rq * br;
          const V dGv = (zero - g) * ih2 * Gv;
          const auto out = [&](const V v) {
            return L::select(invalid, nan, L::zero_where(broken, v));
          };
          store(dP + e, out(dPv));
          store(G + e, out(Gv));
          store(dG + e, out(dGv));
        }
      return e;
    }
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
    if (p_int > 0)
      {
        const EdgeConstants k{s.r0, ih0, s.gamma, B_, s.p, s.q, p_int, q_int};
#  if defined(__AVX512F__)
        e = edge_terms_lanes<Lanes8>(k, rt, n, e, dP, G, dG); // 8 lanes first
#  endif
        e = edge_terms_lanes<Lanes4>(k, rt, n, e, dP, G, dG);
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
            const __m256d rq  = ipow<Lanes4>(irt, q_int);
            const __m256d rpq = ipow<Lanes4>(irt, pq_int);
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
