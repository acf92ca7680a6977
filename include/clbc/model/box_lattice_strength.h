// The uniaxial strength of the built-in box's lattice, derived rather than
// measured (doc/theory.md §10). The box is deal.II's split of each hexahedron
// into 5 tetrahedra with alternating orientation: its face diagonals all join
// the nodes of one parity, so every node is a centre of inversion of the
// lattice and a homogeneous deformation is an equilibrium (Cauchy-Born is
// exact away from the boundary). The stress-strain curve of the box is then
// that of one 2 x 2 x 2 block of hexahedra (40 cells) deformed affinely, with
// the stress across the load axis relaxed to zero. Free of deal.II.
#ifndef clbc_model_box_lattice_strength_h
#define clbc_model_box_lattice_strength_h

#include <clbc/model/potential.h>

#include <array>
#include <vector>

namespace clbc::model
{
  /// The peak of a uniaxial stress-strain curve.
  struct UniaxialPeak
  {
    double stress = 0.; ///< nominal stress at the peak (Pa)
    double strain = 0.; ///< axial strain at the peak
  };

  /// deal.II's built-in box as a lattice: n[0] x n[1] x n[2] hexahedra with
  /// edges `hex` (m), nodes in lexicographic order (x fastest), each
  /// hexahedron split into five tetrahedra as
  /// GridGenerator::subdivided_hyper_rectangle_with_simplices splits it.
  struct BoxLatticeMesh
  {
    std::vector<double> X;     ///< 3 per node
    std::vector<int>    cells; ///< 4 per cell

    BoxLatticeMesh(const std::array<int, 3>    &n,
                   const std::array<double, 3> &hex);
  };

  /// A homogeneous state of uniaxial stress.
  struct UniaxialState
  {
    double                stress = 0.; ///< nominal axial stress (Pa)
    std::array<double, 9> strain{};    ///< F - 1, symmetric (row-major)
  };

  /// The box lattice (hexahedra with edges `hex`, m; only their ratios
  /// matter) deformed homogeneously to the axial strain `axial_strain`
  /// along the unit vector `direction`, the other five stress components
  /// relaxed to zero (to 1e-9 of E times the strain), every cell calibrated
  /// from E, nu and its volume.
  UniaxialState
  box_lattice_uniaxial_state(const NonlinearSW           &law,
                             double                       young_modulus,
                             double                       poisson_ratio,
                             const std::array<double, 3> &hex,
                             const std::array<double, 3> &direction,
                             double                       axial_strain);

  /// The box lattice of hexahedra with edges `hex` (m; only their ratios
  /// matter), every cell calibrated from E, nu and its volume, under uniaxial
  /// stress along the unit vector `direction` (the other five stress
  /// components zero): the peak of its homogeneous stress-strain curve, to
  /// 1e-9 relative. Throws std::runtime_error if the curve has no peak below
  /// the bonds' cut-off.
  UniaxialPeak
  box_lattice_uniaxial_peak(const NonlinearSW           &law,
                            double                       young_modulus,
                            double                       poisson_ratio,
                            const std::array<double, 3> &hex,
                            const std::array<double, 3> &direction);

  /// The box lattice's strength: the least uniaxial peak stress over the
  /// three axes of its hexahedra (Pa), the directions a bar of the box is
  /// pulled in.
  double
  box_lattice_tensile_strength(const NonlinearSW           &law,
                               double                       young_modulus,
                               double                       poisson_ratio,
                               const std::array<double, 3> &hex);

  /// box_lattice_tensile_strength() over E m(r0) (fracture_law.h): the
  /// box's own strength factor kappa, about 1.61 for cubes at nu = 0.2
  /// against the relaxed unstructured lattice's 1.261.
  double
  box_lattice_strength_factor(const NonlinearShape        &shape,
                              double                       young_modulus,
                              double                       poisson_ratio,
                              const std::array<double, 3> &hex);

  /// The cut-off r0 whose box_lattice_tensile_strength() is f_t, to 1e-10
  /// relative (cutoff_for_strength() with the box's kappa, which hardly
  /// depends on r0, iterated to a fixed point). Throws as
  /// cutoff_for_strength() does.
  double
  box_lattice_cutoff_for_strength(NonlinearShape               shape,
                                  double                       young_modulus,
                                  double                       poisson_ratio,
                                  const std::array<double, 3> &hex,
                                  double                       f_t);
} // namespace clbc::model

#endif
