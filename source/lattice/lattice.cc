#include <clbc/lattice/lattice.h>
#include <clbc/model/cell_topology.h>
#include <clbc/model/fracture_law.h>
#include <clbc/utilities/agreed_error.h>

#include <deal.II/base/mpi.h>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <limits>
#include <map>

namespace clbc::lattice
{
  using namespace dealii;

  namespace
  {
    Potentials
    make_potentials(const std::string                    &type,
                    const std::vector<MaterialConstants> &groups)
    {
      if (type == "linear")
        return std::vector<model::LinearSW>(groups.size());
      std::vector<model::NonlinearSW> p;
      for (const auto &g : groups)
        p.emplace_back(g.shape, g.stretch);
      return p;
    }
  } // namespace

  Lattice::Lattice(const DofLayout                 &layout,
                   const MaterialParameters        &materials,
                   const std::vector<unsigned int> &mesh_material_ids)
    : dof_layout(layout)
  {
    std::map<unsigned int, unsigned int> group_of;
    groups = materials.resolve(mesh_material_ids, group_of);
    group_ids.resize(groups.size());
    for (const auto &[id, g] : group_of)
      group_ids[g] = id;
    pots = make_potentials(materials.potential_type, groups);

    struct CellRecord
    {
      int          min_node;
      unsigned int active_index;
      int          nodes[4];
      double       volume;
      int          group;
      int          part;
    };
    std::vector<CellRecord> records;
    const auto             &X = layout.reference_positions();
    for (const auto &cell : layout.dof_handler().active_cell_iterators())
      if (cell->is_locally_owned())
        {
          CellRecord r;
          r.active_index = cell->active_cell_index();
          r.group        = group_of.at(cell->material_id());
          double Xc[12];
          for (unsigned int a = 0; a < 4; ++a)
            {
              r.nodes[a] = layout.node_of_dof(cell->vertex_dof_index(a, 0));
              for (unsigned int c = 0; c < 3; ++c)
                Xc[3 * a + c] = X[3 * r.nodes[a] + c];
            }
          r.min_node = *std::min_element(r.nodes, r.nodes + 4);
          r.volume   = std::abs(model::tetrahedron_volume(Xc));
          records.push_back(r);
        }
    // particles owned by another rank: their positions arrive last
    const unsigned int n_owned_dofs =
      layout.partitioner()->locally_owned_size();
    const auto               &node_local = layout.node_local_index();
    std::vector<std::uint8_t> node_is_ghost(layout.n_nodes());
    for (unsigned int i = 0; i < layout.n_nodes(); ++i)
      {
        node_is_ghost[i] = node_local[3 * i] >= n_owned_dofs;
        (node_is_ghost[i] ? ghost_nodes : owned_nodes).push_back(i);
      }
    // the cells in three parts for the overlapped evaluation (see
    // ForceStage): half of those without a ghost particle, those with one,
    // the other half; within a part in order of the lowest particle, so
    // that neighbours in space are neighbours in memory
    for (auto &r : records)
      r.part = std::any_of(r.nodes,
                           r.nodes + 4,
                           [&](const int n) { return node_is_ghost[n] != 0; }) ?
                 1 :
                 0;
    std::stable_sort(records.begin(),
                     records.end(),
                     [](const CellRecord &a, const CellRecord &b) {
                       return a.part != b.part ? a.part < b.part :
                                                 a.min_node < b.min_node;
                     });
    const unsigned int n_interior =
      std::count_if(records.begin(), records.end(), [](const CellRecord &r) {
        return r.part == 0;
      });
    // interior cells: the first half before the ghost cells, the rest after
    std::rotate(records.begin() + n_interior / 2,
                records.begin() + n_interior,
                records.end());
    const std::vector<unsigned int> parts = {
      0,
      n_interior / 2,
      static_cast<unsigned int>(records.size()) - (n_interior - n_interior / 2),
      static_cast<unsigned int>(records.size())};

    const unsigned int  n_cells = records.size();
    std::vector<int>    cell_nodes(4 * n_cells), cell_group(n_cells);
    std::vector<double> a(n_cells), b(n_cells);
    active_index.resize(n_cells);
    volume.resize(n_cells);
    particle_mass.resize(n_cells);
    for (unsigned int c = 0; c < n_cells; ++c)
      {
        const auto &r = records[c];
        std::copy(r.nodes, r.nodes + 4, &cell_nodes[4 * c]);
        active_index[c]  = r.active_index;
        volume[c]        = r.volume;
        cell_group[c]    = r.group;
        const auto &m    = groups[r.group];
        particle_mass[c] = m.density * r.volume / 4.;
        std::visit(
          [&](const auto &p) {
            p[r.group].calibrate(
              m.young_modulus, m.poisson_ratio, r.volume, 4, a[c], b[c]);
          },
          pots);
      }
    lat = model::TetLattice::build(
      layout.n_nodes(), X, cell_nodes, a, b, cell_group, node_is_ghost, parts);
    if (materials.single_precision_cosines)
      lat.use_single_precision_cosines();
    check_fracture_law_fit();
    set_crack_thresholds();
    // each edge's cell-edges 6 c + k (the crack candidates, the stability
    // watch's windows)
    edge_cell_begin.assign(lat.n_edges() + 1, 0);
    for (const int e : lat.cell_edges)
      ++edge_cell_begin[e + 1];
    for (unsigned int e = 0; e < lat.n_edges(); ++e)
      edge_cell_begin[e + 1] += edge_cell_begin[e];
    edge_cell_edges.resize(lat.cell_edges.size());
    {
      std::vector<unsigned int> next(edge_cell_begin.begin(),
                                     edge_cell_begin.end() - 1);
      for (unsigned int i = 0; i < lat.cell_edges.size(); ++i)
        edge_cell_edges[next[lat.cell_edges[i]]++] = i;
    }
    cell_flag_count.assign(lat.n_cells(), 0);

    const auto &owned_lid = layout.node_trilinos_owned_lid();
    for (unsigned int i = 0; i < owned_lid.size(); ++i)
      if (owned_lid[i] < 0)
        {
          ghost_dofs.push_back(layout.node_dofs()[i]);
          ghost_entries.push_back(i);
        }
    ghost_values.resize(ghost_dofs.size());
    x.resize(X.size());
    f.resize(X.size());
  }

