#include <clbc/model/stable_time_step.h>
#include <clbc/model/stiffness_bounds.h>
#include <clbc/solvers/explicit_solver.h>
#include <clbc/solvers/scoped_timer.h>

#include <deal.II/base/mpi.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <limits>
#include <type_traits>
#include <variant>

namespace clbc::solvers
{
  using namespace dealii;


  ExplicitSolver::ExplicitSolver(lattice::Lattice          &lattice,
                                 const loads::DynamicLoads &loads,
                                 const double               dt)
    : lat(lattice)
    , loads(loads)
    , n_owned(lattice.layout().partitioner()->locally_owned_size())
    , dt(dt)
  {
    const auto &layout        = lat.layout();
    u                         = layout.make_distributed_vector();
    v                         = layout.make_distributed_vector();
    f                         = layout.make_distributed_vector();
    const DistributedVector m = lat.lumped_mass();
    mass.resize(n_owned);
    inv_mass.resize(n_owned);
    for (unsigned int l = 0; l < n_owned; ++l)
      {
        mass[l]     = m.local_element(l);
        inv_mass[l] = 1. / mass[l];
      }
    a.assign(n_owned, 0.);
    held_mask.resize(n_owned);
    for (unsigned int l = 0; l < n_owned; ++l)
      held_mask[l] = loads.is_prescribed()[l] ? 1 : 0;
    f_node.assign(layout.node_local_index().size(), 0.);
    for (const auto &p : loads.prescribed())
      work_dofs.push_back(p.local);
    for (const auto &d : loads.traction_dofs())
      work_dofs.push_back(d.local);
    work_u.assign(work_dofs.size(), 0.);
    work_force.assign(work_dofs.size(), 0.);
    load_at.assign(work_dofs.size(), 0.);
  }

  void
  ExplicitSolver::initialize()
  {
    materialize_kept();
    t       = 0.;
    n_steps = 0;
    u       = 0.;
    v       = 0.;
    loads.initial_velocity(v);
    loads.apply_prescribed(0., dt, u, v, false);
    u.update_ghost_values();
    compute_accelerations(true, false);
    work_local = 0.;
    for (unsigned int k = 0; k < work_dofs.size(); ++k)
      work_u[k] = u.local_element(work_dofs[k]);
  }

