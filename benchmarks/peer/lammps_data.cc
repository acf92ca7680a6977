#include "lammps_data.h"

#include <clbc/model/cell_topology.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <numeric>
#include <stdexcept>

namespace clbc::peer
{
  namespace
  {
    constexpr double pi = 3.14159265358979323846;

    // LAMMPS's angle at node j of i-j-k in radians (angle_harmonic.cpp: the
    // cosine clamped to [-1, 1], then acos).
    double
    angle(const double *x, const int i, const int j, const int k)
    {
      double d1[3], d2[3], r1 = 0., r2 = 0., dot = 0.;
      for (int c = 0; c < 3; ++c)
        {
          d1[c] = x[3 * i + c] - x[3 * j + c];
          d2[c] = x[3 * k + c] - x[3 * j + c];
          r1 += d1[c] * d1[c];
          r2 += d2[c] * d2[c];
          dot += d1[c] * d2[c];
        }
      const double cs = dot / (std::sqrt(r1) * std::sqrt(r2));
      return std::acos(std::clamp(cs, -1., 1.));
    }

    // Indices 0..n-1 sorted (stably) by key(i): LAMMPS stores a bond with
    // its first atom and an angle with its central atom, and loops over
    // them atom by atom, so types numbered in that order read the
    // coefficient tables in order.
    template <class Key>
    std::vector<unsigned int>
    order_by(const std::size_t n, const Key &key)
    {
      std::vector<unsigned int> p(n);
      std::iota(p.begin(), p.end(), 0u);
      std::stable_sort(p.begin(), p.end(), [&](unsigned int a, unsigned int b) {
        return key(a) < key(b);
      });
      return p;
    }
  } // namespace

  std::vector<HarmonicBond>
  harmonic_bonds(const model::TetLattice &lat)
  {
    if (lat.n_groups() > 1)
      throw std::invalid_argument(
        "harmonic_bonds: one material group only (an interface edge has one "
        "record per group)");
    std::vector<HarmonicBond> bonds(lat.n_edges());
    for (unsigned int e = 0; e < lat.n_edges(); ++e)
      {
        const double il = lat.edge_inv_l0[e];
        // sum a / 2 (L il - 1)^2 = (sum a il^2 / 2) (L - 1/il)^2
        bonds[e] = {lat.edge_nodes[2 * e],
                    lat.edge_nodes[2 * e + 1],
                    0.5 * lat.edge_a[e] * il * il,
                    1. / il};
      }
    return bonds;
  }

  std::vector<HarmonicAngle>
  harmonic_angles(const model::TetLattice &lat)
  {
    const auto &angles = model::CellTopology::tetrahedron().angles();
    std::vector<HarmonicAngle> out;
    out.reserve(12 * lat.n_cells());
    for (unsigned int c = 0; c < lat.n_cells(); ++c)
      for (unsigned int t = 0; t < angles.size(); ++t)
        {
          const auto  &A  = angles[t];
          const int   *n  = &lat.cell_nodes[4 * c];
          const double c0 = std::clamp(lat.cell_c0[12 * c + t], -1., 1.);
          out.push_back({n[A.other[0]],
                         n[A.vertex],
                         n[A.other[1]],
                         0.5 * lat.cell_b[c],
                         std::acos(c0) * 180. / pi});
        }
    return out;
  }

  double
  lammps_energy(const std::vector<HarmonicBond>  &bonds,
                const std::vector<HarmonicAngle> &angles,
                const double                     *x)
  {
    double W = 0.;
    for (const auto &b : bonds)
      {
        double r2 = 0.;
        for (int c = 0; c < 3; ++c)
          r2 += (x[3 * b.j + c] - x[3 * b.i + c]) *
                (x[3 * b.j + c] - x[3 * b.i + c]);
        const double dr = std::sqrt(r2) - b.r0;
        W += b.K * dr * dr;
      }
    for (const auto &a : angles)
      {
        // LAMMPS converts theta0 from degrees on reading
        const double dt = angle(x, a.i, a.j, a.k) - a.theta0_deg / 180. * pi;
        W += a.K * dt * dt;
      }
    return W;
  }

