// The modified Stillinger-Weber potentials of the CLBC model (paper Eqs. 3, 4).
//
// Both potentials are written in the factorised form the cell kernel uses:
//
//   Phi2(rt)          = a * P(rt)
//   Phi3(rI, rJ, c)   = b * F(c, c0) * G(rI) * G(rJ)
//
// with rt a bond length divided by that bond's reference length and c the
// cosine of the bond angle. a and b are the per-cell calibrated constants
// (calibration.h). For the nonlinear potential the large exponential factors
// exp(1/h0), exp(2g/h0) are folded into a and b, so P and G carry only the
// shifted exponentials exp(1/h - 1/h0) and exp(g/h - g/h0), which stay O(1)
// near the reference state.
//
// This header is free of deal.II on purpose: it is the inner loop of every run.
#ifndef clbc_model_potential_h
#define clbc_model_potential_h

#include <algorithm>
#include <cmath>
#include <limits>
#include <string>

namespace clbc::model
{
  /// Value and first two derivatives of a scalar function of one variable.
  struct Derivs2
  {
    double v  = 0.;
    double d1 = 0.;
    double d2 = 0.;
  };

  /// The paper's shape parameters of the nonlinear potential (Eq. 3).
  struct NonlinearShape
  {
    double p     = 12.;  ///< repulsive exponent, p > q
    double q     = 6.;   ///< attractive exponent, q > 0
    double r0    = 1.05; ///< normalised cut-off, r0 > 1
    double gamma = 0.8;  ///< angle-term decay, gamma > 0
  };

  /// Throws std::invalid_argument naming the constant and the valid range.
  void
  validate(const NonlinearShape &shape);

  /// The post-peak law of the `fracture energy` model (doc/theory.md §10):
  /// past the force peak rt_p the two-body law is the paper's, stretched
  /// along rt in two pieces,
  ///
  ///   rt' = rt_p + (rt - rt_p) / s1              up to rt' = rt_q,
  ///   rt' = rt_q + (rt - rt_b) / s2,  rt_b = rt_p + s1 (rt_q - rt_p),
  ///
  /// rt_q where the paper's force has fallen to 0.8 of its peak. A bond of
  /// reference length l0 then takes pre + s1 mid + s2 post per unit a to
  /// break (pre = P(rt_p) - P(1), mid = P(rt_q) - P(rt_p), post = -P(rt_q)),
  /// and s1, s2 make that its share of G_f, share / l0, so that the energy
  /// per unit crack area does not depend on l0 (fracture_law.h): s1 = 1 and
  /// s2 from the share while s2 >= s_min (the tail alone is stretched: a law
  /// stretched from the peak raises the bulk's strength when s > 1), then
  /// s2 = s_min and s1 from the share (longer bonds soften faster from the
  /// peak itself), then s1 = s2 = s_min: a bond too long to take its share
  /// without snap-back takes more (fracture_law.h: cell_energy_excess). The
  /// force is continuous; its slope is P''(rt') / s1 on the first piece and
  /// P''(rt') / s2 on the second, so the law stays twice differentiable at
  /// the peak (P'' = 0 there) and its slope jumps at rt_b only. The radial
  /// factor G of the angle terms is not stretched: a kink
  /// in G would make the angle forces jump. rt_p = +inf: the paper's law.
  struct PostPeakStretch
  {
    double rt_p  = std::numeric_limits<double>::infinity();
    double rt_q  = std::numeric_limits<double>::infinity();
    double share = 0.; ///< a bond's break energy per unit a, times l0 (m)
    double pre   = 0.; ///< P(rt_p) - P(1)
    double mid   = 0.; ///< P(rt_q) - P(rt_p)
    double post  = 0.; ///< -P(rt_q)
    double s_min = 0.;

    bool
    active() const
    {
      return rt_p < std::numeric_limits<double>::infinity();
    }
    /// s2, the tail's stretch of a bond with 1 / l0 = il; min(1, s2) <= s1
    /// (s1 < 1 only at s2 = s_min), so min(1, s2) is its steepest softening
    double
    scale(const double il) const
    {
      return active() ? std::max((share * il - pre - mid) / post, s_min) : 1.;
    }
    /// s1, the stretch from the peak to rt_q of a bond with 1 / l0 = il
    double
    peak_scale(const double il) const
    {
      return active() ?
               std::clamp((share * il - pre - s_min * post) / mid, s_min, 1.) :
               1.;
    }
  };

