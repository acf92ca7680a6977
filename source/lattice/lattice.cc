#include <clbc/lattice/lattice.h>
#include <clbc/model/cell_kernel.h>

#include <deal.II/base/mpi.h>
#include <deal.II/dofs/dof_renumbering.h>
#include <deal.II/dofs/dof_tools.h>
#include <deal.II/fe/fe_simplex_p.h>
#include <deal.II/lac/full_matrix.h>
#include <deal.II/lac/sparsity_tools.h>
#include <deal.II/lac/trilinos_sparsity_pattern.h>

#include <algorithm>
#include <numeric>
#include <unordered_map>

namespace clbc::lattice
{
  using namespace dealii;

  Potential
  make_potential(const io::PotentialParameters &prm)
  {
    if (prm.type == "linear")
      return model::LinearSW();
    return model::NonlinearSW({prm.p, prm.q, prm.cutoff, prm.gamma});
  }

  Lattice::Lattice(const parallel::fullydistributed::Triangulation<3> &tria,
                   const io::Parameters                               &prm)
    : comm(tria.get_communicator())
    , fe(FE_SimplexP<3>(1), 3)
    , dofs(tria)
    , potential(make_potential(prm.potential))
  {
    dofs.distribute_dofs(fe);
    if (prm.mesh.cuthill_mckee)
      DoFRenumbering::Cuthill_McKee(dofs);
    owned = dofs.locally_owned_dofs();
    DoFTools::extract_locally_relevant_dofs(dofs, relevant);

    // local dof -> (vertex, component)
    unsigned int dof_of[4][3];
    for (unsigned int i = 0; i < fe.n_dofs_per_cell(); ++i)
      {
        const auto ci               = fe.system_to_component_index(i);
        dof_of[ci.second][ci.first] = i;
      }

    // Nodes of the locally owned cells, numbered in DoF order (Cuthill-McKee
    // order when renumbered) for locality.
    std::vector<global_dof_index> ld(fe.n_dofs_per_cell());
    std::vector<global_dof_index> keys;
    for (const auto &cell : dofs.active_cell_iterators())
      if (cell->is_locally_owned())
        {
          cell->get_dof_indices(ld);
          for (unsigned int a = 0; a < 4; ++a)
            keys.push_back(ld[dof_of[a][0]]);
        }
    std::sort(keys.begin(), keys.end());
    keys.erase(std::unique(keys.begin(), keys.end()), keys.end());
    std::unordered_map<global_dof_index, int> node_of;
    node_of.reserve(keys.size());
    for (unsigned int n = 0; n < keys.size(); ++n)
      node_of[keys[n]] = n;
    const unsigned int n_nodes = keys.size();

    struct CellRecord
    {
      int              min_node;
      unsigned int     active_index;
      int              nodes[4];
      global_dof_index dofs[12];
      double           volume;
      unsigned char    material;
    };
    std::vector<CellRecord> records;
    std::vector<double>     X(3 * n_nodes);
    node_dofs.resize(3 * n_nodes);
    for (const auto &cell : dofs.active_cell_iterators())
      if (cell->is_locally_owned())
        {
          cell->get_dof_indices(ld);
          CellRecord r;
          r.active_index = cell->active_cell_index();
          r.material     = cell->material_id();
          double Xc[12];
          for (unsigned int a = 0; a < 4; ++a)
            {
              const int n = node_of[ld[dof_of[a][0]]];
              r.nodes[a]  = n;
              for (unsigned int c = 0; c < 3; ++c)
                {
                  r.dofs[3 * a + c]    = ld[dof_of[a][c]];
                  node_dofs[3 * n + c] = ld[dof_of[a][c]];
                  X[3 * n + c]         = cell->vertex(a)[c];
                  Xc[3 * a + c]        = cell->vertex(a)[c];
                }
            }
          r.min_node = *std::min_element(r.nodes, r.nodes + 4);
          r.volume   = std::abs(model::tetrahedron_volume(Xc));
          records.push_back(r);
        }
    std::stable_sort(records.begin(),
                     records.end(),
                     [](const CellRecord &a, const CellRecord &b) {
                       return a.min_node < b.min_node;
                     });

    const unsigned int  n_cells = records.size();
    std::vector<int>    cell_nodes(4 * n_cells);
    std::vector<double> a(n_cells), b(n_cells);
    cell_dofs.resize(12 * n_cells);
    cell_active_index.resize(n_cells);
    cell_volume.resize(n_cells);
    cell_material.resize(n_cells);
    for (unsigned int c = 0; c < n_cells; ++c)
      {
        const auto &r = records[c];
        std::copy(r.nodes, r.nodes + 4, &cell_nodes[4 * c]);
        std::copy(r.dofs, r.dofs + 12, &cell_dofs[12 * c]);
        cell_active_index[c] = r.active_index;
        cell_volume[c]       = r.volume;
        cell_material[c]     = r.material;
        std::visit(
          [&](const auto &pot) {
            pot.calibrate(prm.material.young_modulus,
                          prm.material.poisson_ratio,
                          r.volume,
                          4,
                          a[c],
                          b[c]);
          },
          potential);
      }
    lat = model::TetLattice::build(n_nodes, X, cell_nodes, a, b);

    const Vector ghosted = make_ghosted_vector();
    const auto  &map     = ghosted.trilinos_vector().Map();
    node_ghost_lid.resize(node_dofs.size());
    for (unsigned int i = 0; i < node_dofs.size(); ++i)
      node_ghost_lid[i] =
        map.LID(static_cast<TrilinosWrappers::types::int_type>(node_dofs[i]));
    const Vector owned_vector = make_vector();
    const auto  &owned_map    = owned_vector.trilinos_vector().Map();
    node_owned_lid.resize(node_dofs.size());
    for (unsigned int i = 0; i < node_dofs.size(); ++i)
      {
        node_owned_lid[i] = owned_map.LID(
          static_cast<TrilinosWrappers::types::int_type>(node_dofs[i]));
        if (node_owned_lid[i] < 0)
          {
            ghost_dofs.push_back(node_dofs[i]);
            ghost_entries.push_back(i);
          }
      }
    ghost_values.resize(ghost_dofs.size());
    x.resize(3 * n_nodes);
    f.resize(3 * n_nodes);
  }

