// The loads of a dynamic run mapped onto the locally owned DoFs: prescribed
// displacements and velocities (muParser functions of x, y, z, t), tractions
// as consistent nodal forces, and the initial velocity. Built once; each step
// evaluates a function that names none of x, y, z once per item, the others
// at each DoF they act on.
#ifndef clbc_loads_dynamic_loads_h
#define clbc_loads_dynamic_loads_h

#include <clbc/lattice/dof_layout.h>
#include <clbc/loads/load_parameters.h>

#include <deal.II/base/function_parser.h>

#include <functional>
#include <memory>
#include <string>
#include <vector>

namespace clbc::loads
{
  using lattice::DistributedVector;
  using lattice::global_dof_index;

  /// Whether a muParser expression names x, y or z as a whole identifier
  /// (else its value is the same at every point): 'exp(t)' does not.
  bool
  depends_on_position(const std::string &expression);

  class DynamicLoads
  {
  public:
    /// Maps each item of `prm` onto DoFs. `dofs_of(target, component,
    /// entry)` returns the locally relevant DoFs of a target (throwing naming
    /// the entry if no rank has any). Throws on every rank alike if a DoF is
    /// prescribed twice, or if a load is NaN or infinite at a time in
    /// [0, 'Time/End time'] at one of its targets (check_finite()).
    DynamicLoads(
      const LoadParameters     &prm,
      const lattice::DofLayout &layout,
      const std::function<std::vector<global_dof_index>(const Target &,
                                                        unsigned int,
                                                        const std::string &)>
        &dofs_of);

    /// A prescribed DoF (locally owned), by its local index in a
    /// distributed vector.
    struct Prescribed
    {
      unsigned int     local;
      unsigned int     item; // index into the functions
      bool             is_velocity;
      dealii::Point<3> position;
    };
    const std::vector<Prescribed> &
    prescribed() const
    {
      return held;
    }

    /// Sets the prescribed DoFs of u and v at time t: displacement items
    /// u = g(t), v = (g(t + dt) - g(t - dt)) / 2dt; velocity items v = h(t)
    /// and, when `advance` (the central-difference update from t - dt), u
    /// advanced by dt h(t - dt / 2).
    void
    apply_prescribed(double             t,
                     double             dt,
                     DistributedVector &u,
                     DistributedVector &v,
                     bool               advance) const;

    /// The prescribed acceleration of each held DoF at t (m/s^2), by central
    /// differences of its velocity: for the reaction's power.
    double
    prescribed_acceleration(const Prescribed &p, double t, double dt) const;
    /// The same for all held DoFs: a[k] for prescribed()[k].
    void
    prescribed_accelerations(double t, double dt, double *a) const;

    /// An owned DoF carrying traction: its share of the loaded area.
    struct TractionDof
    {
      unsigned int     local;
      unsigned int     item;
      double           area; // m^2, a third of each adjacent triangle's
      dealii::Point<3> position;
    };
    const std::vector<TractionDof> &
    traction_dofs() const
    {
      return tractions;
    }
    /// The nodal force of a traction DoF at time t (N).
    double
    traction_force(const TractionDof &d, double t) const
    {
      return d.area * value(d.item, d.position, t);
    }
    /// The same for all traction DoFs: F[k] for traction_dofs()[k].
    void
    traction_forces(double t, double *F) const;

    /// The initial velocity at the owned DoFs (prescribed DoFs excluded).
    void
    initial_velocity(DistributedVector &v) const;

    /// Per owned local index: true where the DoF is prescribed.
    const std::vector<bool> &
    is_prescribed() const
    {
      return held_mask;
    }

    /// Per traction item: the loaded boundary area (m^2, all ranks), the sum
    /// of the per-DoF shares of its first component.
    std::vector<double> traction_area;

    /// Global count of prescribed DoFs and of traction DoFs.
    unsigned int n_prescribed_global = 0, n_traction_global = 0;

  private:
    /// The load function `item` at p and t; before t = 0 (the first step's
    /// central differences) a one-sided stand-in from t >= 0 (see the .cc).
    double
    value(unsigned int item, const dealii::Point<3> &p, double t) const;
    /// The prescribed acceleration of item `item` at p (see
    /// prescribed_acceleration()).
    double
    acceleration(unsigned int            item,
                 bool                    is_velocity,
                 const dealii::Point<3> &p,
                 double                  t,
                 double                  dt) const;
    /// Collective: throws Agreed<std::invalid_argument> naming the entry,
    /// item, time and point if a load function is not finite at a sample of
    /// [0, end_time] at its targets, or the initial velocity at t = 0.
    void
    check_finite(double             end_time,
                 const std::string &initial_velocity,
                 MPI_Comm           comm) const;
    /// 'Loads/Traction layers': n passes of nodal shares to the vertices of
    /// each node's cells, by cell volume; the sum of the shares is kept.
    void
    spread_over_layers(DistributedVector &a, unsigned int n_layers) const;

    const lattice::DofLayout                               &layout;
    std::vector<std::unique_ptr<dealii::FunctionParser<3>>> functions;
    // per function: its expression, entry path and item text, for messages
    std::vector<std::string> function_expression, function_entry, function_item;
    // per function: its DoFs, [begin, end) in held (prescribed items) or in
    // tractions (traction items), and whether it names none of x, y, z (then
    // it is evaluated once per step for all of them)
    std::vector<unsigned int> function_begin, function_end;
    std::vector<bool>         function_uniform;
    unsigned int              n_prescribed_functions = 0;
    // flat copies of held and tractions for the per-step loops
    std::vector<unsigned int>                               held_local;
    std::vector<double>                                     traction_dof_area;
    std::vector<Prescribed>                                 held;
    std::vector<bool>                                       held_mask;
    std::vector<TractionDof>                                tractions;
    std::unique_ptr<dealii::FunctionParser<3>>              v0;
    std::vector<dealii::Point<3>> owned_position; // per owned local index
    std::vector<unsigned char>    owned_component;
  };
} // namespace clbc::loads

#endif
