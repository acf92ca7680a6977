#include <clbc/model/potential.h>

#include <sstream>
#include <stdexcept>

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
  } // namespace

  void
  validate(const NonlinearShape &s)
  {
    if (!(s.q > 0.) || !std::isfinite(s.q))
      reject("Potential/q", s.q, "the attractive exponent must be a finite number > 0");
    if (!(s.p > s.q) || !std::isfinite(s.p))
      reject("Potential/p", s.p, "the repulsive exponent must be finite and larger than q = " + std::to_string(s.q));
    if (!(s.r0 > 1.) || !std::isfinite(s.r0))
      reject("Potential/Cut-off", s.r0, "the normalised cut-off must be finite and > 1 (the reference bond length is 1)");
    if (!(s.gamma > 0.) || !std::isfinite(s.gamma))
      reject("Potential/gamma", s.gamma, "the angle-term decay must be a finite number > 0");
  }

  void
  validate_elastic_constants(const double E, const double nu)
  {
    if (!(E > 0.) || !std::isfinite(E))
      reject("Material/Young modulus", E, "must be a finite number > 0 (Pa)");
    if (!(nu > -1. && nu < 0.5))
      reject("Material/Poisson ratio", nu, "an isotropic solid needs -1 < nu < 1/2");
  }

  NonlinearSW::NonlinearSW(const NonlinearShape &shape)
    : s(shape)
  {
    validate(s);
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
    c1_               = B_ * (s.p * s.p + s.p + s.p * ih02 + 2. * ih03) -
          (s.q * s.q + s.q + s.q * ih02 + 2. * ih03);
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
    a = 6. * V * E / (n2 * (1. - 2. * nu));
    b = 9. * E * (1. - 4. * nu) * V / (2. * (1. + nu) * (1. - 2. * nu) * n3);
  }
} // namespace clbc::model