  void
  Lattice::positions(const Vector &u, std::vector<double> &xs) const
  {
    flagged_fresh = false;
    const double *const uv  = u.trilinos_vector()[0];
    const auto         &lid = dof_layout.node_trilinos_ghosted_lid();
    xs.resize(lat.X.size());
    for (unsigned int i = 0; i < xs.size(); ++i)
      xs[i] = lat.X[i] + uv[lid[i]];
  }

  void
  Lattice::positions(const DistributedVector &u, std::vector<double> &xs) const
  {
    flagged_fresh = false;
    Assert(u.get_partitioner()->is_compatible(*dof_layout.partitioner()),
           ExcMessage("positions() wants a vector of the lattice's layout"));
    Assert(dof_layout.partitioner()->n_ghost_indices() == 0 ||
             u.has_ghost_elements(),
           ExcMessage("positions() wants a vector with updated ghosts"));
    const double *const uv  = u.begin();
    const auto         &lid = dof_layout.node_local_index();
    xs.resize(lat.X.size());
    for (unsigned int i = 0; i < xs.size(); ++i)
      xs[i] = lat.X[i] + uv[lid[i]];
  }

  void
  Lattice::positions(const DistributedVector &u,
                     std::vector<double>     &xs,
                     const bool               ghost_particles) const
  {
    flagged_fresh = false;
    const double *const uv  = u.begin();
    const auto         &lid = dof_layout.node_local_index();
    xs.resize(lat.X.size());
    for (const unsigned int i : ghost_particles ? ghost_nodes : owned_nodes)
      for (unsigned int k = 3 * i; k < 3 * i + 3; ++k)
        xs[k] = lat.X[k] + uv[lid[k]];
  }