  /// Nonlinear modified Stillinger-Weber potential (paper Eq. 3).
  class NonlinearSW
  {
  public:
    static constexpr bool has_radial_factor = true;

    explicit NonlinearSW(const NonlinearShape  &shape,
                         const PostPeakStretch &stretch = {});

    const NonlinearShape &
    shape() const
    {
      return s;
    }
    const PostPeakStretch &
    stretch() const
    {
      return st;
    }

    /// Bonds at or beyond this normalised length carry nothing (the paper's
    /// law; with a post-peak stretch see cutoff(il)).
    double
    cutoff() const
    {
      return s.r0;
    }

    /// The cut-off of a bond with 1 / l0 = il, post-peak stretch included.
    double
    cutoff(const double il) const
    {
      return st.active() ? st.rt_p + st.peak_scale(il) * (st.rt_q - st.rt_p) +
                             st.scale(il) * (s.r0 - st.rt_q) :
                           s.r0;
    }

    /// The stretch the paper's law sees, rt' (see PostPeakStretch), and
    /// drt'/drt in `slope`: rt itself and 1 up to the peak and for the paper's
    /// law; NaN stays NaN, +inf stays +inf.
    double
    reduced(const double rt, const double il, double &slope) const
    {
      if (!(rt > st.rt_p))
        {
          slope = 1.;
          return rt;
        }
      const double s1 = st.peak_scale(il);
      const double rb = st.rt_p + s1 * (st.rt_q - st.rt_p);
      if (!(rt > rb))
        {
          slope = 1. / s1;
          return st.rt_p + (rt - st.rt_p) * slope;
        }
      slope = 1. / st.scale(il);
      return st.rt_q + (rt - rb) * slope;
    }
    /// rt' alone.
    double
    reduced(const double rt, const double il) const
    {
      double slope;
      return reduced(rt, il, slope);
    }
    /// The inverse of reduced(): the stretch rt whose rt' is `rtp` (rt' is
    /// increasing and piecewise linear in rt).
    double
    unreduced(const double rtp, const double il) const
    {
      if (!(rtp > st.rt_p))
        return rtp;
      const double s1 = st.peak_scale(il);
      if (!(rtp > st.rt_q))
        return st.rt_p + (rtp - st.rt_p) * s1;
      return st.rt_p + s1 * (st.rt_q - st.rt_p) +
             (rtp - st.rt_q) * st.scale(il);
    }

    /// The law of a bond with 1 / l0 = il: pair(rt) up to the peak, beyond it
    /// P(rt_p) + s1 (P(rt') - P(rt_p)) up to rt' = rt_q and P(rt_p) + s1 mid
    /// + s2 (P(rt') - P(rt_q)) past it (its force is the paper's at rt').
    Derivs2
    pair(const double rt, const double il) const
    {
      double       slope;
      const double r = reduced(rt, il, slope);
      Derivs2      P = pair(r);
      if (rt > st.rt_p)
        {
          const double s1 = st.peak_scale(il);
          P.v = r > st.rt_q ? P_p + s1 * (P_q - P_p) + (P.v - P_q) / slope :
                              P_p + (P.v - P_p) * s1;
          P.d2 *= slope;
        }
      return P;
    }

    /// The radial factor of a bond with 1 / l0 = il: G(rt), not stretched
    /// (see PostPeakStretch).
    Derivs2
    radial(const double rt, double /*il*/) const
    {
      return radial(rt);
    }

    /// dP/drt of pair(rt, il), its force per unit a (the edge pass's
    /// post-peak bonds).
    double
    pair_force(const double rt, const double il) const
    {
      return pair(reduced(rt, il)).d1;
    }

    /// B = (h0^-2 + q) / (h0^-2 + p), which makes P'(1) = 0.
    double
    B() const
    {
      return B_;
    }

    /// c1 = P''(1) (the paper's c1 = Phi2''(1) / (A exp(1/h0))).
    double
    c1() const
    {
      return c1_;
    }

    /// P(rt) = (B rt^-p - rt^-q) exp(1/(rt-r0) - 1/h0) and derivatives in rt.
    /// Zero at and beyond the cut-off.
    Derivs2
    pair(const double rt) const
    {
      Derivs2 r;
      if (rt >= s.r0)
        return r;
      const double h   = rt - s.r0;
      const double ih  = 1. / h;
      const double e   = std::exp(ih - ih0);
      const double rp  = std::pow(rt, -s.p);
      const double rq  = std::pow(rt, -s.q);
      const double irt = 1. / rt;
      const double f   = B_ * rp - rq;
      const double f1  = (-s.p * B_ * rp + s.q * rq) * irt;
      const double f2 =
        (s.p * (s.p + 1.) * B_ * rp - s.q * (s.q + 1.) * rq) * irt * irt;
      const double ih2 = ih * ih;
      r.v              = f * e;
      r.d1             = e * (f1 - f * ih2);
      r.d2             = e * (f2 - 2. * f1 * ih2 + f * ih2 * (ih2 + 2. * ih));
      return r;
    }

