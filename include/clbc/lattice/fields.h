// Per-cell fields for output: energy density, bond stretch, broken and
// over-stretched bonds, damage, material and rank.
#ifndef clbc_lattice_fields_h
#define clbc_lattice_fields_h

#include <clbc/lattice/lattice.h>

#include <deal.II/lac/vector.h>

namespace clbc::lattice
{
  /// Indexed by the triangulation's active cell index (cells of other ranks
  /// hold zeros).
  struct CellFields
  {
    dealii::Vector<float> energy_density;  // (W - W at rest) / V, J/m^3
    dealii::Vector<float> max_stretch;     // largest rt
    dealii::Vector<float> n_broken;        // bonds at or past the cut-off r0
    dealii::Vector<float> n_overstretched; // bonds past their crack threshold
    dealii::Vector<float> damage;          // n_broken / 6
    dealii::Vector<float> material_id;
    dealii::Vector<float> rank;
  };

  /// The fields at current positions x (3 per particle).
  CellFields
  cell_fields(const Lattice &lattice, const std::vector<double> &x);
} // namespace clbc::lattice

#endif