  Vector
  Lattice::make_vector() const
  {
    return Vector(owned, comm);
  }

  Vector
  Lattice::make_ghosted_vector() const
  {
    return Vector(owned, relevant, comm);
  }

  void
  Lattice::gather_positions(const Vector &u)
  {
    const double *const uv = u.trilinos_vector()[0];
    for (unsigned int i = 0; i < x.size(); ++i)
      x[i] = lat.X[i] + uv[node_ghost_lid[i]];
  }

  double
  Lattice::gradient(const Vector &u, Vector &g, const bool compute_energy)
  {
    gather_positions(u);
    std::fill(f.begin(), f.end(), 0.);
    const double energy = std::visit(
      [&](const auto &pot) {
        using P = std::decay_t<decltype(pot)>;
        return compute_energy ? model::add_internal_forces<P, true>(
                                  pot, lat, x.data(), f.data(), scratch) :
                                model::add_internal_forces<P, false>(
                                  pot, lat, x.data(), f.data(), scratch);
      },
      potential);
    // scatter -f: owned entries straight into the local array, the few
    // entries owned by other ranks through Trilinos' off-processor add
    g                = 0.;
    double *const gv = g.trilinos_vector()[0];
    for (unsigned int i = 0; i < f.size(); ++i)
      if (node_owned_lid[i] >= 0)
        gv[node_owned_lid[i]] -= f[i];
    for (unsigned int k = 0; k < ghost_entries.size(); ++k)
      ghost_values[k] = -f[ghost_entries[k]];
    if (!ghost_dofs.empty())
      g.add(ghost_dofs, ghost_values);
    g.compress(VectorOperation::add);
    return compute_energy ? Utilities::MPI::sum(energy, comm) : 0.;
  }