  void
  ExplicitSolver::compute_accelerations(const bool compute_energy,
                                        const bool ghosts_in_flight,
                                        const bool watch_trips)
  {
    using lattice::ForceStage;
    // The forces in the three stages of ForceStage, the ghost exchanges in
    // between: the import of u (when ghosts_in_flight: started by the
    // caller) is finished after the cells without ghost particles, and the
    // forces on the ghost particles travel back while the last cells run.
    const auto   &node_local = lat.layout().node_local_index();
    double *const fl         = f.begin();
    // f_node of the given particles into f's local entries (owned or ghost)
    const auto add_to_f = [&](const std::vector<unsigned int> &particles) {
      for (const unsigned int i : particles)
        for (unsigned int k = 3 * i; k < 3 * i + 3; ++k)
          fl[node_local[k]] += f_node[k];
    };
    {
      ScopedTimer timer{time_spent.forces};
      std::fill(f_node.begin(), f_node.end(), 0.);
      checked_rt_valid = false;
      if (ghosts_in_flight)
        lat.positions(u, x, false);
      else
        lat.positions(u, x);
      energy_local = lat.add_internal_forces(x.data(),
                                             f_node.data(),
                                             compute_energy,
                                             ForceStage::without_ghosts);
    }
    if (ghosts_in_flight)
      {
        {
          ScopedTimer timer{time_spent.communication};
          u.update_ghost_values_finish();
        }
        ScopedTimer timer{time_spent.forces};
        lat.positions(u, x, true);
      }
    {
      ScopedTimer timer{time_spent.forces};
      energy_local += lat.add_internal_forces(x.data(),
                                              f_node.data(),
                                              compute_energy,
                                              ForceStage::with_ghosts);
      f.zero_out_ghost_values();
      std::fill(f.begin(), f.end(), 0.);
      add_to_f(lat.ghost_particles());
    }
    {
      ScopedTimer timer{time_spent.communication};
      f.compress_start(0, VectorOperation::add);
    }
    {
      ScopedTimer timer{time_spent.forces};
      energy_local += lat.add_internal_forces(x.data(),
                                              f_node.data(),
                                              compute_energy,
                                              ForceStage::after_ghosts);
    }
    {
      ScopedTimer timer{time_spent.communication};
      f.compress_finish(VectorOperation::add);
    }
    {
      ScopedTimer timer{time_spent.forces};
      add_to_f(lat.owned_particles());
    }
    const auto &held = loads.prescribed();
    {
      ScopedTimer timer{time_spent.loads};
      loads.prescribed_accelerations(t, dt, load_at.data());
      loads.traction_forces(t, load_at.data() + held.size());
    }
    // the update, then the watch's trip (timed as the watch), then the
    // collective (as the update: a rank waiting for another counts it here)
    double sum = 0.;
    {
      ScopedTimer timer{time_spent.update};
      // the external forces and their work since the last step (trapezoidal):
      // reactions R = m a_prescribed - f_int at held DoFs, tractions elsewhere
      for (unsigned int k = 0; k < work_dofs.size(); ++k)
        {
          const unsigned int l = work_dofs[k];
          const double       F =
            k < held.size() ? mass[l] * load_at[k] - fl[l] : load_at[k];
          const double ul = u.local_element(l);
          if (n_steps > 0)
            work_local += 0.5 * (work_force[k] + F) * (ul - work_u[k]);
          work_force[k] = F;
          work_u[k]     = ul;
        }
      // a sum is finite only if every term is: accelerations, velocities (v
      // of the half step, finite if the whole step's are) and the work
      sum                               = work_local;
      const std::uint8_t *const held_dof = held_mask.data();
      const double *const       vv       = v.begin();
      const double *const       im       = inv_mass.data();
      double *const             av       = a.data();
      // (the sum in any order: only whether it is finite is read)
#pragma omp simd reduction(+ : sum)
      for (unsigned int l = 0; l < n_owned; ++l)
        {
          av[l] = held_dof[l] != 0 ? 0. : fl[l] * im[l];
          sum += av[l] + vv[l];
        }
      for (unsigned int k = held.size(); k < work_dofs.size(); ++k)
        {
          const unsigned int l = work_dofs[k];
          a[l] += work_force[k] * inv_mass[l];
          sum += a[l];
        }
    }
    // The stability watch's trip, after a step (watch_trips; not for the
    // energy of a state the watch has already judged): the cells of this
    // rank that left their windows get their bound now, so that the step's
    // one collective carries its verdict too (a rank that did not trip
    // checks no cell, as when every rank rechecked after a global trip).
    const double m       = lat.take_watch_margin();
    double       trip_w2 = 0.;
    unsigned int worst   = 0;
    if (watch_trips && !(m >= 0.) && lat.watch_armed())
      recheck_tripped_cells(4. / (dt * dt), watch_sensitivity, trip_w2, worst);
    // One collective per step, a minimum of three with the rank that has
    // it: the finite flag (every rank stops at the same step), the
    // watch's margin (NaN as -inf: a minimum would drop it) and the step
    // the rechecked cells allow.
    const MPI_Comm comm = lat.layout().communicator();
    const int      rank = Utilities::MPI::this_mpi_process(comm);
    struct
    {
      double value;
      int    rank;
    } r[3] = {{std::isfinite(sum) ? 1. : 0., rank},
              {std::isnan(m) ? -std::numeric_limits<double>::infinity() : m,
               rank},
              {local_step(trip_w2), rank}};
    {
      ScopedTimer timer{time_spent.update};
      MPI_Allreduce(MPI_IN_PLACE, r, 3, MPI_DOUBLE_INT, MPI_MINLOC, comm);
    }
    finite                = r[0].value == 1.;
    margin                = r[1].value;
    trip                  = StableStep();
    trip.dt               = r[2].value;
    trip.worst_rank       = r[2].rank;
    trip.worst_local_cell = worst;
  }

  void
  ExplicitSolver::keep_state()
  {
    ScopedTimer timer{time_spent.update};
    materialize_kept(); // (a keep_state() that no step() followed)
    // all but u, v and a now; those the next step() keeps as it reads
    // them (materialize_kept() if anything else comes first)
    copy_state(kept, false);
    kept.u.resize(n_owned);
    kept.v.resize(n_owned);
    kept.a.resize(n_owned);
    keep_pending = true;
  }

