// Explicit central differences (velocity Verlet) with lumped mass on the
// lattice's flat arrays:
//   v(n+1/2) = v(n) + dt/2 a(n),  u(n+1) = u(n) + dt v(n+1/2),
//   a(n+1) = (f_int(u(n+1)) + f_ext(t(n+1))) / m,  v(n+1) = v(n+1/2) + dt/2
//   a(n+1)
// with the prescribed DoFs set from their functions of time. One ghost
// exchange of u and one of f per step, both built once and both overlapped
// with cells that do not need them (lattice::ForceStage). Knows nothing of
// cracks or files.
#ifndef clbc_solvers_explicit_solver_h
#define clbc_solvers_explicit_solver_h

#include <clbc/lattice/lattice.h>
#include <clbc/loads/dynamic_loads.h>
#include <clbc/model/stiffness_bounds.h>

#include <deal.II/base/point.h>

#include <algorithm>
#include <cstdint>
#include <limits>
#include <memory>
#include <vector>

namespace clbc::solvers
{
  using lattice::DistributedVector;

  /// Wall time (s, this rank) of the parts of a step; `loads`: evaluating
  /// the load functions (prescribed DoFs, their accelerations, tractions),
  /// not in `update`.
  struct ExplicitTimings
  {
    double forces = 0., communication = 0., update = 0., stability = 0.,
           loads = 0.;
  };

  /// The stable time step estimate and where it is set.
  struct StableStep
  {
    double           dt = 0.;    // 2 / omega_max (s)
    dealii::Point<3> worst_cell; // centroid of the cell with the largest bound
    unsigned int     worst_material = 0;
    /// Whether worst_cell and worst_material are set (ExplicitSolver::
    /// locate()); the rank and local cell that set dt.
    bool         located    = false;
    int          worst_rank = 0;
    unsigned int worst_local_cell = 0;
  };

  /// The whole integration state, for checkpoints: set_state(state())
  /// continues bit for bit. Owned entries in local order; the work arrays
  /// per external-work DoF, loads.prescribed() then loads.traction_dofs().
  struct ExplicitState
  {
    std::vector<double> u, v, a, work_u, work_force;
    double              work_local = 0., energy_local = 0., dt = 0., t = 0.;
    unsigned int        n_steps = 0;
  };

  /// The stability watch's per-cell state (ExplicitSolver::arm_watch), for
  /// checkpoints: each cell's omega^2 bound at its last check (1/s^2), its 6
  /// edges' rt then and its window's half-width. Empty: not armed.
  struct WatchArrays
  {
    std::vector<double> w2, rt0, delta;
  };

  class ExplicitSolver
  {
  public:
    /// Integrates with the fixed time step `dt` (s).
    ExplicitSolver(lattice::Lattice          &lattice,
                   const loads::DynamicLoads &loads,
                   double                     dt);

    /// Changes the time step (s); call initialize() after.
    void
    set_time_step(double new_dt)
    {
      dt = new_dt;
    }
    double
    time_step() const
    {
      return dt;
    }

    /// The state at t = 0: u = 0 but for prescribed displacements, v the
    /// initial velocity, and the forces and accelerations there.
    void
    initialize();

    /// One step t -> t + dt; with `compute_energy` the strain energy of the
    /// new state is evaluated too (a little more work: output steps only).
    void
    step(bool compute_energy);

    double
    time() const
    {
      return t;
    }
    unsigned int
    step_number() const
    {
      return n_steps;
    }

    /// Displacement with current ghosts, and velocity (owned entries).
    const DistributedVector &
    displacement() const
    {
      return u;
    }
    const DistributedVector &
    velocity() const
    {
      return v;
    }
    /// A copy of the velocity with its ghosts, for output.
    DistributedVector
    ghosted_velocity() const;

    /// Current positions X + u of the local particles (3 per particle).
    const std::vector<double> &
    positions() const
    {
      return x;
    }

    /// Evaluates the strain energy of the current state (when the last step
    /// did not).
    void
    update_strain_energy()
    {
      compute_accelerations(true, false);
    }

    /// Global energies (collective): kinetic 1/2 v.M.v, strain W - W(rest)
    /// of the last step computed with energy, and the work done on the body
    /// by the prescribed DoFs' reactions and the tractions since t = 0.
    double
    kinetic_energy() const;
    double
    strain_energy() const;
    double
    external_work() const;

