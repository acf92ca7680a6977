#include <clbc/model/stable_time_step.h>
#include <clbc/model/stiffness_bounds.h>

#include <cmath>

#if defined(__AVX2__) && defined(CLBC_HAVE_LIBMVEC)
#  include <immintrin.h>
// glibc's vector exp (libmvec), 4 doubles, AVX2 ABI
extern "C" __m256d _ZGVdN4v_exp(__m256d);
#endif

namespace clbc::model
{
  void
  bond_curvatures(const NonlinearSW &potential,
                  const double      *rt,
                  const double      *il,
                  const unsigned int n,
                  double            *dP,
                  double            *d2P,
                  double            *G,
                  double            *dG,
                  double            *d2G)
  {
    const internal::BondCurvatureEvaluator<NonlinearSW> eval(potential);
    const NonlinearShape                               &s = potential.shape();
    unsigned int                                        j = 0;
#if defined(__AVX2__) && defined(CLBC_HAVE_LIBMVEC)
    // BondCurvatureEvaluator<NonlinearSW>::at(), 4 bonds at a time, the same
    // operations in the same order (powers by the same squarings); only
    // exp is libmvec's
    typedef double V __attribute__((vector_size(4 * sizeof(double))));
    const bool     integer_powers = s.p == std::floor(s.p) &&
                                s.q == std::floor(s.q) && s.p <= 64. &&
                                s.q >= 1.;
    if (integer_powers)
      {
        const int p_int = static_cast<int>(s.p), q_int = static_cast<int>(s.q);
        const double B    = potential.B();
        const double ih0  = 1. / (1. - s.r0);
        const auto   ipow = [](V x, int k) {
          V r = {1., 1., 1., 1.};
          for (; k > 0; k >>= 1, x *= x)
            if (k & 1)
              r *= x;
          return r;
        };
        const V one = {1., 1., 1., 1.}, zero = {};
        const V minus_one = -one;
        for (; j + 4 <= n; j += 4)
          {
            V r;
            std::memcpy(&r, rt + j, sizeof(V));
            // broken (rt >= r0, +inf): 0 below; any finite h meanwhile
            const auto broken = r >= s.r0;
            const V    h      = broken ? minus_one : r - s.r0;
            const V    ih     = one / h;
            const V    x      = ih - ih0;
            const V    e      = (V)_ZGVdN4v_exp((__m256d)x);
            const V    Gv     = (V)_ZGVdN4v_exp((__m256d)(s.gamma * x));
            const V    irt    = one / r;
            const V    rp = ipow(irt, p_int), rq = ipow(irt, q_int);
            const V    f  = B * rp - rq;
            const V    f1 = (-s.p * B * rp + s.q * rq) * irt;
            const V    f2 =
              (s.p * (s.p + 1.) * B * rp - s.q * (s.q + 1.) * rq) * irt * irt;
            const V ih2  = ih * ih;
            const V vdP  = e * (f1 - f * ih2);
            const V vd2P = e * (f2 - 2. * f1 * ih2 + f * ih2 * (ih2 + 2. * ih));
            const V vdG  = -s.gamma * ih2 * Gv;
            const V vd2G =
              Gv * (s.gamma * s.gamma * ih2 * ih2 + 2. * s.gamma * ih2 * ih);
            const V out[5] = {broken ? zero : vdP,
                              broken ? zero : vd2P,
                              broken ? zero : Gv,
                              broken ? zero : vdG,
                              broken ? zero : vd2G};
            std::memcpy(dP + j, &out[0], sizeof(V));
            std::memcpy(d2P + j, &out[1], sizeof(V));
            std::memcpy(G + j, &out[2], sizeof(V));
            std::memcpy(dG + j, &out[3], sizeof(V));
            std::memcpy(d2G + j, &out[4], sizeof(V));
          }
        // past the peak of a post-peak law: the scalar evaluator's stretched
        // pair terms (few bonds, in a crack's process zone)
        if (potential.stretch().active())
          {
            const double rp = potential.stretch().rt_p;
            for (unsigned int k = 0; k < j; ++k)
              if (rt[k] > rp)
                {
                  const internal::BondCurvature b = eval(rt[k], il[k]);
                  dP[k]                           = b.dP;
                  d2P[k]                          = b.d2P;
                }
          }
      }
#endif
    for (; j < n; ++j)
      {
        const internal::BondCurvature b = eval(rt[j], il[j]);
        dP[j]                           = b.dP;
        d2P[j]                          = b.d2P;
        G[j]                            = b.G;
        dG[j]                           = b.dG;
        d2G[j]                          = b.d2G;
      }
  }
} // namespace clbc::model
