#include <clbc/model/fracture_law.h>

#include <algorithm>
#include <cmath>
#include <sstream>
#include <stdexcept>

namespace clbc::model
{
  double
  bond_peak_stretch(const NonlinearShape &shape)
  {
    const NonlinearSW pot(shape);
    // P'' > 0 at rest, < 0 just inside the cut-off: bisection on its sign
    double lo = 1., hi = shape.r0;
    for (int i = 0; i < 200 && hi - lo > 1e-15 * hi; ++i)
      {
        const double mid                  = 0.5 * (lo + hi);
        (pot.pair(mid).d2 > 0. ? lo : hi) = mid;
      }
    return 0.5 * (lo + hi);
  }

  double
  stretch_start(const NonlinearShape &shape)
  {
    const NonlinearSW pot(shape);
    const double      rp = bond_peak_stretch(shape);
    const double      f  = stretch_start_force_fraction * pot.pair(rp).d1;
    // P' falls monotonically from the peak to 0 at r0
    double lo = rp, hi = shape.r0;
    for (int i = 0; i < 200 && hi - lo > 1e-15 * hi; ++i)
      {
        const double mid                 = 0.5 * (lo + hi);
        (pot.pair(mid).d1 > f ? lo : hi) = mid;
      }
    return 0.5 * (lo + hi);
  }

  double
  bond_peak_strain(const NonlinearShape &shape)
  {
    const NonlinearSW pot(shape);
    return pot.pair(bond_peak_stretch(shape)).d1 / pot.c1();
  }

  double
  tensile_strength(const NonlinearShape &shape, const double E)
  {
    return relaxed_strength_factor * E * bond_peak_strain(shape);
  }

  double
  cutoff_for_strength(NonlinearShape shape,
                      const double   E,
                      const double   f_t,
                      const double   strength_factor)
  {
    validate_elastic_constants(E, 0.2);
    auto strength = [&](const double r0) {
      shape.r0 = r0;
      return strength_factor * E * bond_peak_strain(shape);
    };
    const double lo_f = strength(strength_cutoff_min),
                 hi_f = strength(strength_cutoff_max);
    if (!(f_t >= lo_f && f_t <= hi_f))
      {
        std::ostringstream m;
        m << "Material/Tensile strength = " << f_t
          << " Pa is invalid: with Young modulus " << E
          << " Pa the lattice's law gives tensile strengths from " << lo_f
          << " to " << hi_f << " Pa (f_t / E from " << lo_f / E << " to "
          << hi_f / E << ", cut-offs " << strength_cutoff_min << " to "
          << strength_cutoff_max << ")";
        throw std::invalid_argument(m.str());
      }
    // the bond's peak force per unit stiffness grows with r0
    double lo = strength_cutoff_min, hi = strength_cutoff_max;
    for (int i = 0; i < 200 && hi - lo > 1e-13 * hi; ++i)
      {
        const double mid                = 0.5 * (lo + hi);
        (strength(mid) < f_t ? lo : hi) = mid;
      }
    return 0.5 * (lo + hi);
  }

  PostPeakStretch
  stretch_for_fracture_energy(const NonlinearSW &paper_law,
                              const double       E,
                              const double       nu,
                              const double       G_f)
  {
    validate_elastic_constants(E, nu);
    if (!(G_f > 0.) || !std::isfinite(G_f))
      throw std::invalid_argument(
        "Material/Fracture energy = " + std::to_string(G_f) +
        " is invalid: it must be a finite number > 0 (J/m^2)");
    const NonlinearShape &shape = paper_law.shape();
    PostPeakStretch       st;
    st.rt_p             = bond_peak_stretch(shape);
    st.rt_q             = stretch_start(shape);
    const double P1     = paper_law.pair(1.).v;
    const double Pp     = paper_law.pair(st.rt_p).v;
    const double Pq     = paper_law.pair(st.rt_q).v;
    st.pre              = Pp - P1; // > 0: from rest up to the peak
    st.mid              = Pq - Pp; // > 0: from the peak to rt_q
    st.post             = -Pq;     // > 0: from rt_q to the cut-off
    const double E_bulk = 3. * E / (1. - 2. * nu);
    st.share = 2. * paper_law.c1() * G_f / (crack_path_factor * E_bulk);
    st.s_min = min_post_peak_stretch;
    return st;
  }

  double
  max_bond_length(const PostPeakStretch &st)
  {
    return st.share / st.pre;
  }

  double
  tail_share_bond_length(const PostPeakStretch &st)
  {
    return st.share / (st.pre + st.mid + st.s_min * st.post);
  }

  double
  full_share_bond_length(const PostPeakStretch &st)
  {
    return st.share / (st.pre + st.s_min * (st.mid + st.post));
  }

  double
  cell_energy_excess(const PostPeakStretch &st, const double *inv_l0)
  {
    const double l_f    = full_share_bond_length(st);
    double       excess = 0.;
    for (int b = 0; b < 6; ++b)
      excess += std::max(0., 1. / (inv_l0[b] * l_f) - 1.);
    return excess / 6.;
  }

  double
  crack_opening(const double fracture_energy, const double tensile_strength)
  {
    return 2. * fracture_energy / tensile_strength;
  }

  double
  crack_threshold(const NonlinearSW &potential,
                  const double       il,
                  const double       w_o)
  {
    const double rt = potential.stretch().rt_p + w_o * il;
    if (!(rt < potential.cutoff(il)))
      return potential.cutoff();
    return potential.reduced(rt, il);
  }

  double
  bond_break_energy(const NonlinearSW &potential, const double il)
  {
    return potential.pair(potential.cutoff(il), il).v - potential.pair(1.).v;
  }

  double
  paper_fracture_energy(const NonlinearShape &shape,
                        const double          E,
                        const double          nu,
                        const double          l)
  {
    const NonlinearSW pot(shape);
    return 3. * E / (1. - 2. * nu) * l * (-pot.pair(1.).v) / (2. * pot.c1());
  }
} // namespace clbc::model
