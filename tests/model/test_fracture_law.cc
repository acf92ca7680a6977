// The `fracture energy` law (model/fracture_law.h, PostPeakStretch): the
// stretched law of every bond-length regime against finite differences of
// itself, continuous at its kinks and twice differentiable at the peak, the
// angles' radial factor unchanged, the energy a bond takes to break against
// a quadrature of its force and against the closed form 2 c1 G_f / (phi E'
// l0), the strength's inversion.
#include <clbc/model/fracture_law.h>

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <vector>

using namespace clbc::model;

namespace
{
  const NonlinearShape paper_III{12., 6., 1.0144, 0.8};
  constexpr double     E = 31.4e9, nu = 0.2;
  constexpr double     E_bulk = 3. * E / (1. - 2. * nu);

  NonlinearSW
  stretched(const double G_f)
  {
    const NonlinearSW paper(paper_III);
    return NonlinearSW(paper_III,
                       stretch_for_fracture_energy(paper, E, nu, G_f));
  }
} // namespace

TEST(FractureLaw, BondPeakIsTheForceMaximum)
{
  const NonlinearSW pot(paper_III);
  const double      rp = bond_peak_stretch(paper_III);
  EXPECT_GT(rp, 1.);
  EXPECT_LT(rp, paper_III.r0);
  EXPECT_LT(std::abs(pot.pair(rp).d2), 1e-9 * pot.c1());
  for (const double d : {1e-6, 1e-5, 1e-4})
    {
      EXPECT_GT(pot.pair(rp).d1, pot.pair(rp - d).d1);
      EXPECT_GT(pot.pair(rp).d1, pot.pair(rp + d).d1);
    }
  EXPECT_NEAR(bond_peak_strain(paper_III), pot.pair(rp).d1 / pot.c1(), 1e-20);
}

TEST(FractureLaw, StretchStartsAtFourFifthsOfThePeakForce)
{
  const NonlinearSW paper(paper_III);
  const double      rp = bond_peak_stretch(paper_III);
  const double      rq = stretch_start(paper_III);
  EXPECT_GT(rq, rp);
  EXPECT_LT(rq, paper_III.r0);
  EXPECT_NEAR(paper.pair(rq).d1,
              stretch_start_force_fraction * paper.pair(rp).d1,
              1e-10 * paper.pair(rp).d1);
  const PostPeakStretch st = stretch_for_fracture_energy(paper, E, nu, 30.);
  EXPECT_EQ(st.rt_p, rp);
  EXPECT_EQ(st.rt_q, rq);
  // the three pieces of a bond's break energy add up to the paper's -P(1)
  EXPECT_NEAR(st.pre + st.mid + st.post,
              -paper.pair(1.).v,
              1e-14 * -paper.pair(1.).v);
  EXPECT_GT(st.pre, 0.);
  EXPECT_GT(st.mid, 0.);
  EXPECT_GT(st.post, 0.);
}

namespace
{
  /// The law's bond lengths: s2 > 1, s2 < 1 at s1 = 1, s1 < 1 at s2 = s_min,
  /// and past full_share_bond_length (both at s_min).
  std::vector<double>
  lengths_of_every_regime(const PostPeakStretch &st)
  {
    const double l_t = tail_share_bond_length(st);
    const double l_f = full_share_bond_length(st);
    return {0.3 * l_t, 0.8 * l_t, 0.5 * (l_t + l_f), 0.9 * l_f, 1.5 * l_f};
  }

  /// Where the first piece of the stretched law ends: rt_p + s1 (rt_q - rt_p).
  double
  end_of_peak_piece(const PostPeakStretch &st, const double il)
  {
    return st.rt_p + st.peak_scale(il) * (st.rt_q - st.rt_p);
  }
} // namespace