    /// G(rt) = exp(g/(rt-r0) - g/h0) and derivatives; zero beyond the cut-off.
    Derivs2
    radial(const double rt) const
    {
      Derivs2 r;
      if (rt >= s.r0)
        return r;
      const double ih  = 1. / (rt - s.r0);
      const double G   = std::exp(s.gamma * (ih - ih0));
      const double ih2 = ih * ih;
      r.v              = G;
      r.d1             = -s.gamma * ih2 * G;
      r.d2 = G * (s.gamma * s.gamma * ih2 * ih2 + 2. * s.gamma * ih2 * ih);
      return r;
    }

    /// The force loop's closed-form angle pass relies on this F.
    static constexpr bool cosine_squared_angles = true;

    /// F(c) = (c - c0)^2 and derivatives in c.
    static Derivs2
    angular(const double c, const double c0)
    {
      const double d = c - c0;
      return {d * d, 2. * d, 2.};
    }

    /// The force loop's per-edge terms: dP/drt, G and dG/drt in one pass, with
    /// one exponential for both factors' shared 1/h and integer powers when p
    /// and q are integers (the paper's 12 and 6).
    ///
    /// Out of the range of pair(): at and beyond the cut-off (rt >= r0, also
    /// rt = +inf) all three are 0, a broken bond. A collapsed bond (rt = 0 or
    /// so small that rt^-q overflows) is infinitely compressed: dP = -inf
    /// (never 0 or NaN: P is factored as rt^-q (B rt^-(p-q) - 1), so no
    /// inf - inf), G and dG finite. rt < 0 and NaN are not lengths: all three
    /// are NaN, for the caller's finite-value checks. edge_terms_batch()
    /// returns the same in every case.
    void
    edge_terms(const double rt, double &dP, double &G, double &dG) const
    {
      if (rt >= s.r0)
        {
          dP = G = dG = 0.;
          return;
        }
      if (!(rt >= 0.))
        {
          dP = G = dG = std::numeric_limits<double>::quiet_NaN();
          return;
        }
      const double r   = std::fabs(rt); // -0 -> +0: 1/r = +inf
      const double ih  = 1. / (r - s.r0);
      const double x   = ih - ih0;
      const double e   = std::exp(x);
      G                = std::exp(s.gamma * x);
      const double irt = 1. / r;
      double       rq, rpq; // rt^-q, rt^-(p-q)
      if (p_int > 0)
        {
          rq  = int_pow(irt, q_int);
          rpq = int_pow(irt, p_int - q_int);
        }
      else
        {
          rq  = std::pow(r, -s.q);
          rpq = std::pow(r, s.q - s.p);
        }
      // P = rq (B rpq - 1) e, dP = rq e [(q - p B rpq) / rt - (B rpq - 1) /
      // h^2]
      const double Brpq = B_ * rpq;
      const double ih2  = ih * ih;
      dP = e * rq * ((s.q - s.p * Brpq) * irt - (Brpq - 1.) * ih2);
      dG = -s.gamma * ih2 * G;
    }

    /// edge_terms() for n bonds at once (the force loop's edge pass); uses
    /// glibc's vector exp (libmvec) four lanes at a time where AVX2 is there,
    /// the scalar edge_terms() for the rest. Both give the same special values
    /// (see edge_terms()) and agree to round-off elsewhere.
    void
    edge_terms_batch(const double *rt,
                     unsigned int  n,
                     double       *dP,
                     double       *G,
                     double       *dG) const;

    /// P[e] = pair(rt[e], il[e]).v for n bonds (the energy of the force
    /// loop's series steps): the exponential and the integer powers four
    /// lanes at a time as in edge_terms_batch(), pair() itself for bonds past
    /// the post-peak stretch's peak and for rt that is no length (< 0, NaN).
    /// Agrees with pair() to round-off (libmvec's exp is within 4 ulp).
    void
    pair_values_batch(const double *rt,
                      unsigned int  n,
                      const double *il,
                      double       *P) const;

