// The `fracture energy` law (model/fracture_law.h, PostPeakStretch): the
// stretched law against finite differences of itself and twice
// differentiable at the peak, the angles' radial factor unchanged, the energy a bond takes to break against a quadrature of its force
// and against the closed form 2 c1 G_f / (phi E' l0), the strength's
// inversion.
#include <clbc/model/fracture_law.h>

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>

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
  EXPECT_EQ(stretch_for_fracture_energy(paper, E, nu, 30.).rt_peak, rq);
}

TEST(FractureLaw, StretchedLawMatchesFiniteDifferencesAndIsContinuous)
{
  // s from 0.5 to 20 over the bond lengths
  const NonlinearSW pot = stretched(20.);
  const double      rp  = pot.stretch().rt_peak;
  for (const double l0 : {0.5e-3, 2e-3, 6e-3})
    {
      const double il = 1. / l0;
      const double s  = pot.stretch().scale(il);
      ASSERT_GT(s, 0.);
      const double cut = pot.cutoff(il);
      EXPECT_NEAR(cut, rp + s * (paper_III.r0 - rp), 1e-15);
      // on both sides of the peak, along the post-peak branch, near the
      // cut-off
      for (const double f : {-2., -0.5, 0.3, 1., 5., 30., 60.})
        {
          const double rt = f < 0. ? 1. + (rp - 1.) * (1. + 0.5 * f) :
                                     rp + (cut - rp) * f / 61.;
          const double h  = 1e-7 * (cut - rp);
          const auto   P  = pot.pair(rt, il);
          const auto   G  = pot.radial(rt, il);
          const double dP =
            (pot.pair(rt + h, il).v - pot.pair(rt - h, il).v) / (2. * h);
          const double d2P =
            (pot.pair(rt + h, il).d1 - pot.pair(rt - h, il).d1) / (2. * h);
          const double scale_P = pot.pair(rp).d1;
          EXPECT_NEAR(P.d1, dP, 1e-6 * scale_P) << l0 << " " << rt;
          EXPECT_NEAR(P.d2, d2P, 1e-6 * pot.c1()) << l0 << " " << rt;
          // the angles' radial factor is the paper's, not stretched
          const auto Gp = NonlinearSW(paper_III).radial(rt);
          EXPECT_EQ(G.v, Gp.v);
          EXPECT_EQ(G.d1, Gp.d1);
          EXPECT_EQ(G.d2, Gp.d2);
        }
      // continuous where the stretch starts: value and force
      // (the value's and the force's jump over 2 d less their slope)
      const double d  = 1e-9;
      const auto   P0 = NonlinearSW(paper_III).pair(rp);
      const auto   G0 = NonlinearSW(paper_III).radial(rp);
      EXPECT_NEAR(pot.pair(rp + d, il).v - pot.pair(rp - d, il).v,
                  2. * d * P0.d1,
                  1e-5 * d * P0.d1);
      EXPECT_NEAR(pot.pair(rp + d, il).d1 - pot.pair(rp - d, il).d1,
                  d * P0.d2 * (1. + 1. / s),
                  1e-3 * std::abs(d * P0.d2));
      // the slope (softening already) drops by s there
      EXPECT_NEAR(pot.pair(rp - d, il).d2, P0.d2, 1e-3 * std::abs(P0.d2));
      EXPECT_NEAR(pot.pair(rp + d, il).d2, P0.d2 / s, 1e-3 * std::abs(P0.d2));
      (void)G0;
      // the force is the paper's at rt'
      const NonlinearSW paper(paper_III);
      const double      rt = rp + 0.4 * (cut - rp);
      EXPECT_NEAR(pot.pair(rt, il).d1,
                  paper.pair(rp + 0.4 * (paper_III.r0 - rp)).d1,
                  1e-12 * paper.pair(rp).d1);
      // beyond the cut-off: nothing, and the energy stays
      EXPECT_EQ(pot.pair(cut * 1.01, il).d1, 0.);
      EXPECT_EQ(pot.radial(cut * 1.01, il).v, 0.);
      EXPECT_NEAR(pot.pair(cut * 1.01, il).v, pot.pair(cut, il).v, 1e-18);
    }
}

TEST(FractureLaw, BondBreakEnergyIsTheClosedForm)
{
  // 2 c1 G_f / (phi E' l0) per unit a: the quadrature of the force from rest to
  // the cut-off (an independent route to the same number) and the closed form
  for (const double G_f : {10., 31., 100.})
    {
      const NonlinearSW pot = stretched(G_f);
      for (const double l0 : {0.7e-3, 1.5e-3, 2.5e-3})
        {
          const double il = 1. / l0;
          if (l0 > full_share_bond_length(pot.stretch()))
            continue;
          const double target =
            2. * pot.c1() * G_f / (crack_path_factor * E_bulk * l0);
          EXPECT_NEAR(bond_break_energy(pot, il), target, 1e-10 * target)
            << G_f << " " << l0;
          // Simpson over [1, rt_p] and [rt_p, cut]
          double     W    = 0.;
          const auto simp = [&](double a, double b) {
            const int n = 200000;
            double    h = (b - a) / n, sum = 0.;
            for (int i = 0; i <= n; ++i)
              sum += (i == 0 || i == n ? 1. : (i % 2 ? 4. : 2.)) *
                     pot.pair(a + i * h, il).d1;
            return sum * h / 3.;
          };
          W += simp(1., pot.stretch().rt_peak);
          W += simp(pot.stretch().rt_peak, pot.cutoff(il));
          EXPECT_NEAR(W, target, 1e-6 * target) << G_f << " " << l0;
        }
    }
}