  void
  write_lammps_data(std::ostream                     &out,
                    const std::vector<HarmonicBond>  &bonds,
                    const std::vector<HarmonicAngle> &angles,
                    const std::vector<double>        &x,
                    const std::vector<double>        &mass,
                    const std::vector<double>        &v,
                    const double                      margin)
  {
    const std::size_t n = mass.size();
    if (x.size() != 3 * n || !(v.empty() || v.size() == 3 * n) || n == 0)
      throw std::invalid_argument("write_lammps_data: inconsistent sizes");
    char line[256];
    auto put = [&](const char *fmt, auto... args) {
      std::snprintf(line, sizeof(line), fmt, args...);
      out << line;
    };
    double lo[3], hi[3];
    for (int c = 0; c < 3; ++c)
      {
        lo[c] = hi[c] = x[c];
        for (std::size_t i = 0; i < n; ++i)
          {
            lo[c] = std::min(lo[c], x[3 * i + c]);
            hi[c] = std::max(hi[c], x[3 * i + c]);
          }
      }
    const auto bond_order =
      order_by(bonds.size(), [&](unsigned int b) { return bonds[b].i; });
    const auto angle_order =
      order_by(angles.size(), [&](unsigned int a) { return angles[a].j; });

    out << "CLBC linear lattice (clbc benchmarks/bench_peer), units si\n\n";
    put("%zu atoms\n1 atom types\n", n);
    put("%zu bonds\n%zu bond types\n", bonds.size(), bonds.size());
    put("%zu angles\n%zu angle types\n\n", angles.size(), angles.size());
    const char *axis[3] = {"x", "y", "z"};
    for (int c = 0; c < 3; ++c)
      put("%.17g %.17g %slo %shi\n",
          lo[c] - margin,
          hi[c] + margin,
          axis[c],
          axis[c]);
    // per-type masses are required; the per-atom ones below override them
    out << "\nMasses\n\n1 1\n\nBond Coeffs # harmonic\n\n";
    for (std::size_t t = 0; t < bonds.size(); ++t)
      {
        const auto &b = bonds[bond_order[t]];
        put("%zu %.17g %.17g\n", t + 1, b.K, b.r0);
      }
    out << "\nAngle Coeffs # harmonic\n\n";
    for (std::size_t t = 0; t < angles.size(); ++t)
      {
        const auto &a = angles[angle_order[t]];
        put("%zu %.17g %.17g\n", t + 1, a.K, a.theta0_deg);
      }
    out << "\nAtoms # angle\n\n";
    for (std::size_t i = 0; i < n; ++i)
      put("%zu 1 1 %.17g %.17g %.17g\n",
          i + 1,
          x[3 * i],
          x[3 * i + 1],
          x[3 * i + 2]);
    if (!v.empty())
      {
        out << "\nVelocities\n\n";
        for (std::size_t i = 0; i < n; ++i)
          put("%zu %.17g %.17g %.17g\n",
              i + 1,
              v[3 * i],
              v[3 * i + 1],
              v[3 * i + 2]);
      }
    out << "\nBonds\n\n";
    for (std::size_t t = 0; t < bonds.size(); ++t)
      {
        const auto &b = bonds[bond_order[t]];
        put("%zu %zu %d %d\n", t + 1, t + 1, b.i + 1, b.j + 1);
      }
    out << "\nAngles\n\n";
    for (std::size_t t = 0; t < angles.size(); ++t)
      {
        const auto &a = angles[angle_order[t]];
        put("%zu %zu %d %d %d\n", t + 1, t + 1, a.i + 1, a.j + 1, a.k + 1);
      }
    out << "\nPerAtomMass\n\n";
    for (std::size_t i = 0; i < n; ++i)
      put("%zu %.17g\n", i + 1, mass[i]);
  }
} // namespace clbc::peer
