// The lattice on the mesh: per-cell and per-edge flat arrays (the model's
// TetLattice) with the cells' materials, calibrated constants and lumped
// masses, and the internal forces on them. The hot loops never touch the
// triangulation again.
#ifndef clbc_lattice_lattice_h
#define clbc_lattice_lattice_h

#include <clbc/lattice/dof_layout.h>
#include <clbc/lattice/material_parameters.h>
#include <clbc/model/force_loop.h>
#include <clbc/model/potential.h>

#include <cstdint>
#include <variant>
#include <vector>

namespace clbc::lattice
{
  /// One potential per material group; one potential type for all.
  using Potentials =
    std::variant<std::vector<model::NonlinearSW>, std::vector<model::LinearSW>>;

  /// The three stages of a force evaluation overlapped with the ghost
  /// exchange, in this order: the cells and bonds without a ghost particle
  /// (a first half of the cells: while the ghosts' positions travel), those
  /// with one (once they have arrived), the other half of the cells (while
  /// the forces on the ghosts travel back).
  enum class ForceStage
  {
    without_ghosts = 0,
    with_ghosts    = 1,
    after_ghosts   = 2
  };

  class Lattice
  {
  public:
    /// `mesh_material_ids`: the distinct material ids of the whole mesh.
    Lattice(const DofLayout                 &layout,
            const MaterialParameters        &materials,
            const std::vector<unsigned int> &mesh_material_ids);

    const DofLayout &
    layout() const
    {
      return dof_layout;
    }
    const model::TetLattice &
    arrays() const
    {
      return lat;
    }
    const Potentials &
    potentials() const
    {
      return pots;
    }
    /// Constants per material group (cell c is of group
    /// arrays().cell_group[c]).
    const std::vector<MaterialConstants> &
    materials() const
    {
      return groups;
    }
    /// The mesh material id of each group.
    const std::vector<unsigned int> &
    group_material_ids() const
    {
      return group_ids;
    }
    /// Per flat cell: the deal.II active cell index, reference volume |V|.
    const std::vector<unsigned int> &
    cell_active_index() const
    {
      return active_index;
    }
    const std::vector<double> &
    cell_volume() const
    {
      return volume;
    }
    /// Per flat cell: the mass rho V / 4 it gives each of its particles (kg).
    const std::vector<double> &
    cell_particle_mass() const
    {
      return particle_mass;
    }

    /// Current positions x = X + u (3 per particle) from a ghosted vector.
    void
    positions(const Vector &u_ghosted, std::vector<double> &x) const;
    void
    positions(const DistributedVector &u_ghosted, std::vector<double> &x) const;

    /// The positions of the particles owned by this rank (or of the ghost
    /// particles only): x = X + u there, the rest of x untouched.
    void
    positions(const DistributedVector &u,
              std::vector<double>     &x,
              bool                     ghost_particles) const;

    /// Adds the internal forces -dW/dx at positions x (3 per particle) to f.
    /// Returns the strain energy W - W(rest) of the local cells (J) when
    /// `compute_energy`, else 0.
    double
    add_internal_forces(const double *x, double *f, bool compute_energy);
    /// The same in stages (all three, in order, give the above): each stage
    /// reads only the positions it needs (without_ghosts: no ghost
    /// particle's) and, after with_ghosts, the forces on the ghost particles
    /// are complete.
    double
    add_internal_forces(const double *x,
                        double       *f,
                        bool          compute_energy,
                        ForceStage    stage);

    /// The stretches rt' of cell c's 6 bonds (cell_edges order) that its
    /// material's law sees at positions x: rt = L / l0 but past the force
    /// peak of a 'fracture energy' law (model::PostPeakStretch), where rt' is
    /// compared with crack_thresholds() and the cut-off r0 so that the crack
    /// bookkeeping follows the law.
    void
    reduced_stretches(unsigned int c, const double *x, double *rt) const;
    /// The over-stretch thresholds in rt' of cell c's 6 bonds (cell_edges
    /// order): a bond is over-stretched (the crack bookkeeping, energy.csv's
    /// `fracture`, the cell field) when its rt' exceeds its threshold, and
    /// broken at rt' >= r0. Paper mode: 1 + 10 eps_t (paper Eq. 39), the
    /// same on every bond; 'fracture energy' mode: rt' at the post-peak
    /// opening 2 G_f / f_t, the same opening on every bond
    /// (model::crack_threshold, doc/theory.md §10).
    void
    crack_thresholds(unsigned int c, double *threshold) const
    {
      for (int e = 0; e < 6; ++e)
        threshold[e] = edge_crack_threshold[lat.cell_edges[6 * c + e]];
    }

