// The bridge between deal.II and the model: DoF distribution on the simplex
// mesh, and the flat per-cell arrays the force loop and the stiffness assembly
// run on. Built once; the hot loops never touch the triangulation again.
#ifndef clbc_lattice_lattice_h
#define clbc_lattice_lattice_h

#include <clbc/io/parameters.h>
#include <clbc/model/force_loop.h>
#include <clbc/model/potential.h>

#include <deal.II/distributed/fully_distributed_tria.h>
#include <deal.II/dofs/dof_handler.h>
#include <deal.II/fe/fe_system.h>
#include <deal.II/lac/affine_constraints.h>
#include <deal.II/lac/trilinos_sparse_matrix.h>
#include <deal.II/lac/trilinos_vector.h>

#include <memory>
#include <variant>

namespace clbc::lattice
{
  using dealii::types::global_dof_index;
  using Vector = dealii::TrilinosWrappers::MPI::Vector;
  using Matrix = dealii::TrilinosWrappers::SparseMatrix;

  using Potential = std::variant<model::NonlinearSW, model::LinearSW>;

  Potential
  make_potential(const io::PotentialParameters &prm);

  /// Per-cell results for output and crack identification, indexed by the
  /// triangulation's active cell index (non-owned cells hold zeros).
  struct CellFields
  {
    dealii::Vector<float>
      energy_density; // strain energy (W - W at rest) / V, J/m^3
    dealii::Vector<float> max_stretch; // largest rt
    dealii::Vector<float> n_broken;    // bonds past the cut-off
    dealii::Vector<float> material_id;
    dealii::Vector<float> rank;
  };

  class Lattice
  {
  public:
    Lattice(const dealii::parallel::fullydistributed::Triangulation<3> &tria,
            const io::Parameters                                       &prm);

    const dealii::DoFHandler<3> &
    dof_handler() const
    {
      return dofs;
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
    const model::TetLattice &
    arrays() const
    {
      return lat;
    }

    /// A distributed vector (owned entries) and a ghosted one (relevant).
    Vector
    make_vector() const;
    Vector
    make_ghosted_vector() const;

    /// gradient = dW/du (the internal force's negative) over the locally owned
    /// cells, summed over ranks. Returns the global strain energy W - W(rest)
    /// (J) when asked.
    double
    gradient(const Vector &u_ghosted,
             Vector       &gradient,
             bool          compute_energy = false);

    /// The exact tangent stiffness K = d2W/du2 and rhs = -dW/du, with the
    /// constraints applied (deal.II's distribute_local_to_global).
    void
    assemble(const Vector                            &u_ghosted,
             const dealii::AffineConstraints<double> &constraints,
             Matrix                                  &K,
             Vector                                  &rhs);

    /// Initialises K's sparsity for the given constraints.
    void
    reinit_matrix(const dealii::AffineConstraints<double> &constraints,
                  Matrix                                  &K) const;

    /// The six rigid-body modes at the locally owned DoFs, in the row map's
    /// local order: 6 x n_owned doubles (what ML's null space wants).
    std::vector<double>
    rigid_body_modes() const;

    CellFields
    cell_fields(const Vector &u_ghosted) const;


  private:
    void
    gather_positions(const Vector &u_ghosted);

    MPI_Comm              comm;
    dealii::FESystem<3>   fe;
    dealii::DoFHandler<3> dofs;
    dealii::IndexSet      owned, relevant;
    Potential             potential;
    model::TetLattice     lat;
    model::EdgeScratch    scratch;

    // per node: 3 global DoFs, and their local ids in a ghosted vector's map
    std::vector<global_dof_index> node_dofs;
    std::vector<int>              node_ghost_lid;
    // scatter: local index in an owned vector's map (-1 for DoFs owned
    // elsewhere, which go through ghost_dofs / ghost_entries)
    std::vector<int>              node_owned_lid;
    std::vector<global_dof_index> ghost_dofs;
    std::vector<unsigned int>     ghost_entries;
    std::vector<double>           ghost_values;
    // per flat cell: 12 global DoFs, the deal.II active cell index, |V|
    std::vector<global_dof_index> cell_dofs;
    std::vector<unsigned int>     cell_active_index;
    std::vector<double>           cell_volume;
    std::vector<unsigned char>    cell_material;

    std::vector<double> x; // current positions, 3 per node
    std::vector<double> f; // scratch forces, 3 per node
  };
} // namespace clbc::lattice

#endif