    /// False when an acceleration, velocity or the external work of the last
    /// step was NaN or infinite on any rank (checked every step, in the
    /// step's one collective).
    bool
    state_is_finite() const
    {
      return finite;
    }

    /// The stable time step of the current state (collective): 2 / omega_max
    /// with omega_max^2 <= max over cells of (stiffness bound / particle mass).
    /// With `locate`, where (one more collective; locate() later does the
    /// same).
    StableStep
    stable_time_step(bool locate = true);
    /// Sets b's worst_cell and worst_material (collective; once).
    void
    locate(StableStep &b) const;

    /// Saves the current state in buffers of the solver (no allocation
    /// after the first call), for roll_back(): u, v and a as the next step()
    /// reads them, which spares their copies (by copies if set_state(),
    /// initialize() or roll_back() comes first).
    void
    keep_state();
    /// Returns to the state of the last keep_state() (its time step
    /// included).
    void
    roll_back();

    /// Arms the stability watch's per-step test from the cell bounds of the
    /// last stable_time_step() (at the current state): each cell's window is
    /// its edges' current rt +- delta, delta = ln(omega2_allowed / its
    /// omega2) / S, so that (by S) its bound cannot pass omega2_allowed
    /// (1/s^2) while its edges stay in the window; an edge's window is the
    /// intersection of its cells'. omega2_allowed <= 0 disarms.
    void
    arm_watch(double omega2_allowed, double sensitivity);
    /// After a step that tripped the test (on any rank): the step the cells
    /// that left their window allow (+inf if none on any rank), not located
    /// (locate()). The step itself gave those cells of each rank their
    /// bounds and windows about the new state, with omega2_allowed = (2 /
    /// dt)^2 of the step and the sensitivity of the last arm_watch(), and
    /// reduced the result in its one collective; the edges out of their
    /// windows come from its edge pass (Lattice::watch_out_edges).
    const StableStep &
    recheck_watch() const
    {
      return trip;
    }
    /// The sensitivity S (1 per unit rt) the trips' new windows take, as
    /// arm_watch() sets it (a restart with restored windows sets it here).
    void
    set_watch_sensitivity(const double S)
    {
      watch_sensitivity = S;
    }
    /// The watch's per-cell state, and its restoration (the edges' windows
    /// follow from it): a restart trips where the run would have.
    WatchArrays
    watch_arrays() const;
    void
    set_watch_arrays(const WatchArrays &w);

    /// Cells whose bound recheck_watch() evaluated, over all calls (this
    /// rank).
    unsigned long long
    n_cells_rechecked() const
    {
      return cells_rechecked;
    }
    /// The smallest margin of a bond to its window over all ranks at the
    /// last step (< 0: tripped; NaN: a length was not finite; +inf: disarmed).
    double
    watch_margin() const
    {
      return margin;
    }

    ExplicitState
    state() const;
    /// Restores a state() (of a run on the same lattice and loads): the
    /// ghosts and positions follow from u.
    void
    set_state(const ExplicitState &s);

    const ExplicitTimings &
    timings() const
    {
      return time_spent;
    }

  private:
    /// Forces and accelerations at the current u; `ghosts_in_flight`: u's
    /// ghost import was started and is finished in here.
    void
    compute_accelerations(bool compute_energy,
                          bool ghosts_in_flight,
                          bool watch_trips = false);