    /// A cheap superset of the bonds past their crack threshold at
    /// positions x: flags[e] = 1 for every edge whose squared length is
    /// above a bound a relative 1e-6 under its threshold's (no square root,
    /// no law); every bond past its threshold is flagged. A cell with fewer
    /// than k flagged bonds has fewer than k bonds past their thresholds,
    /// so a scan needs reduced_stretches() only on cells with enough flags.
    void
    flag_crack_candidates(const double              *x,
                          std::vector<std::uint8_t> &flags) const;
    /// The same superset as a list of edges in increasing order: the one
    /// the last force evaluation's edge passes made (no pass of its own)
    /// when x is the array it read, no positions() came since and the
    /// listing was on (list_crack_candidates), else from
    /// flag_crack_candidates(). The array is known by its address: a caller
    /// that changes its own x in place after an evaluation must not ask
    /// with it (the lattice's positions() calls mark the list stale). Valid
    /// until the next call.
    const std::vector<unsigned int> &
    crack_candidate_edges(const double *x) const;
    /// The cells with at least `min_flagged` of their 6 bonds in
    /// crack_candidate_edges(x), in increasing order: a superset of the cells
    /// with that many bonds past their thresholds. Valid until the next call.
    const std::vector<unsigned int> &
    crack_candidate_cells(const double *x, unsigned int min_flagged) const;
    /// Whether the force evaluations list the crack candidates (off by
    /// default): the time loop turns it on for the steps the crack
    /// bookkeeping or the series look at, and off for the others (8 bytes
    /// per edge less to read); without the list the candidates take a pass
    /// of their own.
    void
    list_crack_candidates(const bool on)
    {
      scratch.list_flagged = on;
    }
    /// The number of cell c's 6 bonds that flags (flag_crack_candidates) marks.
    unsigned int
    n_flagged_bonds(const unsigned int               c,
                    const std::vector<std::uint8_t> &flags) const
    {
      const int *e = &lat.cell_edges[6 * c];
      return flags[e[0]] + flags[e[1]] + flags[e[2]] + flags[e[3]] +
             flags[e[4]] + flags[e[5]];
    }

    /// The energy the cracks hold (J, this rank's cells; summed over ranks
    /// it is energy.csv's `fracture`): the two-body terms of the bonds past
    /// their over-stretch threshold (broken or not) and the three-body terms
    /// of the angles that hold such a bond, each from its value at rest
    /// (doc/theory.md section 10). 0 for the linear potential.
    double
    fracture_energy(const double *x) const;

    /// The smallest post-peak stretch s over all ranks' bonds of group g
    /// (+inf without bonds of g, 1 in paper mode).
    double
    min_stretch_scale(unsigned int g) const;

    /// How well the mesh's bonds of a 'fracture energy' group take G_f, over
    /// all ranks (zeros in paper mode): the bonds that soften faster from the
    /// peak itself (s1 < 1, model::tail_share_bond_length), those too long
    /// for their share (s1 = s2 at the floor model::min_post_peak_stretch)
    /// and the cells' energy excess (model::cell_energy_excess).
    struct FractureLawFit
    {
      unsigned long long bonds = 0, peak_softened_bonds = 0, clamped_bonds = 0,
                         cells = 0;
      double max_cell_excess = 0., mean_cell_excess = 0.;
    };
    const FractureLawFit &
    fracture_law_fit(unsigned int g) const;

    /// Each edge's cell-edges 6 c + k (cell c's bond k is the edge), in
    /// increasing order: those of edge e are edge_cell_edges()[i] for i in
    /// [edge_cell_begin()[e], edge_cell_begin()[e + 1]).
    const std::vector<unsigned int> &
    edge_cell_begin_offsets() const
    {
      return edge_cell_begin;
    }
    const std::vector<unsigned int> &
    edge_cell_edge_list() const
    {
      return edge_cell_edges;
    }

    /// The particles owned by this rank and the others (ghosts).
    const std::vector<unsigned int> &
    owned_particles() const
    {
      return owned_nodes;
    }
    const std::vector<unsigned int> &
    ghost_particles() const
    {
      return ghost_nodes;
    }