TEST(FractureLaw, PaperModeIsTheLawOfItsOwnFractureEnergy)
{
  // with G_f = phi times the paper law's own plane energy at a bond length l,
  // bonds of that length get s = 1 (the paper's law), longer ones less,
  // shorter ones more
  const double      l = 2.5e-3;
  const double      G = paper_fracture_energy(paper_III, E, nu, l);
  const NonlinearSW pot = stretched(crack_path_factor * G);
  EXPECT_NEAR(pot.stretch().scale(1. / l), 1., 1e-12);
  EXPECT_GT(pot.stretch().scale(1. / (0.5 * l)), 2.);
  EXPECT_NEAR(G,
              E_bulk * l * (-NonlinearSW(paper_III).pair(1.).v) /
                (2. * NonlinearSW(paper_III).c1()),
              1e-12 * G);
  // the largest bond: the unclamped s is 0 there, the law holds s_min
  const double lmax = max_bond_length(pot.stretch());
  const auto  &st   = pot.stretch();
  EXPECT_NEAR(st.s_il / lmax - st.s_0, 0., 1e-12);
  EXPECT_EQ(st.scale(1. / lmax), min_post_peak_stretch);
  EXPECT_GT(lmax, l);
}

TEST(FractureLaw, LongBondsHoldTheFloorAndTheirCellsTakeMore)
{
  // the paper's beam: G_f = 4.10 J/m^2, the law of its own cut-off
  const NonlinearSW pot = stretched(4.10);
  const auto       &st  = pot.stretch();
  const double      l_f = full_share_bond_length(st);
  EXPECT_NEAR(st.s_il / l_f - st.s_0, min_post_peak_stretch, 1e-12);
  EXPECT_LT(l_f, max_bond_length(st));
  // the share of G_f a bond should take, per unit a, and what it takes: its
  // break energy from the law itself (bond_break_energy, the cut-off's
  // P_s); equal up to l_f, more beyond, with s at its floor
  const double K = 2. * pot.c1() * 4.10 / (crack_path_factor * E_bulk);
  for (const double r : {0.5, 0.9, 0.999, 1.001, 1.3, 2.})
    {
      const double l = r * l_f, il = 1. / l;
      EXPECT_EQ(st.scale(il), std::max(st.s_il * il - st.s_0, min_post_peak_stretch));
      if (r < 1.)
        EXPECT_NEAR(bond_break_energy(pot, il) * l, K, 1e-10 * K) << r;
      else
        EXPECT_NEAR(bond_break_energy(pot, il) * l / K, r, 1e-10) << r;
    }
  // a cell's excess: the mean over its 6 bonds of (dP l - K)+ / K
  const double ls[6] = {0.6 * l_f, 0.9 * l_f, l_f, 1.2 * l_f, 1.5 * l_f, 0.8 * l_f};
  double       il[6], direct = 0.;
  for (int b = 0; b < 6; ++b)
    {
      il[b] = 1. / ls[b];
      direct += std::max(0., bond_break_energy(pot, il[b]) * ls[b] - K) / (6. * K);
    }
  EXPECT_NEAR(cell_energy_excess(st, il), direct, 1e-10);
  EXPECT_NEAR(direct, (0.2 + 0.5) / 6., 1e-10);
  const double small[6] = {1. / (0.5 * l_f), 1. / (0.7 * l_f), 1. / l_f,
                           1. / (0.9 * l_f), 1. / (0.8 * l_f), 1. / (0.6 * l_f)};
  EXPECT_EQ(cell_energy_excess(st, small), 0.);
}

TEST(FractureLaw, CutoffForStrengthInvertsTheStrength)
{
  // the relaxed stress-strain runs this factor was measured on
  // (doc/validation/stress_strain.md): 3.047 MPa (Case I) and 4.866 MPa
  // (Case II) at E = 50 GPa
  EXPECT_NEAR(tensile_strength({12., 6., 1.0114, 0.8}, 50e9), 3.047e6, 0.002 * 3.047e6);
  EXPECT_NEAR(tensile_strength({12., 6., 1.0144, 0.8}, 50e9), 4.866e6, 0.002 * 4.866e6);
  for (const double f_t : {1e6, 3.06e6, 5e6, 2e7})
    {
      const double r0 = cutoff_for_strength(paper_III, E, f_t);
      NonlinearShape s = paper_III;
      s.r0             = r0;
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
