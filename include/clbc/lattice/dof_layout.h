// DoFs of the lattice: three displacement components per particle (mesh
// vertex), their distribution over ranks, and the local particle numbering
// the flat arrays use. Built once; the ghost exchange pattern (partitioner)
// too, never per step.
#ifndef clbc_lattice_dof_layout_h
#define clbc_lattice_dof_layout_h

#include <deal.II/base/partitioner.h>
#include <deal.II/distributed/fully_distributed_tria.h>
#include <deal.II/dofs/dof_handler.h>
#include <deal.II/fe/fe_system.h>
#include <deal.II/lac/la_parallel_vector.h>
#include <deal.II/lac/trilinos_vector.h>

#include <memory>
#include <string>
#include <vector>

namespace clbc::lattice
{
  using dealii::types::global_dof_index;
  /// The static solver's vectors (Trilinos: matrices, AMG).
  using Vector = dealii::TrilinosWrappers::MPI::Vector;
  /// The explicit solver's vectors: owned entries first, then the ghosts,
  /// with one partitioner shared by all.
  using DistributedVector = dealii::LinearAlgebra::distributed::Vector<double>;

  /// How the locally owned DoFs, and with them the particles and the cells
  /// of the flat arrays, are ordered.
  enum class NodeOrdering
  {
    space_filling_curve, ///< Morton (Z-order) curve of the positions
    cuthill_mckee,       ///< deal.II's Cuthill-McKee (least bandwidth)
    none                 ///< deal.II's order after distribute_dofs()
  };

  /// The ordering of a Mesh/Node ordering value.
  NodeOrdering
  node_ordering(const std::string &name);

  class DofLayout
  {
  public:
    DofLayout(const dealii::parallel::fullydistributed::Triangulation<3> &tria,
              NodeOrdering ordering);

    const dealii::DoFHandler<3> &
    dof_handler() const
    {
      return dofs;
    }
    const dealii::FESystem<3> &
    finite_element() const
    {
      return fe;
    }
    const dealii::IndexSet &
    locally_owned_dofs() const
    {
      return owned;
    }
    const dealii::IndexSet &
    locally_relevant_dofs() const
    {
      return relevant;
    }
    MPI_Comm
    communicator() const
    {
      return comm;
    }

    /// Trilinos vectors: owned entries, and owned + ghost (relevant).
    Vector
    make_vector() const;
    Vector
    make_ghosted_vector() const;
    /// A distributed vector with the ghost layer of the relevant DoFs.
    DistributedVector
    make_distributed_vector() const;
    const std::shared_ptr<const dealii::Utilities::MPI::Partitioner> &
    partitioner() const
    {
      return partition;
    }

    /// Particles: the vertices of the locally owned cells, numbered
    /// 0..n_nodes()-1 in DoF order (the NodeOrdering's for owned ones).
    unsigned int
    n_nodes() const
    {
      return node_dofs_.size() / 3;
    }
    /// 3 global DoFs per particle.
    const std::vector<global_dof_index> &
    node_dofs() const
    {
      return node_dofs_;
    }
    /// The particle whose x-DoF is `dof` (a locally relevant DoF).
    int
    node_of_dof(global_dof_index dof) const;
    /// Reference positions, 3 per particle.
    const std::vector<double> &
    reference_positions() const
    {
      return X;
    }
    /// Per particle DoF (3 per particle): its index in a distributed vector's
    /// local storage (owned first, then ghosts).
    const std::vector<unsigned int> &
    node_local_index() const
    {
      return node_local;
    }
    /// Per particle DoF: its local id in a ghosted Trilinos vector, and in an
    /// owned one (-1 when owned by another rank).
    const std::vector<int> &
    node_trilinos_ghosted_lid() const
    {
      return node_ghost_lid;
    }
    const std::vector<int> &
    node_trilinos_owned_lid() const
    {
      return node_owned_lid;
    }

  private:
    MPI_Comm                                                   comm;
    dealii::FESystem<3>                                        fe;
    dealii::DoFHandler<3>                                      dofs;
    dealii::IndexSet                                           owned, relevant;
    std::shared_ptr<const dealii::Utilities::MPI::Partitioner> partition;
    std::vector<global_dof_index>                              node_dofs_;
    std::vector<int> node_of_local; // per local DoF: the particle, or -1
    std::vector<double>           X;
    std::vector<unsigned int>     node_local;
    std::vector<int>              node_ghost_lid, node_owned_lid;
  };
} // namespace clbc::lattice

#endif