    /// gradient = dW/du over the locally owned cells, summed over ranks (the
    /// static solver's residual). Returns the global strain energy when
    /// asked.
    double
    gradient(const Vector &u_ghosted,
             Vector       &gradient,
             bool          compute_energy = false);

    /// The lumped mass of each DoF (kg): rho V / 4 from each cell of its
    /// particle, summed over ranks (owned entries valid).
    DistributedVector
    lumped_mass() const;

    /// The stability watch's per-edge windows of rt = L / l0
    /// (model::TetLattice::edge_watch_lo, edge_watch_hi; solvers::
    /// StabilityWatch): the force passes keep the smallest margin of an edge
    /// to its window. disarm_watch() empties them.
    void
    arm_watch()
    {
      lat.edge_watch_lo.resize(lat.n_edges());
      lat.edge_watch_hi.resize(lat.n_edges());
    }
    void
    disarm_watch()
    {
      lat.edge_watch_lo.clear();
      lat.edge_watch_hi.clear();
      scratch.watch_out.clear();
      last_watch_out.clear();
    }
    bool
    watch_armed() const
    {
      return !lat.edge_watch_lo.empty();
    }
    void
    set_watch_window(const unsigned int edge, const double lo, const double hi)
    {
      lat.edge_watch_lo[edge] = lo;
      lat.edge_watch_hi[edge] = hi;
    }
    double
    watch_window_lo(const unsigned int edge) const
    {
      return lat.edge_watch_lo[edge];
    }
    double
    watch_window_hi(const unsigned int edge) const
    {
      return lat.edge_watch_hi[edge];
    }

    /// The smallest margin of an edge to its window over the edges evaluated
    /// since the last call (this rank; +inf if none or disarmed, NaN if a
    /// length was NaN), and a reset.
    double
    take_watch_margin();
    /// The edges that were out of their windows (or NaN) in the evaluations
    /// the last take_watch_margin() covered, with their rt, in increasing
    /// order of edge: where a trip's recheck starts (no second test of every
    /// edge).
    const std::vector<model::EdgeScratch::WatchOut> &
    watch_out_edges() const
    {
      return last_watch_out;
    }

  private:
    /// min_scale, law_fit, and the refusal of a cell too large for its
    /// fracture law (collective).
    void
    check_fracture_law_fit();
    /// edge_crack_threshold from the groups' laws.
    void
    set_crack_thresholds();

    const DofLayout               &dof_layout;
    Potentials                     pots;
    std::vector<MaterialConstants> groups;
    std::vector<unsigned int>      group_ids;
    model::TetLattice              lat;
    model::EdgeScratch             scratch;
    std::vector<unsigned int>      active_index;
    std::vector<double>            volume, particle_mass;
    std::vector<double>            edge_crack_threshold; // rt', per edge
    // the crack candidates: the edge passes' list of the last force
    // evaluation (at flagged_x, while no positions() came since), each
    // edge's cells, and scratch of the candidate queries
    mutable std::vector<unsigned int> flagged_edges;
    const double                     *flagged_x      = nullptr;
    mutable bool                      flagged_fresh  = false;
    mutable bool                      flagged_sorted = false;
    std::vector<unsigned int>         edge_cell_begin, edge_cell_edges;
    mutable std::vector<std::uint8_t> edge_flags, cell_flag_count;
    mutable std::vector<unsigned int> own_candidates, candidate_cells;
    /// After a whole force evaluation at xs: its list (sorted when asked).
    void
    finish_flagged(const double *xs);
    /// The cells with at least min_flagged of their bonds in `edges`, in
    /// increasing order (into candidate_cells).
    const std::vector<unsigned int> &
    cells_of_flagged(const std::vector<unsigned int> &edges,
                     unsigned int                     min_flagged) const;
    std::vector<double> min_scale;           // per group, all ranks
    std::vector<FractureLawFit> law_fit;     // per group, all ranks
    std::vector<unsigned int>   owned_nodes, ghost_nodes;
    std::vector<model::EdgeScratch::WatchOut>
                                last_watch_out; // watch_out_edges()
    std::vector<double>         x, f; // scratch of gradient()
    // scatter of gradient(): DoFs owned elsewhere
    std::vector<global_dof_index> ghost_dofs;
    std::vector<unsigned int>     ghost_entries;
    std::vector<double>           ghost_values;
  };
} // namespace clbc::lattice

#endif