TEST(FractureLaw, EveryBondLengthHasItsRegime)
{
  const NonlinearSW pot = stretched(4.10);
  const auto       &st  = pot.stretch();
  const double      l_t = tail_share_bond_length(st);
  const double      l_f = full_share_bond_length(st);
  EXPECT_LT(l_t, l_f);
  EXPECT_LT(l_f, max_bond_length(st));
  // at l_t the tail reaches its floor with s1 = 1; at l_f s1 reaches it too
  EXPECT_NEAR(st.scale(1. / l_t), min_post_peak_stretch, 1e-12);
  EXPECT_NEAR(st.peak_scale(1. / l_t), 1., 1e-12);
  EXPECT_NEAR(st.peak_scale(1. / l_f), min_post_peak_stretch, 1e-12);
  const auto l = lengths_of_every_regime(st);
  EXPECT_GT(st.scale(1. / l[0]), 1.);
  EXPECT_EQ(st.peak_scale(1. / l[0]), 1.);
  EXPECT_LT(st.scale(1. / l[1]), 1.);
  EXPECT_GT(st.scale(1. / l[1]), min_post_peak_stretch);
  EXPECT_EQ(st.peak_scale(1. / l[1]), 1.);
  for (const double x : {l[2], l[3]})
    {
      EXPECT_EQ(st.scale(1. / x), min_post_peak_stretch);
      EXPECT_LT(st.peak_scale(1. / x), 1.);
      EXPECT_GT(st.peak_scale(1. / x), min_post_peak_stretch);
    }
  EXPECT_EQ(st.peak_scale(1. / l[4]), min_post_peak_stretch);
  // s1, s2 fall with the length and never rise: the shorter bond softens
  // slower
  double s1 = 2., s2 = 1e9;
  for (double x = 0.2 * l_t; x < 2. * l_f; x *= 1.01)
    {
      EXPECT_LE(st.peak_scale(1. / x), s1);
      EXPECT_LE(st.scale(1. / x), s2);
      EXPECT_LE(std::min(1., st.scale(1. / x)), st.peak_scale(1. / x));
      s1 = st.peak_scale(1. / x);
      s2 = st.scale(1. / x);
    }
}

TEST(FractureLaw, StretchedLawMatchesFiniteDifferencesAndIsContinuous)
{
  const NonlinearSW pot = stretched(20.);
  const NonlinearSW paper(paper_III);
  const auto       &st = pot.stretch();
  const double      rp = st.rt_p, rq = st.rt_q;
  const double      force = paper.pair(rp).d1;
  for (const double l0 : lengths_of_every_regime(st))
    {
      const double il = 1. / l0;
      const double s1 = st.peak_scale(il), s2 = st.scale(il);
      const double rb  = end_of_peak_piece(st, il);
      const double cut = pot.cutoff(il);
      EXPECT_NEAR(cut, rb + s2 * (paper_III.r0 - rq), 1e-15);
      // before the peak, on both pieces past it, near the cut-off
      std::vector<double> at{1. + 0.25 * (rp - 1.), 1. + 0.9 * (rp - 1.)};
      for (const double f : {0.1, 0.5, 0.9})
        at.push_back(rp + f * (rb - rp));
      for (const double f : {0.05, 0.5, 0.98})
        at.push_back(rb + f * (cut - rb));
      for (const double rt : at)
        {
          const double h = 1e-4 * std::min(rb - rp, cut - rb);
          const auto   P = pot.pair(rt, il);
          const double dP =
            (pot.pair(rt + h, il).v - pot.pair(rt - h, il).v) / (2. * h);
          const double d2P =
            (pot.pair(rt + h, il).d1 - pot.pair(rt - h, il).d1) / (2. * h);
          EXPECT_NEAR(P.d1, dP, 1e-6 * force) << l0 << " " << rt;
          EXPECT_NEAR(P.d2, d2P, 1e-5 * pot.c1()) << l0 << " " << rt;
          // the angles' radial factor is the paper's, not stretched
          const auto G = pot.radial(rt, il), Gp = paper.radial(rt);
          EXPECT_EQ(G.v, Gp.v);
          EXPECT_EQ(G.d1, Gp.d1);
          EXPECT_EQ(G.d2, Gp.d2);
        }
      // the force is the paper's at rt' on both pieces
      EXPECT_NEAR(pot.pair(rp + 0.4 * (rb - rp), il).d1,
                  paper.pair(rp + 0.4 * (rq - rp)).d1,
                  1e-12 * force);
      EXPECT_NEAR(pot.pair(rb + 0.4 * (cut - rb), il).d1,
                  paper.pair(rq + 0.4 * (paper_III.r0 - rq)).d1,
                  1e-12 * force);
      // continuous at the peak and at rb, value and force; at the peak
      // (P'' = 0) twice differentiable, at rb the slope goes from
      // P''(rt_q) / s1 to P''(rt_q) / s2
      const double d = 1e-10;
      for (const double r : {rp, rb})
        {
          EXPECT_NEAR(pot.pair(r + d, il).v - pot.pair(r - d, il).v,
                      2. * d * pot.pair(r, il).d1,
                      1e-4 * d * force)
            << l0;
          EXPECT_NEAR(pot.pair(r + d, il).d1,
                      pot.pair(r - d, il).d1,
                      1e-6 * force + 4. * d * pot.c1() / s2)
            << l0;
        }
      // (P''(rt_p + e) ~ P''' e: tested where e / s1 is 1e-12)
      EXPECT_NEAR(pot.pair(rp + 1e-12 * s1, il).d2, 0., 1e-6 * pot.c1() / s1);
      EXPECT_NEAR(pot.pair(rb - d, il).d2,
                  paper.pair(rq).d2 / s1,
                  1e-4 * std::abs(paper.pair(rq).d2) / s1);
      EXPECT_NEAR(pot.pair(rb + d, il).d2,
                  paper.pair(rq).d2 / s2,
                  1e-4 * std::abs(paper.pair(rq).d2) / s2);
      // beyond the cut-off: nothing, and the energy stays; the angles let
      // go at the paper's r0
      EXPECT_EQ(pot.pair(cut * 1.01, il).d1, 0.);
      EXPECT_EQ(pot.radial(paper_III.r0 * 1.0001, il).v, 0.);
      EXPECT_NEAR(pot.pair(cut * 1.01, il).v, pot.pair(cut, il).v, 1e-18);
    }
}