    lattice::Lattice          &lat;
    const loads::DynamicLoads &loads;
    unsigned int               n_owned;
    DistributedVector          u, v, f;
    std::vector<double>        inv_mass, mass, a;
    std::vector<std::uint8_t>  held_mask; // per owned DoF: prescribed (loads)
    std::vector<double>        x, f_node;
    // the external work: the DoFs where external forces act, their
    // displacement and force at the previous step
    std::vector<unsigned int> work_dofs;
    std::vector<double>       work_u, work_force;
    // per work DoF, the loads at the current t: a held DoF's prescribed
    // acceleration, a traction DoF's force
    std::vector<double>       load_at;
    double                    work_local   = 0.;
    double                    energy_local = 0.;
    double                    dt;
    double                    t       = 0.;
    unsigned int              n_steps = 0;
    bool                      finite  = true;
    double                    margin  = std::numeric_limits<double>::infinity();
    ExplicitState             kept; // keep_state()
    // keep_state() was called and u, v, a are not in `kept` yet: the next
    // step() puts them there as it reads them (no copy of its own)
    bool keep_pending = false;
    /// Completes a pending keep_state() by copies (before anything but
    /// step() changes u, v or a).
    void
    materialize_kept();
    // The stability watch: each cell's omega^2 bound at its last check, the
    // rt of its 6 edges then and the half-width of its window, its bonds
    // detached then (model::detached_bonds: free in the low byte, held in the
    // high), the cut-offs (a free bond stays past its edge's edge_cut, a held
    // one past its group's group_r0; +inf where the potential has none), and
    // the cells seen and checked in a recheck.
    std::vector<double>        cell_w2, cell_rt0, cell_delta;
    std::vector<std::uint16_t> cell_detached;
    std::vector<double>        edge_cut, group_r0;
    // Each cell's bond windows (bond_window) where its edges' lists of
    // cells have them (Lattice::edge_cell_edge_list(): slot k is bond
    // list[k] % 6 of cell list[k] / 6), and each cell's 6 slots: an edge's
    // window is a pass over contiguous slots, and a trip finds the cells
    // that left theirs from the tripped edges' rt alone.
    struct BondWindow
    {
      double lo, hi;
    };
    std::vector<BondWindow>    slot_window;
    std::vector<unsigned int>  cell_slot; // 6 per cell
    std::vector<unsigned char> cell_seen, edge_seen;
    std::vector<unsigned int>  checked, window_edges;
    unsigned long long         cells_rechecked = 0;
    /// The bounds of cells[0 .. n - 1] (nullptr: cells 0 .. n - 1) at the
    /// current positions over their particle mass into cell_w2 (1/s^2; +inf
    /// for NaN), batched.
    void
    cell_omega2(const unsigned int *cells, unsigned int n);
    std::unique_ptr<model::StiffnessBoundScratch> bound_scratch;
    /// The cells' rt at the last stable_time_step(), while x is unchanged
    /// since (arm_watch's window centres).
    std::vector<double> checked_rt;
    bool                checked_rt_valid = false;
    /// The state into s (its vectors reused); without `with_vectors` all
    /// but u, v and a.
    void
    copy_state(ExplicitState &s, bool with_vectors = true) const;
    /// Cell c's window from the current positions and its cell_w2; edge e's
    /// window, the intersection of its cells'.
    void
    set_cell_window(unsigned int c, double omega2_allowed, double sensitivity);
    void
    set_edge_window(unsigned int e);
    /// Cell c's detached bonds from its cell_rt0 and its 6 bond windows
    /// into slot_window (after its cell_rt0 and cell_delta are set).
    void
    set_bond_windows(unsigned int c);
    /// Bond j (edge e) of cell c's window [lo, hi] of rt, with d the cell's
    /// cell_detached: its rt at the check +- cell_delta, or [edge_cut, any
    /// finite length] for a free bond, lo at least group_r0 for a held one.
    void
    bond_window(const unsigned int c,
                const unsigned int j,
                const unsigned int e,
                const unsigned int d,
                double            &lo,
                double            &hi) const
    {
      if ((d >> j) & 1u)
        {
          // the largest finite length: an infinite one trips (its bound is
          // +inf)
          lo = edge_cut[e];
          hi = std::numeric_limits<double>::max();
          return;
        }
      const double r0 = cell_rt0[6 * c + j];
      lo              = r0 - cell_delta[c];
      hi              = r0 + cell_delta[c];
      if ((d >> (8 + j)) & 1u)
        lo = std::max(lo, group_r0[lat.arrays().cell_group[c]]);
    }
    /// The watch's work arrays, once (each edge's cells come from
    /// Lattice::edge_cell_edge_list()).
    void
    prepare_watch();
    /// The bounds of this rank's cells that left their windows (from the
    /// edges the edge pass found out of theirs), their windows set again:
    /// the largest omega^2 (w2, at cell `worst`; 0 if none).
    void
    recheck_tripped_cells(double        omega2_allowed,
                          double        sensitivity,
                          double       &w2,
                          unsigned int &worst);
    /// 2 / sqrt(w2), the largest double for w2 = 0.
    static double
    local_step(double w2);
    double     watch_sensitivity = 0.; // S of the last arm_watch()
    StableStep trip;                   // recheck_watch()
    /// The smallest step over all ranks from the local largest omega^2 (w2
    /// at cell `worst`), one collective; where only with `locate`.
    StableStep
    reduce_stable_step(double w2, unsigned int worst, bool locate) const;
    ExplicitTimings           time_spent;
  };
} // namespace clbc::solvers

#endif