    /// d2F/dtheta2 at the reference angle: 2 sin^2(t0).
    static double
    angular_theta_stiffness(const double c0)
    {
      return 2. * (1. - c0 * c0);
    }

    /// P''(1): the bond's stiffness at rest per unit a.
    double
    pair_stiffness_at_rest() const
    {
      return c1_;
    }

    /// Per-cell a = A exp(1/h0) and b = lambda exp(2g/h0) (paper Eq. 22), for a
    /// cell of N particles and reference volume V. Never forms A or lambda
    /// alone.
    void
    calibrate(double  young_modulus,
              double  poisson_ratio,
              double  volume,
              int     n_particles,
              double &a,
              double &b) const;

  private:
    static double
    int_pow(double x, int n)
    {
      double r = 1.;
      for (; n > 0; n >>= 1, x *= x)
        if (n & 1)
          r *= x;
      return r;
    }

    NonlinearShape  s;
    PostPeakStretch st;
    double          P_p   = 0.; // P(rt_p), P(rt_q) when st is active
    double          P_q   = 0.;
    int             p_int = -1; // p and q when both are integers in [1, 64]
    int             q_int = -1;
    double          h0;
    double          ih0;
    double          B_;
    double          c1_;
  };

  /// Linear modified Stillinger-Weber potential (paper Eq. 4):
  /// Phi2 = a/2 (rt-1)^2 with a = A l0^2, Phi3 = b/2 (theta - t0)^2, no
  /// cut-off.
  class LinearSW
  {
  public:
    static constexpr bool has_radial_factor = false;

    double
    cutoff() const
    {
      return std::numeric_limits<double>::infinity();
    }

    double
    cutoff(double) const
    {
      return cutoff();
    }

    static Derivs2
    pair(const double rt)
    {
      const double d = rt - 1.;
      return {0.5 * d * d, d, 1.};
    }

    static Derivs2
    radial(double)
    {
      return {1., 0., 0.};
    }

    // No post-peak stretch: the same law for every bond length.
    static Derivs2
    pair(const double rt, double)
    {
      return pair(rt);
    }
    static Derivs2
    radial(double, double)
    {
      return {1., 0., 0.};
    }
    static double
    reduced(const double rt, double, double &slope)
    {
      slope = 1.;
      return rt;
    }
    static double
    reduced(const double rt, double)
    {
      return rt;
    }
    static double
    unreduced(const double rtp, double)
    {
      return rtp;
    }

    static constexpr bool cosine_squared_angles = false;

    /// F(c) = 1/2 (acos c - acos c0)^2 and derivatives in c. The 1/sin(theta)
    /// of dtheta/dc is singular for collinear bonds: sin is floored at 1e-8.
    static Derivs2
    angular(const double c, const double c0)
    {
      const double cc = std::fmax(-1., std::fmin(1., c));
      const double s  = std::fmax(std::sqrt(1. - cc * cc), 1e-8);
      const double dt =
        std::acos(cc) - std::acos(std::fmax(-1., std::fmin(1., c0)));
      const double th1 = -1. / s;           // dtheta/dc
      const double th2 = -cc / (s * s * s); // d2theta/dc2
      return {0.5 * dt * dt, dt * th1, th1 * th1 + dt * th2};
    }

    static void
    edge_terms(const double rt, double &dP, double &G, double &dG)
    {
      dP = rt - 1.;
      G  = 1.;
      dG = 0.;
    }

    static void
    edge_terms_batch(const double *rt,
                     unsigned int  n,
                     double       *dP,
                     double       *G,
                     double       *dG)
    {
      for (unsigned int e = 0; e < n; ++e)
        edge_terms(rt[e], dP[e], G[e], dG[e]);
    }

    static void
    pair_values_batch(const double      *rt,
                      const unsigned int n,
                      const double      *il,
                      double            *P)
    {
      for (unsigned int e = 0; e < n; ++e)
        P[e] = pair(rt[e], il[e]).v;
    }

    static double
    angular_theta_stiffness(double)
    {
      return 1.;
    }

    static double
    pair_stiffness_at_rest()
    {
      return 1.;
    }

    /// a = A l0^2 and b = lambda of paper Eq. 26.
    void
    calibrate(double  young_modulus,
              double  poisson_ratio,
              double  volume,
              int     n_particles,
              double &a,
              double &b) const;
  };

  /// Throws std::invalid_argument unless E > 0 and -1 < nu < 1/2.
  void
  validate_elastic_constants(double young_modulus, double poisson_ratio);

} // namespace clbc::model

#endif