TEST(FractureLaw, BondBreakEnergyIsTheClosedForm)
{
  // share / l0 = 2 c1 G_f / (phi E' l0) per unit a, from the quadrature of
  // the force from rest to the cut-off (an independent route to the same
  // number) and from the law's own energy, for bonds of every regime up to
  // l_f; l0 / l_f times that beyond it
  for (const double G_f : {4.10, 31., 100.})
    {
      const NonlinearSW pot = stretched(G_f);
      const auto       &st  = pot.stretch();
      const double      l_f = full_share_bond_length(st);
      for (const double l0 : lengths_of_every_regime(st))
        {
          const double il     = 1. / l0;
          const double target = 2. * pot.c1() * G_f /
                                (crack_path_factor * E_bulk * l0) *
                                std::max(1., l0 / l_f);
          EXPECT_NEAR(bond_break_energy(pot, il), target, 1e-10 * target)
            << G_f << " " << l0;
          // Simpson over [1, rt_p], [rt_p, rb] and [rb, cut]
          const auto simp = [&](double a, double b) {
            const int n = 200000;
            double    h = (b - a) / n, sum = 0.;
            for (int i = 0; i <= n; ++i)
              sum += (i == 0 || i == n ? 1. : (i % 2 ? 4. : 2.)) *
                     pot.pair(a + i * h, il).d1;
            return sum * h / 3.;
          };
          const double rb = end_of_peak_piece(st, il);
          const double W =
            simp(1., st.rt_p) + simp(st.rt_p, rb) + simp(rb, pot.cutoff(il));
          EXPECT_NEAR(W, target, 1e-6 * target) << G_f << " " << l0;
        }
    }
}

TEST(FractureLaw, PaperModeIsTheLawOfItsOwnFractureEnergy)
{
  // with G_f = phi times the paper law's own plane energy at a bond length l,
  // bonds of that length get s1 = s2 = 1 (the paper's law), longer ones
  // less, shorter ones more
  const double      l   = 2.5e-3;
  const double      G   = paper_fracture_energy(paper_III, E, nu, l);
  const NonlinearSW pot = stretched(crack_path_factor * G);
  EXPECT_NEAR(pot.stretch().scale(1. / l), 1., 1e-12);
  EXPECT_EQ(pot.stretch().peak_scale(1. / l), 1.);
  EXPECT_NEAR(pot.cutoff(1. / l), paper_III.r0, 1e-14);
  EXPECT_GT(pot.stretch().scale(1. / (0.5 * l)), 2.);
  EXPECT_NEAR(G,
              E_bulk * l * (-NonlinearSW(paper_III).pair(1.).v) /
                (2. * NonlinearSW(paper_III).c1()),
              1e-12 * G);
  // the largest bond: its share is the energy up to the peak alone
  const auto  &st   = pot.stretch();
  const double lmax = max_bond_length(st);
  EXPECT_NEAR(st.share / lmax, st.pre, 1e-14 * st.pre);
  EXPECT_EQ(st.scale(1. / lmax), min_post_peak_stretch);
  EXPECT_EQ(st.peak_scale(1. / lmax), min_post_peak_stretch);
  EXPECT_GT(lmax, l);
}