  void
  ExplicitSolver::materialize_kept()
  {
    if (!keep_pending)
      return;
    std::copy(u.begin(), u.begin() + n_owned, kept.u.begin());
    std::copy(v.begin(), v.begin() + n_owned, kept.v.begin());
    kept.a       = a;
    keep_pending = false;
  }

  void
  ExplicitSolver::copy_state(ExplicitState &s, const bool with_vectors) const
  {
    if (with_vectors)
      {
        s.u.assign(u.begin(), u.begin() + n_owned);
        s.v.assign(v.begin(), v.begin() + n_owned);
        s.a = a;
      }
    s.work_u       = work_u;
    s.work_force   = work_force;
    s.work_local   = work_local;
    s.energy_local = energy_local;
    s.dt           = dt;
    s.t            = t;
    s.n_steps      = n_steps;
  }

  void
  ExplicitSolver::roll_back()
  {
    AssertThrow(kept.u.size() == n_owned,
                ExcMessage("ExplicitSolver::roll_back without keep_state"));
    materialize_kept();
    set_state(kept);
  }

  void
  ExplicitSolver::step(const bool compute_energy)
  {
    {
      ScopedTimer   timer{time_spent.update};
      double *const uv = u.begin();
      double *const vv = v.begin();
      // held DoFs keep their u here; apply_prescribed moves them
      for (unsigned int k = 0; k < loads.prescribed().size(); ++k)
        work_u[k] = uv[work_dofs[k]];
      if (keep_pending)
        {
          // keep_state()'s u and v as the update reads them, its a by a
          // swap: compute_accelerations() writes every entry of a
          double *const ku = kept.u.data();
          double *const kv = kept.v.data();
          for (unsigned int l = 0; l < n_owned; ++l)
            {
              ku[l] = uv[l];
              kv[l] = vv[l];
              vv[l] += 0.5 * dt * a[l];
              uv[l] += dt * vv[l];
            }
          a.swap(kept.a);
          keep_pending = false;
        }
      else
        for (unsigned int l = 0; l < n_owned; ++l)
          {
            vv[l] += 0.5 * dt * a[l];
            uv[l] += dt * vv[l];
          }
      for (unsigned int k = 0; k < loads.prescribed().size(); ++k)
        uv[work_dofs[k]] = work_u[k];
      t += dt;
      ++n_steps;
    }
    {
      ScopedTimer timer{time_spent.loads};
      loads.apply_prescribed(t, dt, u, v, true);
    }
    {
      ScopedTimer timer{time_spent.communication};
      u.update_ghost_values_start();
    }
    compute_accelerations(compute_energy, true, true);
    ScopedTimer   timer{time_spent.update};
    double *const vv = v.begin();
    for (unsigned int l = 0; l < n_owned; ++l)
      vv[l] += 0.5 * dt * a[l];
  }

  ExplicitState
  ExplicitSolver::state() const
  {
    ExplicitState s;
    copy_state(s);
    return s;
  }

  void
  ExplicitSolver::set_state(const ExplicitState &s)
  {
    AssertThrow(s.u.size() == n_owned && s.v.size() == n_owned &&
                  s.a.size() == n_owned && s.work_u.size() == work_u.size() &&
                  s.work_force.size() == work_force.size(),
                ExcMessage("ExplicitSolver::set_state: the state is of "
                           "another lattice or other loads"));
    if (&s != &kept)
      materialize_kept();
    std::copy(s.u.begin(), s.u.end(), u.begin());
    std::copy(s.v.begin(), s.v.end(), v.begin());
    a            = s.a;
    work_u       = s.work_u;
    work_force   = s.work_force;
    work_local   = s.work_local;
    energy_local = s.energy_local;
    dt           = s.dt;
    t            = s.t;
    n_steps      = s.n_steps;
    finite           = true;
    checked_rt_valid = false;
    u.update_ghost_values();
    lat.positions(u, x);
  }

  DistributedVector
  ExplicitSolver::ghosted_velocity() const
  {
    DistributedVector w = v;
    w.update_ghost_values();
    return w;
  }

  double
  ExplicitSolver::kinetic_energy() const
  {
    const double *vv = v.begin();
    double        K  = 0.;
    for (unsigned int l = 0; l < n_owned; ++l)
      K += mass[l] * vv[l] * vv[l];
    return 0.5 * Utilities::MPI::sum(K, lat.layout().communicator());
  }

