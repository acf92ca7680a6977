// The static solver's linear algebra on the lattice: the exact tangent
// stiffness, its sparsity, and the rigid-body modes for ML's null space.
#ifndef clbc_lattice_stiffness_h
#define clbc_lattice_stiffness_h

#include <clbc/lattice/lattice.h>

#include <deal.II/lac/affine_constraints.h>
#include <deal.II/lac/trilinos_sparse_matrix.h>

#include <vector>

namespace clbc::lattice
{
  using Matrix = dealii::TrilinosWrappers::SparseMatrix;

  /// Initialises K's sparsity for the given constraints.
  void
  reinit_matrix(const DofLayout                         &layout,
                const dealii::AffineConstraints<double> &constraints,
                Matrix                                  &K);

  /// The exact tangent K = d2W/du2 and rhs = -dW/du at u, with the
  /// constraints applied (deal.II's distribute_local_to_global).
  void
  assemble(const Lattice                           &lattice,
           const Vector                            &u_ghosted,
           const dealii::AffineConstraints<double> &constraints,
           Matrix                                  &K,
           Vector                                  &rhs);

  /// The six rigid-body modes at the locally owned DoFs, in the row map's
  /// local order: 6 x n_owned doubles (what ML's null space wants).
  std::vector<double>
  rigid_body_modes(const DofLayout &layout);
} // namespace clbc::lattice

#endif