TEST(FractureLaw, LongBondsHoldTheFloorAndTheirCellsTakeMore)
{
  // the paper's beam: G_f = 4.10 J/m^2, the law of its own cut-off
  const NonlinearSW pot = stretched(4.10);
  const auto       &st  = pot.stretch();
  const double      l_f = full_share_bond_length(st);
  const double      l_t = tail_share_bond_length(st);
  EXPECT_NEAR(st.share / l_f,
              st.pre + min_post_peak_stretch * (st.mid + st.post),
              1e-12 * st.pre);
  // the peak piece's softening lets bonds about 1.7 times longer take their
  // share than the tail's alone did (the pre-peak energy is 0.27 of the
  // paper's break energy, up to 0.8 of the peak force 0.56)
  EXPECT_GT(l_f / l_t, 1.6);
  EXPECT_LT(l_f / l_t, 1.8);
  // the share of G_f a bond should take, per unit a, and what it takes: its
  // break energy from the law itself (bond_break_energy, the cut-off's
  // P_s); equal up to l_f, more beyond, with s1 = s2 at the floor
  const double K = 2. * pot.c1() * 4.10 / (crack_path_factor * E_bulk);
  EXPECT_NEAR(st.share, K, 1e-14 * K);
  for (const double r : {0.3, 0.5, 0.9, 0.999, 1.001, 1.3, 2.})
    {
      const double l = r * l_f, il = 1. / l;
      if (r < 1.)
        EXPECT_NEAR(bond_break_energy(pot, il) * l, K, 1e-10 * K) << r;
      else
        EXPECT_NEAR(bond_break_energy(pot, il) * l / K, r, 1e-10) << r;
    }
  // a cell's excess: the mean over its 6 bonds of (dP l - K)+ / K
  const double ls[6] = {
    0.6 * l_f, 0.9 * l_f, l_f, 1.2 * l_f, 1.5 * l_f, 0.8 * l_f};
  double il[6], direct = 0.;
  for (int b = 0; b < 6; ++b)
    {
      il[b] = 1. / ls[b];
      direct +=
        std::max(0., bond_break_energy(pot, il[b]) * ls[b] - K) / (6. * K);
    }
  EXPECT_NEAR(cell_energy_excess(st, il), direct, 1e-10);
  EXPECT_NEAR(direct, (0.2 + 0.5) / 6., 1e-10);
  const double small[6] = {1. / (0.5 * l_f),
                           1. / (0.7 * l_f),
                           1. / l_f,
                           1. / (0.9 * l_f),
                           1. / (0.8 * l_f),
                           1. / (0.6 * l_f)};
  EXPECT_EQ(cell_energy_excess(st, small), 0.);
}

TEST(FractureLaw, CutoffForStrengthInvertsTheStrength)
{
  // the relaxed stress-strain runs this factor was measured on
  // (doc/validation/stress_strain.md): 3.047 MPa (Case I) and 4.866 MPa
  // (Case II) at E = 50 GPa
  EXPECT_NEAR(tensile_strength({12., 6., 1.0114, 0.8}, 50e9),
              3.047e6,
              0.002 * 3.047e6);
  EXPECT_NEAR(tensile_strength({12., 6., 1.0144, 0.8}, 50e9),
              4.866e6,
              0.002 * 4.866e6);
  for (const double f_t : {1e6, 3.06e6, 5e6, 2e7})
    {
      const double   r0 = cutoff_for_strength(paper_III, E, f_t);
      NonlinearShape s  = paper_III;
      s.r0              = r0;
      EXPECT_NEAR(tensile_strength(s, E), f_t, 1e-10 * f_t);
    }
  EXPECT_THROW(cutoff_for_strength(paper_III, E, 1.), std::invalid_argument);
  EXPECT_THROW(cutoff_for_strength(paper_III, E, 1e10), std::invalid_argument);
  try
    {
      cutoff_for_strength(paper_III, E, 1e10);
    }
  catch (const std::invalid_argument &e)
    {
      EXPECT_NE(std::string(e.what()).find("Material/Tensile strength"),
                std::string::npos);
    }
  EXPECT_THROW(stretch_for_fracture_energy(NonlinearSW(paper_III), E, nu, 0.),
               std::invalid_argument);
  EXPECT_THROW(stretch_for_fracture_energy(NonlinearSW(paper_III), E, nu, -3.),
               std::invalid_argument);
}