  double
  ExplicitSolver::strain_energy() const
  {
    return Utilities::MPI::sum(energy_local, lat.layout().communicator());
  }

  double
  ExplicitSolver::external_work() const
  {
    return Utilities::MPI::sum(work_local, lat.layout().communicator());
  }

  void
  ExplicitSolver::cell_omega2(const unsigned int *cells, const unsigned int n)
  {
    // the bounds batched (model::cell_stiffness_bounds, into cell_w2), then
    // over the particle masses
    const auto &A = lat.arrays();
    if (!bound_scratch)
      bound_scratch = std::make_unique<model::StiffnessBoundScratch>();
    // the full pass keeps its cells' rt for arm_watch (no second pass over
    // the bonds)
    if (cells == nullptr)
      checked_rt.resize(6 * n);
    std::visit(
      [&](const auto &pots) {
        model::cell_stiffness_bounds(pots.data(),
                                     A,
                                     x.data(),
                                     cells,
                                     n,
                                     cell_w2.data(),
                                     *bound_scratch,
                                     cells == nullptr ? checked_rt.data() :
                                                        nullptr);
      },
      lat.potentials());
    if (cells == nullptr)
      checked_rt_valid = true;
    const std::vector<double> &m = lat.cell_particle_mass();
    for (unsigned int i = 0; i < n; ++i)
      {
        const unsigned int c = cells != nullptr ? cells[i] : i;
        const double       w = cell_w2[c] / m[c];
        cell_w2[c] = std::isnan(w) ? std::numeric_limits<double>::infinity() : w;
      }
  }

  StableStep
  ExplicitSolver::stable_time_step(const bool locate)
  {
    ScopedTimer        timer{time_spent.stability};
    const unsigned int n_cells = lat.arrays().n_cells();
    cell_w2.resize(n_cells);
    cell_omega2(nullptr, n_cells);
    double       w2    = 0.;
    unsigned int worst = 0;
    for (unsigned int c = 0; c < n_cells; ++c)
      if (!(cell_w2[c] <= w2)) // NaN or larger
        w2 = cell_w2[c], worst = c;
    return reduce_stable_step(w2, worst, locate);
  }

  StableStep
  ExplicitSolver::reduce_stable_step(const double       w2,
                                     const unsigned int worst,
                                     const bool         locate_it) const
  {
    const MPI_Comm comm = lat.layout().communicator();
    // the smallest step and the (lowest) rank that has it, in one collective
    struct
    {
      double dt;
      int    rank;
    } local{local_step(w2),
            static_cast<int>(Utilities::MPI::this_mpi_process(comm))};
    MPI_Allreduce(MPI_IN_PLACE, &local, 1, MPI_DOUBLE_INT, MPI_MINLOC, comm);
    StableStep s;
    s.dt               = local.dt;
    s.worst_rank       = local.rank;
    s.worst_local_cell = worst;
    if (locate_it)
      locate(s);
    return s;
  }

  void
  ExplicitSolver::locate(StableStep &s) const
  {
    if (s.located)
      return;
    const auto    &A    = lat.arrays();
    const MPI_Comm comm = lat.layout().communicator();
    // the rank with the smallest step tells where it is
    std::vector<double> where(4, 0.);
    if (static_cast<int>(Utilities::MPI::this_mpi_process(comm)) ==
          s.worst_rank &&
        A.n_cells() > 0)
      {
        const unsigned int worst = s.worst_local_cell;
        for (int vtx = 0; vtx < 4; ++vtx)
          for (int k = 0; k < 3; ++k)
            where[k] += 0.25 * A.X[3 * A.cell_nodes[4 * worst + vtx] + k];
        where[3] = lat.group_material_ids()[A.cell_group[worst]];
      }
    where            = Utilities::MPI::broadcast(comm, where, s.worst_rank);
    s.worst_cell     = Point<3>(where[0], where[1], where[2]);
    s.worst_material = static_cast<unsigned int>(where[3]);
    s.located        = true;
  }

  namespace
  {
    // ln(allowed / w2) / S: how far an edge may move while the bound of its
    // cells (at most w2 now) stays below the allowed one; 0 where it is not
    // below. ln(allowed / w2) at most model::window_log_headroom_cap: S does
    // not hold in strong tension (and w2 = 0 would give no window at all)
    double
    window_halfwidth(const double allowed, const double w2, const double S)
    {
      return w2 < allowed ?
               std::min(std::log(allowed / w2),
                        model::window_log_headroom_cap) /
                 S :
               0.;
    }
  } // namespace

