// The linear CLBC lattice as a LAMMPS molecular system, for the side-by-side
// benchmark against LAMMPS (run_lammps_comparison.py, doc/performance.md
// section (e)): one harmonic bond per unique edge and 12 harmonic angles per
// cell.
//
// The linear potential (model::LinearSW, paper Eq. 4) of a cell is
//   W = sum_edges a/2 (L/l0 - 1)^2 + sum_angles b/2 (theta - theta0)^2,
// and LAMMPS's bond_style harmonic and angle_style harmonic are
//   E = K (r - r0)^2,  E = K (theta - theta0)^2   (no 1/2; theta0 in degrees),
// so an edge gets K = (sum of its cells' a) / (2 l0^2), r0 = l0, and an angle
// K = b / 2 and its cell's own reference angle. The angle term is harmonic in
// theta itself (not in cos theta: that would be angle_style cosine/squared).
//
// Free of deal.II: works on the model's flat arrays.
#ifndef clbc_benchmarks_peer_lammps_data_h
#define clbc_benchmarks_peer_lammps_data_h

#include <clbc/model/force_loop.h>

#include <ostream>
#include <vector>

namespace clbc::peer
{
  /// A bond_style harmonic bond between local nodes i < j.
  struct HarmonicBond
  {
    int    i, j;
    double K;  ///< energy / length^2 (LAMMPS: E = K (r - r0)^2)
    double r0; ///< length
  };

  /// An angle_style harmonic angle i-j-k at node j.
  struct HarmonicAngle
  {
    int    i, j, k;
    double K;          ///< energy / rad^2 (LAMMPS: E = K (theta - theta0)^2)
    double theta0_deg; ///< degrees, as LAMMPS reads it
  };

  /// One bond per edge record of a lattice calibrated with model::LinearSW
  /// (cell_a, cell_b of the linear potential; one material group), in the
  /// lattice's edge order.
  std::vector<HarmonicBond>
  harmonic_bonds(const model::TetLattice &lat);

  /// 12 angles per cell, cells in order, each cell's in CellTopology order.
  std::vector<HarmonicAngle>
  harmonic_angles(const model::TetLattice &lat);

  /// LAMMPS's energy of the bonds and angles at positions x (3 per node),
  /// evaluated with LAMMPS's formulas (for tests: must equal the linear
  /// potential's strain energy).
  double
  lammps_energy(const std::vector<HarmonicBond>  &bonds,
                const std::vector<HarmonicAngle> &angles,
                const double                     *x);

  /// Writes a LAMMPS data file for atom_style angle, units si: atom i + 1 at
  /// x[3i..3i+2] (m), one bond type per bond and one angle type per angle
  /// (the coefficients of an unstructured mesh are all distinct), the
  /// per-atom masses (kg) in a section "PerAtomMass" for
  ///   fix M all property/atom rmass ghost yes
  ///   read_data FILE fix M NULL PerAtomMass
  /// and, when `v` is not empty, the velocities (m/s). The box is the
  /// positions' bounding box widened by `margin` (m) on every side.
  void
  write_lammps_data(std::ostream                     &out,
                    const std::vector<HarmonicBond>  &bonds,
                    const std::vector<HarmonicAngle> &angles,
                    const std::vector<double>        &x,
                    const std::vector<double>        &mass,
                    const std::vector<double>        &v,
                    double                            margin);
} // namespace clbc::peer

#endif
