#include <clbc/lattice/dof_layout.h>

#include <deal.II/dofs/dof_renumbering.h>
#include <deal.II/dofs/dof_tools.h>
#include <deal.II/fe/fe_simplex_p.h>

#include <algorithm>

namespace clbc::lattice
{
  using namespace dealii;

  DofLayout::DofLayout(const parallel::fullydistributed::Triangulation<3> &tria,
                       const bool cuthill_mckee)
    : comm(tria.get_communicator())
    , fe(FE_SimplexP<3>(1), 3)
    , dofs(tria)
  {
    dofs.distribute_dofs(fe);
    if (cuthill_mckee)
      DoFRenumbering::Cuthill_McKee(dofs);
    owned = dofs.locally_owned_dofs();
    DoFTools::extract_locally_relevant_dofs(dofs, relevant);
    partition =
      std::make_shared<Utilities::MPI::Partitioner>(owned, relevant, comm);

    // the vertices of the locally owned cells, keyed by their x-DoF
    std::vector<global_dof_index> ld(fe.n_dofs_per_cell());
    for (const auto &cell : dofs.active_cell_iterators())
      if (cell->is_locally_owned())
        for (unsigned int a = 0; a < 4; ++a)
          node_keys.push_back(cell->vertex_dof_index(a, 0));
    std::sort(node_keys.begin(), node_keys.end());
    node_keys.erase(std::unique(node_keys.begin(), node_keys.end()),
                    node_keys.end());
    const unsigned int n = node_keys.size();
    node_dofs_.resize(3 * n);
    X.resize(3 * n);
    for (const auto &cell : dofs.active_cell_iterators())
      if (cell->is_locally_owned())
        for (unsigned int a = 0; a < 4; ++a)
          {
            const int i = node_of_dof(cell->vertex_dof_index(a, 0));
            for (unsigned int c = 0; c < 3; ++c)
              {
                node_dofs_[3 * i + c] = cell->vertex_dof_index(a, c);
                X[3 * i + c]          = cell->vertex(a)[c];
              }
          }

    node_local.resize(3 * n);
    for (unsigned int i = 0; i < 3 * n; ++i)
      node_local[i] = partition->global_to_local(node_dofs_[i]);
    const Vector ghosted = make_ghosted_vector();
    const Vector owned_v = make_vector();
    const auto  &gmap    = ghosted.trilinos_vector().Map();
    const auto  &omap    = owned_v.trilinos_vector().Map();
    node_ghost_lid.resize(3 * n);
    node_owned_lid.resize(3 * n);
    for (unsigned int i = 0; i < 3 * n; ++i)
      {
        const auto d =
          static_cast<TrilinosWrappers::types::int_type>(node_dofs_[i]);
        node_ghost_lid[i] = gmap.LID(d);
        node_owned_lid[i] = omap.LID(d);
      }
  }

  int
  DofLayout::node_of_dof(const global_dof_index dof) const
  {
    const auto it = std::lower_bound(node_keys.begin(), node_keys.end(), dof);
    Assert(it != node_keys.end() && *it == dof, ExcInternalError());
    return it - node_keys.begin();
  }

  Vector
  DofLayout::make_vector() const
  {
    return Vector(owned, comm);
  }

  Vector
  DofLayout::make_ghosted_vector() const
  {
    return Vector(owned, relevant, comm);
  }

  DistributedVector
  DofLayout::make_distributed_vector() const
  {
    DistributedVector v;
    v.reinit(partition);
    return v;
  }
} // namespace clbc::lattice