  double
  Lattice::add_internal_forces(const double    *xs,
                               double          *fs,
                               const bool       compute_energy,
                               const ForceStage stage)
  {
    const unsigned int part = static_cast<unsigned int>(stage);
    const double       W = std::visit(
      [&](const auto &p) {
        using P = typename std::decay_t<decltype(p)>::value_type;
        return compute_energy ? model::add_part_forces<P, true>(
                                  p.data(), lat, xs, fs, scratch, part) :
                                model::add_part_forces<P, false>(
                                  p.data(), lat, xs, fs, scratch, part);
      },
      pots);
    if (stage == ForceStage::after_ghosts)
      finish_flagged(xs);
    return W;
  }

  void
  Lattice::finish_flagged(const double *xs)
  {
    flagged_edges.swap(scratch.flagged);
    scratch.flagged.clear();
    flagged_x      = xs;
    flagged_fresh  = scratch.list_flagged;
    flagged_sorted = false;
  }

  const std::vector<unsigned int> &
  Lattice::crack_candidate_edges(const double *xs) const
  {
    if (flagged_fresh && xs == flagged_x)
      {
        // the parts append in their order; sorted (once, when asked), the
        // candidates come in the order of a pass over every edge
        if (!flagged_sorted)
          std::sort(flagged_edges.begin(), flagged_edges.end());
        flagged_sorted = true;
        return flagged_edges;
      }
    // not the positions of the last force evaluation: a pass of its own
    flag_crack_candidates(xs, edge_flags);
    own_candidates.clear();
    for (unsigned int e = 0; e < edge_flags.size(); ++e)
      if (edge_flags[e] != 0)
        own_candidates.push_back(e);
    return own_candidates;
  }

  const std::vector<unsigned int> &
  Lattice::crack_candidate_cells(const double      *xs,
                                 const unsigned int min_flagged) const
  {
    return cells_of_flagged(crack_candidate_edges(xs), min_flagged);
  }

  const std::vector<unsigned int> &
  Lattice::cells_of_flagged(const std::vector<unsigned int> &edges,
                            const unsigned int               min_flagged) const
  {
    candidate_cells.clear();
    for (const unsigned int e : edges)
      for (unsigned int k = edge_cell_begin[e]; k < edge_cell_begin[e + 1];
           ++k)
        if (++cell_flag_count[edge_cell_edges[k] / 6] == min_flagged)
          candidate_cells.push_back(edge_cell_edges[k] / 6);
    for (const unsigned int e : edges)
      for (unsigned int k = edge_cell_begin[e]; k < edge_cell_begin[e + 1];
           ++k)
        cell_flag_count[edge_cell_edges[k] / 6] = 0;
    std::sort(candidate_cells.begin(), candidate_cells.end());
    return candidate_cells;
  }

  double
  Lattice::add_internal_forces(const double *xs,
                               double       *fs,
                               const bool    compute_energy)
  {
    const double W = std::visit(
      [&](const auto &p) {
        using P = typename std::decay_t<decltype(p)>::value_type;
        return compute_energy ? model::add_internal_forces<P, true>(
                                  p.data(), lat, xs, fs, scratch) :
                                model::add_internal_forces<P, false>(
                                  p.data(), lat, xs, fs, scratch);
      },
      pots);
    finish_flagged(xs);
    return W;
  }

  double
  Lattice::gradient(const Vector &u, Vector &g, const bool compute_energy)
  {
    positions(u, x);
    std::fill(f.begin(), f.end(), 0.);
    const double energy =
      add_internal_forces(x.data(), f.data(), compute_energy);
    // scatter -f: owned entries straight into the local array, the few
    // entries owned by other ranks through Trilinos' off-processor add
    g                 = 0.;
    double *const gv  = g.trilinos_vector()[0];
    const auto   &lid = dof_layout.node_trilinos_owned_lid();
    for (unsigned int i = 0; i < f.size(); ++i)
      if (lid[i] >= 0)
        gv[lid[i]] -= f[i];
    for (unsigned int k = 0; k < ghost_entries.size(); ++k)
      ghost_values[k] = -f[ghost_entries[k]];
    if (!ghost_dofs.empty())
      g.add(ghost_dofs, ghost_values);
    g.compress(VectorOperation::add);
    return compute_energy ?
             Utilities::MPI::sum(energy, dof_layout.communicator()) :
             0.;
  }