  void
  ExplicitSolver::set_cell_window(const unsigned int c,
                                  const double       omega2_allowed,
                                  const double       S)
  {
    lat.arrays().cell_stretches(c, x.data(), &cell_rt0[6 * c]);
    cell_delta[c] = window_halfwidth(omega2_allowed, cell_w2[c], S);
    set_bond_windows(c);
  }

  void
  ExplicitSolver::set_bond_windows(const unsigned int c)
  {
    const auto      &A   = lat.arrays();
    const double    *rt  = &cell_rt0[6 * c];
    const int *const e   = &A.cell_edges[6 * c];
    const double     r0  = group_r0[A.cell_group[c]];
    std::uint16_t    det = 0;
    // most cells checked have no bond past r0: no cut-offs read
    bool past = false;
    for (int j = 0; j < 6; ++j)
      past |= rt[j] >= r0;
    if (past)
      {
        double cut[6];
        for (int j = 0; j < 6; ++j)
          cut[j] = edge_cut[e[j]];
        const model::DetachedBonds d = model::detached_bonds(rt, cut, r0);
        det = static_cast<std::uint16_t>(d.free | (d.held << 8));
      }
    cell_detached[c] = det;
    for (unsigned int j = 0; j < 6; ++j)
      {
        BondWindow &w = slot_window[cell_slot[6 * c + j]];
        bond_window(c, j, e[j], det, w.lo, w.hi);
      }
  }

  void
  ExplicitSolver::set_edge_window(const unsigned int e)
  {
    // the intersection of its (local) cells' windows
    double      lo = -std::numeric_limits<double>::infinity(), hi = -lo;
    const auto &begin = lat.edge_cell_begin_offsets();
    for (unsigned int k = begin[e]; k < begin[e + 1]; ++k)
      {
        lo = std::max(lo, slot_window[k].lo);
        hi = std::min(hi, slot_window[k].hi);
      }
    lat.set_watch_window(e, lo, hi);
  }

  void
  ExplicitSolver::arm_watch(const double omega2_allowed, const double S)
  {
    ScopedTimer timer{time_spent.stability};
    watch_sensitivity = S;
    if (!(omega2_allowed > 0.))
      {
        lat.disarm_watch();
        return;
      }
    const auto        &A       = lat.arrays();
    const unsigned int n_cells = A.n_cells();
    AssertThrow(cell_w2.size() == n_cells,
                ExcMessage("arm_watch() needs the bounds of stable_time_step()"));
    prepare_watch();
    if (checked_rt_valid)
      {
        // the rt of stable_time_step() at this state: the same as
        // cell_stretches() would give (tested to 1e-15)
        std::copy(checked_rt.begin(), checked_rt.end(), cell_rt0.begin());
        for (unsigned int c = 0; c < n_cells; ++c)
          {
            cell_delta[c] = window_halfwidth(omega2_allowed, cell_w2[c], S);
            set_bond_windows(c);
          }
      }
    else
      for (unsigned int c = 0; c < n_cells; ++c)
        set_cell_window(c, omega2_allowed, S);
    lat.arm_watch();
    for (unsigned int e = 0; e < A.n_edges(); ++e)
      set_edge_window(e);
  }

  void
  ExplicitSolver::prepare_watch()
  {
    const auto        &A       = lat.arrays();
    const unsigned int n_cells = A.n_cells();
    if (cell_rt0.empty())
      {
        cell_rt0.resize(6 * n_cells);
        cell_delta.resize(n_cells);
        cell_detached.assign(n_cells, 0);
        // the cut-offs of each edge's group (edges are group-major)
        constexpr double inf = std::numeric_limits<double>::infinity();
        edge_cut.assign(A.n_edges(), inf);
        group_r0.assign(A.n_groups(), inf);
        const std::vector<unsigned int> &list = lat.edge_cell_edge_list();
        slot_window.resize(list.size());
        cell_slot.resize(6 * n_cells);
        for (unsigned int k = 0; k < list.size(); ++k)
          cell_slot[list[k]] = k;
        std::visit(
          [&](const auto &pots) {
            using Pot = typename std::decay_t<decltype(pots)>::value_type;
            if constexpr (Pot::has_radial_factor)
              {
                // a rank may hold no cell of the last groups (n_groups() is
                // the local count, pots the run's)
                const unsigned int n_groups =
                  std::min<unsigned int>(pots.size(), A.n_groups());
                for (unsigned int g = 0; g < n_groups; ++g)
                  {
                    group_r0[g] = pots[g].cutoff();
                    for (unsigned int e = A.group_edge_begin[g];
                         e < A.group_edge_begin[g + 1];
                         ++e)
                      edge_cut[e] =
                        std::max(pots[g].cutoff(A.edge_inv_l0[e]), group_r0[g]);
                  }
              }
          },
          lat.potentials());
        cell_seen.assign(n_cells, 0);
        edge_seen.assign(A.n_edges(), 0);
        checked.reserve(n_cells);
      }
  }