// The crack bookkeeping's threshold in fracture energy mode: every bond,
// whatever its regime, counts as over-stretched from the same post-peak
// opening l0 (rt - rt_p) = 2 G_f / f_t on (the threshold in rt' is the
// law's own reduced() at that rt, checked here from its definition: just
// below the opening rt' is below the threshold, just above it above); and
// a bond whose law ends before that opening counts from its cut-off.
TEST(FractureLaw, CrackThresholdIsOneOpeningOnEveryBond)
{
  const double      G_f = 4.1, f_t = 3.056e6;
  const NonlinearSW pot = stretched(G_f);
  const auto       &st  = pot.stretch();
  const double      w_o = crack_opening(G_f, f_t);
  EXPECT_DOUBLE_EQ(w_o, 2. * 4.1 / 3.056e6);
  for (const double l0 : lengths_of_every_regime(st))
    {
      const double il     = 1. / l0;
      const double thr    = crack_threshold(pot, il, w_o);
      const double rt_cut = pot.cutoff(il);
      if (st.rt_p + w_o * il < rt_cut)
        {
          // the opening at rt' = thr, from the law's own map rt -> rt'
          const double below = pot.reduced(st.rt_p + 0.999 * w_o * il, il);
          const double above = pot.reduced(st.rt_p + 1.001 * w_o * il, il);
          EXPECT_LT(below, thr) << "l0 = " << l0;
          EXPECT_GT(above, thr) << "l0 = " << l0;
          EXPECT_GT(thr, st.rt_p) << "l0 = " << l0;
          EXPECT_LT(thr, paper_III.r0) << "l0 = " << l0;
        }
      else
        EXPECT_EQ(thr, paper_III.r0) << "l0 = " << l0;
    }
  // an opening past every bond's cut-off: each counts from its cut-off
  for (const double l0 : lengths_of_every_regime(st))
    EXPECT_EQ(crack_threshold(pot, 1. / l0, 1.), paper_III.r0);
}

// unreduced() inverts reduced() on every piece of the law (the crack scan's
// bound on the squared length comes from it): rt -> rt' -> rt returns rt to
// round-off, and the paper's law (no stretch) is the identity.
TEST(FractureLaw, UnreducedInvertsReduced)
{
  const NonlinearSW pot = stretched(4.1);
  const auto       &st  = pot.stretch();
  for (const double l0 : lengths_of_every_regime(st))
    {
      const double il = 1. / l0;
      for (const double rt : {0.99,
                              1.,
                              0.5 * (1. + st.rt_p),
                              st.rt_p,
                              st.rt_p + 1e-6,
                              0.5 * (st.rt_p + pot.cutoff(il)),
                              pot.cutoff(il),
                              1.5 * pot.cutoff(il)})
        {
          const double rtp = pot.reduced(rt, il);
          EXPECT_NEAR(pot.unreduced(rtp, il), rt, 1e-13 * rt)
            << "l0 = " << l0 << ", rt = " << rt;
          // increasing: a larger rt' comes from a larger rt
          EXPECT_GT(pot.unreduced(rtp + 1e-9, il), rt) << "l0 = " << l0;
        }
    }
  const NonlinearSW paper(paper_III);
  EXPECT_EQ(paper.unreduced(1.0123, 1e3), 1.0123);
  EXPECT_TRUE(std::isinf(pot.unreduced(
    std::numeric_limits<double>::infinity(), 1. / 2e-3)));
}