  void
  Lattice::check_fracture_law_fit()
  {
    // a 'fracture energy' law gives every bond its share of G_f down to the
    // stretch floor s_min; longer bonds take more, and a cell whose bonds
    // take more than max_cell_energy_excess over G_f is too large for its
    // G_f and f_t (doc/theory.md section 10)
    const MPI_Comm comm = dof_layout.communicator();
    min_scale.assign(groups.size(), std::numeric_limits<double>::infinity());
    law_fit.assign(groups.size(), FractureLawFit{});
    std::vector<double> excess_sum(groups.size(), 0.);
    for (unsigned int g = 0; g < groups.size(); ++g)
      {
        const auto  &st  = groups[g].stretch;
        const double l_t = st.active() ? model::tail_share_bond_length(st) : 0.;
        const double l_f = st.active() ? model::full_share_bond_length(st) : 0.;
        for (unsigned int e = lat.group_edge_begin[g];
             e < lat.group_edge_begin[g + 1];
             ++e)
          {
            const double il = lat.edge_inv_l0[e];
            min_scale[g]    = std::min(min_scale[g], st.scale(il));
            if (st.active())
              {
                ++law_fit[g].bonds;
                if (il * l_t < 1.)
                  ++law_fit[g].peak_softened_bonds;
                if (il * l_f < 1.)
                  ++law_fit[g].clamped_bonds;
              }
          }
      }
    std::string error;
    double      worst = 0.;
    const auto  n     = lat.n_cells();
    for (unsigned int c = 0; c < n; ++c)
      {
        const unsigned int g  = lat.cell_group[c];
        const auto        &st = groups[g].stretch;
        if (!st.active())
          continue;
        double il[6];
        for (int e = 0; e < 6; ++e)
          il[e] = lat.edge_inv_l0[lat.cell_edges[6 * c + e]];
        const double excess = model::cell_energy_excess(st, il);
        ++law_fit[g].cells;
        excess_sum[g] += excess;
        law_fit[g].max_cell_excess =
          std::max(law_fit[g].max_cell_excess, excess);
        if (excess > model::max_cell_energy_excess && excess > worst)
          {
            worst        = excess;
            double xc[3] = {0., 0., 0.}, lm = 0.;
            for (int v = 0; v < 4; ++v)
              for (int k = 0; k < 3; ++k)
                xc[k] += 0.25 * lat.X[3 * lat.cell_nodes[4 * c + v] + k];
            for (int e = 0; e < 6; ++e)
              lm += 1. / (6. * il[e]);
            const auto  &m   = groups[g];
            const double l_f = model::full_share_bond_length(st);
            char         buf[1400];
            std::snprintf(
              buf,
              sizeof(buf),
              "the mesh is too coarse for the fracture law of material id "
              "%u ('Fracture energy' = %g J/m^2, 'Tensile strength' = %g "
              "Pa, Young modulus %g Pa): the cell at (%g, %g, %g), of mean "
              "bond length %.4g m, would take %.0f %% more energy per unit "
              "crack area than G_f. Bonds longer than %.4g m cannot soften "
              "fast enough to take only their share (snap-back); a cell "
              "may take at most %.0f %% more, e.g. a cell of equal bonds at "
              "most %.4g m long. Refine the mesh there, or raise the "
              "fracture energy or lower the strength",
              group_ids[g],
              m.fracture_energy,
              m.tensile_strength,
              m.young_modulus,
              xc[0],
              xc[1],
              xc[2],
              lm,
              100. * excess,
              l_f,
              100. * model::max_cell_energy_excess,
              (1. + model::max_cell_energy_excess) * l_f);
            error = buf;
          }
      }
    for (unsigned int g = 0; g < groups.size(); ++g)
      {
        min_scale[g]    = Utilities::MPI::min(min_scale[g], comm);
        auto &f         = law_fit[g];
        f.bonds         = Utilities::MPI::sum(f.bonds, comm);
        f.clamped_bonds = Utilities::MPI::sum(f.clamped_bonds, comm);
        f.peak_softened_bonds =
          Utilities::MPI::sum(f.peak_softened_bonds, comm);
        f.cells            = Utilities::MPI::sum(f.cells, comm);
        f.max_cell_excess  = Utilities::MPI::max(f.max_cell_excess, comm);
        const double sum   = Utilities::MPI::sum(excess_sum[g], comm);
        f.mean_cell_excess = f.cells > 0 ? sum / f.cells : 0.;
      }
    throw_if_any<std::invalid_argument>(comm, error, -worst);
  }