  WatchArrays
  ExplicitSolver::watch_arrays() const
  {
    if (!lat.watch_armed())
      return {};
    return {cell_w2, cell_rt0, cell_delta};
  }

  void
  ExplicitSolver::set_watch_arrays(const WatchArrays &w)
  {
    const auto        &A       = lat.arrays();
    const unsigned int n_cells = A.n_cells();
    if (w.w2.empty())
      {
        lat.disarm_watch();
        return;
      }
    AssertThrow(w.w2.size() == n_cells && w.rt0.size() == 6 * n_cells &&
                  w.delta.size() == n_cells,
                ExcMessage("ExplicitSolver::set_watch_arrays: of another "
                           "lattice"));
    prepare_watch();
    cell_w2    = w.w2;
    cell_rt0   = w.rt0;
    cell_delta = w.delta;
    for (unsigned int c = 0; c < n_cells; ++c)
      set_bond_windows(c);
    lat.arm_watch();
    for (unsigned int e = 0; e < A.n_edges(); ++e)
      set_edge_window(e);
  }

  double
  ExplicitSolver::local_step(const double w2)
  {
    return w2 > 0. ? 2. / std::sqrt(w2) : std::numeric_limits<double>::max();
  }

  void
  ExplicitSolver::recheck_tripped_cells(const double  omega2_allowed,
                                        const double  S,
                                        double       &w2,
                                        unsigned int &worst)
  {
    ScopedTimer timer{time_spent.stability};
    const auto &A = lat.arrays();
    w2            = 0.;
    worst         = 0;
    // the edges out of their windows at the step's edge pass (NaN: out),
    // then the cells of those edges that left their own window: each gets a
    // new bound and a window about its current lengths. A cell decides by
    // its own window, so the cells checked do not depend on the partition.
    checked.clear();
    const std::vector<unsigned int> &begin = lat.edge_cell_begin_offsets();
    const std::vector<unsigned int> &list  = lat.edge_cell_edge_list();
    for (const auto &out : lat.watch_out_edges())
      for (unsigned int k = begin[out.edge]; k < begin[out.edge + 1]; ++k)
        {
          // the cell's own window for this bond: the edge's is their
          // intersection, so a cell none of whose bonds is listed is inside
          const unsigned int c = list[k] / 6;
          if (cell_seen[c] != 0 ||
              (out.rt >= slot_window[k].lo && out.rt <= slot_window[k].hi))
            continue;
          cell_seen[c] = 1;
          checked.push_back(c);
          // its new window's centre (the old one lives on in slot_window)
          A.cell_stretches(c, x.data(), &cell_rt0[6 * c]);
        }
    cells_rechecked += checked.size();
    cell_omega2(checked.data(), checked.size());
    // the checked cells' windows about their current rt (as
    // set_cell_window), then each of their edges' once
    window_edges.clear();
    for (unsigned int i = 0; i < checked.size(); ++i)
      {
        const unsigned int c = checked[i];
        if (!(cell_w2[c] <= w2))
          w2 = cell_w2[c], worst = c;
        cell_delta[c] = window_halfwidth(omega2_allowed, cell_w2[c], S);
        set_bond_windows(c);
        for (int j = 0; j < 6; ++j)
          {
            const unsigned int e = A.cell_edges[6 * c + j];
            if (edge_seen[e] == 0)
              edge_seen[e] = 1, window_edges.push_back(e);
          }
      }
    for (const unsigned int e : window_edges)
      {
        set_edge_window(e);
        edge_seen[e] = 0;
      }
    for (const unsigned int c : checked)
      cell_seen[c] = 0;
  }

} // namespace clbc::solvers
