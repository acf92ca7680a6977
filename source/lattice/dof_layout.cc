#include <clbc/lattice/dof_layout.h>

#include <deal.II/dofs/dof_renumbering.h>
#include <deal.II/dofs/dof_tools.h>
#include <deal.II/fe/fe_simplex_p.h>

#include <algorithm>
#include <cstdint>

namespace clbc::lattice
{
  using namespace dealii;

  namespace
  {
    // Interleaves the low 21 bits of i, j, k: the Morton (Z-order) key.
    std::uint64_t
    morton_key(const std::uint64_t i,
               const std::uint64_t j,
               const std::uint64_t k)
    {
      const auto spread = [](std::uint64_t v) {
        v &= 0x1fffff;
        v = (v | v << 32) & 0x1f00000000ffffULL;
        v = (v | v << 16) & 0x1f0000ff0000ffULL;
        v = (v | v << 8) & 0x100f00f00f00f00fULL;
        v = (v | v << 4) & 0x10c30c30c30c30c3ULL;
        v = (v | v << 2) & 0x1249249249249249ULL;
        return v;
      };
      return spread(i) | spread(j) << 1 | spread(k) << 2;
    }

    // Renumbers the locally owned DoFs vertex by vertex along the Morton
    // curve of the vertices' positions (in this rank's bounding box), the 3
    // components of a vertex consecutive: particles close in space are close
    // in memory, and so are the cells sorted by their lowest particle. Each
    // rank permutes only its own DoFs.
    void
    renumber_along_morton_curve(DoFHandler<3> &dofs)
    {
      const IndexSet &owned = dofs.locally_owned_dofs();
      struct Vertex
      {
        std::uint64_t    key;
        global_dof_index dof[3];
      };
      std::vector<Vertex>   vertices;
      std::vector<bool>     seen(owned.n_elements(), false);
      std::vector<Point<3>> where;
      for (const auto &cell : dofs.active_cell_iterators())
        if (cell->is_locally_owned())
          for (unsigned int a = 0; a < 4; ++a)
            {
              const global_dof_index d = cell->vertex_dof_index(a, 0);
              if (!owned.is_element(d) || seen[owned.index_within_set(d)])
                continue;
              seen[owned.index_within_set(d)] = true;
              Vertex v{0, {}};
              for (unsigned int c = 0; c < 3; ++c)
                v.dof[c] = cell->vertex_dof_index(a, c);
              vertices.push_back(v);
              where.push_back(cell->vertex(a));
            }
      if (vertices.empty())
        return;
      Point<3> lo = where[0], hi = where[0];
      for (const auto &p : where)
        for (unsigned int c = 0; c < 3; ++c)
          {
            lo[c] = std::min(lo[c], p[c]);
            hi[c] = std::max(hi[c], p[c]);
          }
      const double extent =
        std::max({hi[0] - lo[0], hi[1] - lo[1], hi[2] - lo[2], 1e-300});
      const double scale = double((1u << 21) - 1) / extent;
      for (unsigned int i = 0; i < vertices.size(); ++i)
        {
          std::uint64_t q[3];
          for (unsigned int c = 0; c < 3; ++c)
            q[c] = static_cast<std::uint64_t>((where[i][c] - lo[c]) * scale);
          vertices[i].key = morton_key(q[0], q[1], q[2]);
        }
      std::stable_sort(vertices.begin(),
                       vertices.end(),
                       [](const Vertex &a, const Vertex &b) {
                         return a.key < b.key;
                       });
      // every owned DoF is a vertex component: a permutation of `owned`
      AssertThrow(3 * vertices.size() == owned.n_elements(),
                  ExcInternalError());
      std::vector<global_dof_index> new_numbers(owned.n_elements());
      for (unsigned int i = 0; i < vertices.size(); ++i)
        for (unsigned int c = 0; c < 3; ++c)
          new_numbers[owned.index_within_set(vertices[i].dof[c])] =
            owned.nth_index_in_set(3 * i + c);
      dofs.renumber_dofs(new_numbers);
    }
  } // namespace

  NodeOrdering
  node_ordering(const std::string &name)
  {
    if (name == "space-filling curve")
      return NodeOrdering::space_filling_curve;
    if (name == "Cuthill-McKee")
      return NodeOrdering::cuthill_mckee;
    AssertThrow(name == "none",
                ExcMessage("Mesh/Node ordering: '" + name +
                           "' is none of space-filling curve, Cuthill-McKee, "
                           "none"));
    return NodeOrdering::none;
  }

  DofLayout::DofLayout(const parallel::fullydistributed::Triangulation<3> &tria,
                       const NodeOrdering ordering)
    : comm(tria.get_communicator())
    , fe(FE_SimplexP<3>(1), 3)
    , dofs(tria)
  {
    dofs.distribute_dofs(fe);
    if (ordering == NodeOrdering::cuthill_mckee)
      DoFRenumbering::Cuthill_McKee(dofs);
    else if (ordering == NodeOrdering::space_filling_curve)
      renumber_along_morton_curve(dofs);
    owned = dofs.locally_owned_dofs();
    DoFTools::extract_locally_relevant_dofs(dofs, relevant);
    partition =
      std::make_shared<Utilities::MPI::Partitioner>(owned, relevant, comm);

    // the particles: the vertices of the locally owned cells, numbered in
    // the order of their x-DoFs, found by their x-DoF's local index (no
    // search per cell vertex)
    const unsigned int n_local =
      partition->locally_owned_size() + partition->n_ghost_indices();
    node_of_local.assign(n_local, -1);
    for (const auto &cell : dofs.active_cell_iterators())
      if (cell->is_locally_owned())
        for (unsigned int a = 0; a < 4; ++a)
          node_of_local[partition->global_to_local(
            cell->vertex_dof_index(a, 0))] = 0;
    // in global order: the ghosts below the owned range, the owned, the
    // ghosts above (the partitioner keeps the ghosts in global order)
    const global_dof_index first_owned = partition->local_range().first;
    const unsigned int     n_owned     = partition->locally_owned_size();
    unsigned int           n           = 0;
    const auto             number      = [&](const unsigned int l) {
      if (node_of_local[l] == 0) // each local index comes once
        node_of_local[l] = n++;
    };
    const auto  &ghosts = partition->ghost_indices();
    unsigned int below  = 0;
    while (below < ghosts.n_elements() &&
           ghosts.nth_index_in_set(below) < first_owned)
      ++below;
    for (unsigned int g = 0; g < below; ++g)
      number(n_owned + g);
    for (unsigned int l = 0; l < n_owned; ++l)
      number(l);
    for (unsigned int g = below; g < ghosts.n_elements(); ++g)
      number(n_owned + g);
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
    // (global_to_local gives invalid_unsigned_int for a DoF that is not
    // locally relevant)
    const unsigned int l = partition->global_to_local(dof);
    AssertThrow(l < node_of_local.size() && node_of_local[l] >= 0,
                ExcMessage("DofLayout::node_of_dof: DoF " +
                           std::to_string(dof) +
                           " is no x-DoF of a particle of this rank"));
    return node_of_local[l];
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
