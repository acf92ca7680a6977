#include <clbc/lattice/stiffness.h>
#include <clbc/model/cell_kernel.h>

#include <deal.II/base/mpi.h>
#include <deal.II/dofs/dof_tools.h>
#include <deal.II/lac/full_matrix.h>
#include <deal.II/lac/trilinos_sparsity_pattern.h>

namespace clbc::lattice
{
  using namespace dealii;

  void
  reinit_matrix(const DofLayout                 &layout,
                const AffineConstraints<double> &constraints,
                Matrix                          &K)
  {
    const MPI_Comm                    comm = layout.communicator();
    TrilinosWrappers::SparsityPattern sp(layout.locally_owned_dofs(),
                                         layout.locally_owned_dofs(),
                                         layout.locally_relevant_dofs(),
                                         comm);
    DoFTools::make_sparsity_pattern(layout.dof_handler(),
                                    sp,
                                    constraints,
                                    false,
                                    Utilities::MPI::this_mpi_process(comm));
    sp.compress();
    K.reinit(sp);
  }

  void
  assemble(const Lattice                   &lattice,
           const Vector                    &u,
           const AffineConstraints<double> &constraints,
           Matrix                          &K,
           Vector                          &rhs)
  {
    std::vector<double> x;
    lattice.positions(u, x);
    K   = 0.;
    rhs = 0.;
    const auto                   &lat  = lattice.arrays();
    const auto                   &dofs = lattice.layout().node_dofs();
    FullMatrix<double>            Kc(12, 12);
    dealii::Vector<double>        rc(12);
    std::vector<global_dof_index> ld(12);
    double                        g[12], H[144];
    std::visit(
      [&](const auto &pots) {
        for (unsigned int c = 0; c < lat.n_cells(); ++c)
          {
            model::evaluate_tet(
              pots[lat.cell_group[c]], lat, c, x.data(), g, H);
            for (unsigned int i = 0; i < 12; ++i)
              {
                rc(i) = -g[i];
                for (unsigned int j = 0; j < 12; ++j)
                  Kc(i, j) = H[12 * i + j];
              }
            for (unsigned int a = 0; a < 4; ++a)
              for (unsigned int k = 0; k < 3; ++k)
                ld[3 * a + k] = dofs[3 * lat.cell_nodes[4 * c + a] + k];
            constraints.distribute_local_to_global(Kc, rc, ld, K, rhs);
          }
      },
      lattice.potentials());
    K.compress(VectorOperation::add);
    rhs.compress(VectorOperation::add);
  }

  std::vector<double>
  rigid_body_modes(const DofLayout &layout)
  {
    const MPI_Comm      comm  = layout.communicator();
    const auto         &owned = layout.locally_owned_dofs();
    const auto         &X     = layout.reference_positions();
    const unsigned int  n     = owned.n_elements();
    const unsigned int  n_nodes = layout.n_nodes();
    std::vector<double> modes(6 * n, 0.);
    // rotate about the mean position for conditioning
    Point<3> centre;
    for (unsigned int i = 0; i < n_nodes; ++i)
      for (unsigned int k = 0; k < 3; ++k)
        centre[k] += X[3 * i + k];
    const double n_global = Utilities::MPI::sum(double(n_nodes), comm);
    for (unsigned int k = 0; k < 3; ++k)
      centre[k] = Utilities::MPI::sum(centre[k], comm) / n_global;
    for (unsigned int i = 0; i < n_nodes; ++i)
      {
        const double x = X[3 * i] - centre[0], y = X[3 * i + 1] - centre[1],
                     z         = X[3 * i + 2] - centre[2];
        const double rot[3][3] = {{0., -z, y}, {z, 0., -x}, {-y, x, 0.}};
        for (unsigned int c = 0; c < 3; ++c)
          {
            const global_dof_index d = layout.node_dofs()[3 * i + c];
            if (!owned.is_element(d))
              continue;
            const unsigned int k = owned.index_within_set(d);
            modes[c * n + k]     = 1.;
            for (unsigned int m = 0; m < 3; ++m)
              modes[(3 + m) * n + k] = rot[m][c];
          }
      }
    return modes;
  }
} // namespace clbc::lattice