  const Lattice::FractureLawFit &
  Lattice::fracture_law_fit(const unsigned int g) const
  {
    return law_fit[g];
  }

  double
  Lattice::min_stretch_scale(const unsigned int g) const
  {
    return min_scale[g];
  }

  void
  Lattice::reduced_stretches(const unsigned int c,
                             const double      *xs,
                             double            *rt) const
  {
    lat.cell_stretches(c, xs, rt);
    std::visit(
      [&](const auto &p) {
        const auto &pot = p[lat.cell_group[c]];
        for (int e = 0; e < 6; ++e)
          rt[e] =
            pot.reduced(rt[e], lat.edge_inv_l0[lat.cell_edges[6 * c + e]]);
      },
      pots);
  }

  void
  Lattice::set_crack_thresholds()
  {
    edge_crack_threshold.resize(lat.n_edges());
    for (unsigned int g = 0; g < groups.size(); ++g)
      {
        const auto &m = groups[g];
        const auto *nonlinear =
          std::get_if<std::vector<model::NonlinearSW>>(&pots);
        const bool by_opening =
          nonlinear != nullptr && (*nonlinear)[g].stretch().active();
        const double w_o =
          by_opening ?
            model::crack_opening(m.fracture_energy, m.tensile_strength) :
            0.;
        for (unsigned int e = lat.group_edge_begin[g];
             e < lat.group_edge_begin[g + 1];
             ++e)
          edge_crack_threshold[e] =
            by_opening ?
              model::crack_threshold((*nonlinear)[g], lat.edge_inv_l0[e], w_o) :
              m.overstretch_threshold();
      }
    // the squared length at the threshold, a relative 1e-6 lower: rt' is
    // increasing in L, and the margin covers the round-off of rt = L / l0
    // and of the law (amplified by its stretch s, far below 1e9)
    lat.edge_flag_L2.resize(lat.n_edges());
    std::visit(
      [&](const auto &p) {
        for (unsigned int g = 0; g < groups.size(); ++g)
          for (unsigned int e = lat.group_edge_begin[g];
               e < lat.group_edge_begin[g + 1];
               ++e)
            {
              const double il = lat.edge_inv_l0[e];
              const double rt = p[g].unreduced(edge_crack_threshold[e], il);
              const double L  = rt / il;
              lat.edge_flag_L2[e] = std::isnan(rt) ? rt :
                                       rt > 0.        ? L * L * (1. - 1e-6) :
                                                        -1.;
            }
      },
      pots);
  }

  void
  Lattice::flag_crack_candidates(const double              *xs,
                                 std::vector<std::uint8_t> &flags) const
  {
    const unsigned int n = lat.n_edges();
    flags.resize(n);
    const int    *nodes = lat.edge_nodes.data();
    const double *bound = lat.edge_flag_L2.data();
#pragma omp simd
    for (unsigned int e = 0; e < n; ++e)
      {
        const double *x0 = xs + 3 * nodes[2 * e];
        const double *x1 = xs + 3 * nodes[2 * e + 1];
        const double d0 = x1[0] - x0[0], d1 = x1[1] - x0[1], d2 = x1[2] - x0[2];
        flags[e] = d0 * d0 + d1 * d1 + d2 * d2 > bound[e];
      }
  }