  void
  Lattice::reinit_matrix(const AffineConstraints<double> &constraints,
                         Matrix                          &K) const
  {
    TrilinosWrappers::SparsityPattern sp(owned, owned, relevant, comm);
    DoFTools::make_sparsity_pattern(
      dofs, sp, constraints, false, Utilities::MPI::this_mpi_process(comm));
    sp.compress();
    K.reinit(sp);
  }

  void
  Lattice::assemble(const Vector                    &u,
                    const AffineConstraints<double> &constraints,
                    Matrix                          &K,
                    Vector                          &rhs)
  {
    gather_positions(u);
    K   = 0.;
    rhs = 0.;
    FullMatrix<double>            Kc(12, 12);
    dealii::Vector<double>        rc(12);
    std::vector<global_dof_index> ld(12);
    double                        g[12], H[144];
    std::visit(
      [&](const auto &pot) {
        for (unsigned int c = 0; c < lat.n_cells(); ++c)
          {
            model::evaluate_tet(pot, lat, c, x.data(), g, H);
            for (unsigned int i = 0; i < 12; ++i)
              {
                rc(i) = -g[i];
                for (unsigned int j = 0; j < 12; ++j)
                  Kc(i, j) = H[12 * i + j];
              }
            std::copy(&cell_dofs[12 * c], &cell_dofs[12 * c] + 12, ld.begin());
            constraints.distribute_local_to_global(Kc, rc, ld, K, rhs);
          }
      },
      potential);
    K.compress(VectorOperation::add);
    rhs.compress(VectorOperation::add);
  }

  std::vector<double>
  Lattice::rigid_body_modes() const
  {
    const unsigned int  n = owned.n_elements();
    std::vector<double> modes(6 * n, 0.);
    // rotate about the mean position for conditioning
    Point<3> centre;
    for (unsigned int i = 0; i < lat.n_nodes; ++i)
      for (unsigned int k = 0; k < 3; ++k)
        centre[k] += lat.X[3 * i + k];
    const double n_nodes = Utilities::MPI::sum(double(lat.n_nodes), comm);
    for (unsigned int k = 0; k < 3; ++k)
      centre[k] = Utilities::MPI::sum(centre[k], comm) / n_nodes;
    for (unsigned int i = 0; i < lat.n_nodes; ++i)
      {
        const double X         = lat.X[3 * i] - centre[0],
                     Y         = lat.X[3 * i + 1] - centre[1],
                     Z         = lat.X[3 * i + 2] - centre[2];
        const double rot[3][3] = {{0., -Z, Y}, {Z, 0., -X}, {-Y, X, 0.}};
        for (unsigned int c = 0; c < 3; ++c)
          {
            const global_dof_index d = node_dofs[3 * i + c];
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

  CellFields
  Lattice::cell_fields(const Vector &u) const
  {
    const unsigned int n_active = dofs.get_triangulation().n_active_cells();
    CellFields         F;
    F.energy_density.reinit(n_active);
    F.max_stretch.reinit(n_active);
    F.n_broken.reinit(n_active);
    F.material_id.reinit(n_active);
    F.rank.reinit(n_active);
    F.rank                 = Utilities::MPI::this_mpi_process(comm);
    const double *const uv = u.trilinos_vector()[0];
    std::vector<double> xs(lat.X.size()); // output only: may allocate
    for (unsigned int i = 0; i < xs.size(); ++i)
      xs[i] = lat.X[i] + uv[node_ghost_lid[i]];
    std::visit(
      [&](const auto &pot) {
        for (unsigned int c = 0; c < lat.n_cells(); ++c)
          {
            const auto d =
              model::evaluate_tet(pot, lat, c, xs.data(), nullptr, nullptr);
            const unsigned int k = cell_active_index[c];
            // strain energy: relative to the (cohesive, negative) energy at
            // rest
            const double W0     = 6. * lat.cell_a[c] * pot.pair(1.).v;
            F.energy_density[k] = (d.energy - W0) / cell_volume[c];
            F.max_stretch[k]    = d.max_stretch;
            F.n_broken[k]       = d.n_broken;
            F.material_id[k]    = cell_material[c];
          }
      },
      potential);
    return F;
  }
} // namespace clbc::lattice
