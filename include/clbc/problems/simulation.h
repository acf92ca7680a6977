// What every run sets up: the mesh (checked and distributed), the lattice on
// it, and the DoF sets that boundary conditions and measurements refer to.
#ifndef clbc_problems_simulation_h
#define clbc_problems_simulation_h

#include <clbc/io/summary.h>
#include <clbc/lattice/dof_layout.h>
#include <clbc/lattice/lattice.h>
#include <clbc/mesh/mesh_builder.h>
#include <clbc/mesh/triangulation.h>
#include <clbc/problems/problem_parameters.h>

#include <deal.II/base/conditional_ostream.h>
#include <deal.II/distributed/fully_distributed_tria.h>

#include <memory>

namespace clbc::problems
{
  using lattice::global_dof_index;

  class Simulation
  {
  public:
    Simulation(const Parameters           &prm,
               MPI_Comm                    comm,
               dealii::ConditionalOStream &log);

    const Parameters                                    &prm;
    MPI_Comm                                             comm;
    dealii::ConditionalOStream                          &log;
    mesh::MeshInfo                                       mesh_info;
    mesh::Triangulation                                  tria;
    std::unique_ptr<lattice::DofLayout>                  layout;
    std::unique_ptr<lattice::Lattice>                    lattice;

    /// Locally relevant DoFs of `component` on faces with `boundary_id`,
    /// sorted and unique. Throws if no rank has any (naming `entry`).
    std::vector<global_dof_index>
    boundary_dofs(unsigned int       boundary_id,
                  unsigned int       component,
                  const std::string &entry) const;

    /// Locally relevant DoFs of `component` at the vertices of node set
    /// `name` ('Mesh/Node sets'). Throws naming `entry` if the set is unknown
    /// or selects no vertex on any rank.
    std::vector<global_dof_index>
    node_set_dofs(const std::string &name,
                  unsigned int       component,
                  const std::string &entry) const;

    /// Locally relevant DoFs of `component` at the vertices on the plane
    /// x_axis = value (within 1e-8 of the mesh size).
    std::vector<global_dof_index>
    plane_dofs(unsigned int axis, double value, unsigned int component) const;

    /// The locally relevant DoFs of the vertex at `p` (components listed);
    /// throws naming `entry` with the nearest vertex if there is none at p.
    std::vector<global_dof_index>
    vertex_dofs(const dealii::Point<3>          &p,
                const std::vector<unsigned int> &components,
                const std::string               &entry) const;

    /// Mean over the locally owned DoFs in `dofs` of the vector's entries.
    double
    mean(const lattice::Vector               &u,
         const std::vector<global_dof_index> &dofs) const;

    /// Records mesh size and ranks in the summary.
    void
    describe(io::Json &summary) const;
  };
} // namespace clbc::problems

#endif