  double
  Lattice::fracture_energy(const double *xs) const
  {
    if (std::holds_alternative<std::vector<model::LinearSW>>(pots))
      return 0.;
    const auto &pots_ = std::get<std::vector<model::NonlinearSW>>(pots);
    double      W     = 0.;
    // the bonds that may be past their thresholds (in increasing order,
    // group by group); the exact test below
    const std::vector<unsigned int> &flagged = crack_candidate_edges(xs);
    // the two-body terms: per edge record, with its group's a
    auto next = flagged.begin();
    for (unsigned int g = 0; g < groups.size(); ++g)
      {
        const auto  &pot = pots_[g];
        const double P1  = pot.pair(1.).v;
        for (; next != flagged.end() && *next < lat.group_edge_begin[g + 1];
             ++next)
          {
            const unsigned int e = *next;
            const double *x0 = xs + 3 * lat.edge_nodes[2 * e];
            const double *x1 = xs + 3 * lat.edge_nodes[2 * e + 1];
            double        L2 = 0.;
            for (int k = 0; k < 3; ++k)
              L2 += (x1[k] - x0[k]) * (x1[k] - x0[k]);
            const double il = lat.edge_inv_l0[e], rt = std::sqrt(L2) * il;
            if (pot.reduced(rt, il) > edge_crack_threshold[e])
              W += lat.edge_a[e] * (pot.pair(rt, il).v - P1);
          }
      }
    // the three-body terms of the angles that hold such a bond
    const auto &topo = model::CellTopology::tetrahedron();
    for (const unsigned int c : cells_of_flagged(flagged, 1))
      {
        const int   g   = lat.cell_group[c];
        const auto &pot = pots_[g];
        double rt[6], threshold[6], xc[12], il[6];
        reduced_stretches(c, xs, rt);
        crack_thresholds(c, threshold);
        bool past[6], any = false;
        for (int e = 0; e < 6; ++e)
          any |= past[e] = rt[e] > threshold[e];
        if (!any)
          continue;
        lat.gather_cell(c, xs, xc, il);
        for (unsigned int t = 0; t < topo.angles().size(); ++t)
          {
            const auto &A = topo.angles()[t];
            if (!past[A.edge[0]] && !past[A.edge[1]])
              continue;
            double u[2][3], L[2];
            for (int k = 0; k < 2; ++k)
              {
                double n2 = 0.;
                for (int d = 0; d < 3; ++d)
                  {
                    u[k][d] = xc[3 * A.other[k] + d] - xc[3 * A.vertex + d];
                    n2 += u[k][d] * u[k][d];
                  }
                L[k] = std::sqrt(n2);
              }
            const double cosine =
              (u[0][0] * u[1][0] + u[0][1] * u[1][1] + u[0][2] * u[1][2]) /
              (L[0] * L[1]);
            W +=
              lat.cell_b[c] *
              model::NonlinearSW::angular(cosine, lat.cell_c0[12 * c + t]).v *
              pot.radial(L[0] * il[A.edge[0]], il[A.edge[0]]).v *
              pot.radial(L[1] * il[A.edge[1]], il[A.edge[1]]).v;
          }
      }
    return W;
  }

  double
  Lattice::take_watch_margin()
  {
    const double m       = scratch.watch_margin;
    scratch.watch_margin = std::numeric_limits<double>::infinity();
    // the staged passes append part by part: sorted, a recheck visits the
    // cells in the order a test of every edge would
    last_watch_out.swap(scratch.watch_out);
    scratch.watch_out.clear();
    std::sort(last_watch_out.begin(),
              last_watch_out.end(),
              [](const auto &a, const auto &b) { return a.edge < b.edge; });
    return m;
  }

  DistributedVector
  Lattice::lumped_mass() const
  {
    DistributedVector m   = dof_layout.make_distributed_vector();
    const auto       &lid = dof_layout.node_local_index();
    for (unsigned int c = 0; c < lat.n_cells(); ++c)
      for (unsigned int a = 0; a < 4; ++a)
        for (unsigned int k = 0; k < 3; ++k)
          m.local_element(lid[3 * lat.cell_nodes[4 * c + a] + k]) +=
            particle_mass[c];
    m.compress(VectorOperation::add);
    return m;
  }
} // namespace clbc::lattice
