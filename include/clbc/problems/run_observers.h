// The observers of a dynamic run (run_observer.h), one class and source file
// each (source/problems/):
//   CrackObserver        crack_observer.cc: the crack tracker, crack.csv,
//                        roughness.csv ('Fracture' entries)
//   EnergyBalance        energy_balance.cc: energy.csv, K + U - K0 - U0 -
//                        W_ext, 'Time/Max energy growth'
//   ProbeSeries          probe_series.cc: probes.csv ('Output/Probe points')
//   FieldOutputObserver  field_output_observer.cc: solution and crack-surface
//                        output ('Output/VTU interval', 'Output time interval')
//   ProgressReport       progress_report.cc: the progress lines
//                        ('Output/Progress interval')
//   CheckpointObserver   checkpoint_observer.cc: checkpoints and stop signals
//                        ('Checkpoint' entries), the others' parts gathered
// Each keeps its own part of the state, checkpoint and summary.json, and is
// tested alone (tests/problems/test_run_observers.cc).
#ifndef clbc_problems_run_observers_h
#define clbc_problems_run_observers_h

#include <clbc/fracture/crack_tracker.h>
#include <clbc/io/crack_surface_output.h>
#include <clbc/io/csv_series.h>
#include <clbc/io/field_output.h>
#include <clbc/io/checkpoint_parameters.h>
#include <clbc/io/output_parameters.h>
#include <clbc/io/stop_signals.h>
#include <clbc/problems/run_observer.h>
#include <clbc/solvers/stability_watch.h>

#include <deal.II/base/conditional_ostream.h>

#include <chrono>
#include <memory>

namespace clbc::problems
{
  /// The crack bookkeeping: observes every 'Fracture/Check interval' steps
  /// and at series and output steps; a row of crack.csv at series steps and
  /// whenever the crack area changed; roughness.csv and the crack keys at the
  /// end.
  class CrackObserver : public RunObserver
  {
  public:
    CrackObserver(const lattice::Lattice             &lattice,
                  const fracture::FractureParameters &prm,
                  const std::string                  &directory,
                  double                              rayleigh_wave_speed,
                  MPI_Comm                            comm);
    const fracture::CrackTracker &
    tracker() const
    {
      return crack;
    }
    /// Whether observe() scans for cracks at `step` (every 'Check
    /// interval' steps, and at series and output steps).
    bool
    scans(const unsigned int step, const bool series, const bool output) const
    {
      return step % check_interval == 0 || series || output;
    }
    std::string
    observe(const StepState &state) override;
    void
    write_files() override;
    void
    save(CheckpointData &d) const override;
    void
    restore(const CheckpointData &d, bool same_partition) override;
    void
    finish(const solvers::ExplicitSolver &solver, io::Json &results) override;

  private:
    void
    row(double t);

    fracture::CrackTracker crack;
    io::CsvSeries          csv;
    std::string            directory;
    double                 thickness, c_R;
    unsigned int           check_interval;
    MPI_Comm               comm;
    double                 last_row_area = -1.;
  };

  /// The energy balance: a row of energy.csv at series steps; the run stops
  /// when the residual is positive and above 'Time/Max energy growth' of its
  /// scale (energy created: an instability).
  class EnergyBalance : public RunObserver
  {
  public:
    /// K0 and U0 from the solver's current (initial) state (collective);
    /// the crack area for fracture_energy_per_area from `crack`.
    EnergyBalance(const lattice::Lattice          &lattice,
                  const fracture::CrackTracker    &crack,
                  const solvers::ExplicitSolver   &solver,
                  double                           max_energy_growth,
                  const std::string               &directory,
                  MPI_Comm                         comm);
    std::string
    observe(const StepState &state) override;
    void
    write_files() override;
    void
    save(CheckpointData &d) const override;
    void
    restore(const CheckpointData &d, bool same_partition) override;
    void
    finish(const solvers::ExplicitSolver &solver, io::Json &results) override;

  private:
    const lattice::Lattice       &lattice;
    const fracture::CrackTracker &crack;
    io::CsvSeries                 csv;
    double                        max_growth;
    MPI_Comm                      comm;
    double                        K0, U0, energy_floor;
    double                        fracture = 0.; // J, at the last series row
    double        max_relative_residual = 0., max_work = 0.;
  };

  /// Displacements at 'Output/Probe points' (the owner of the nearest
  /// vertex records it), a row of probes.csv at series steps.
  class ProbeSeries : public RunObserver
  {
  public:
    ProbeSeries(const lattice::DofLayout          &layout,
                const std::vector<dealii::Point<3>> &points,
                const std::string                   &directory,
                MPI_Comm                             comm);
    std::string
    observe(const StepState &state) override;
    void
    write_files() override;
    void
    save(CheckpointData &d) const override;
    void
    restore(const CheckpointData &d, bool same_partition) override;

  private:
    std::vector<int> local; // per probe and component, -1 elsewhere
    io::CsvSeries    csv;
    MPI_Comm         comm;
  };

  /// The solution and crack-surface output (VTU/PVTU/PVD or HDF5/XDMF) at
  /// 'Output/VTU interval' steps or every 'Output time interval'.
  class FieldOutputObserver : public RunObserver
  {
  public:
    FieldOutputObserver(const lattice::Lattice       &lattice,
                        const fracture::CrackTracker &tracker,
                        const io::OutputParameters   &prm,
                        MPI_Comm                      comm);
    /// Whether the step to `next`, ending at t_next, is an output step.
    bool
    due(unsigned int next, double t_next, bool last) const;
    unsigned int
    last_output_step() const
    {
      return last_step;
    }
    bool
    wrote() const
    {
      return wrote_now;
    }
    std::string
    observe(const StepState &state) override;
    void
    save(CheckpointData &d) const override;
    void
    restore(const CheckpointData &d, bool same_partition) override;
    void
    finish(const solvers::ExplicitSolver &solver, io::Json &results) override;

  private:
    const lattice::Lattice                 &lattice;
    const fracture::CrackTracker           &tracker;
    const io::OutputParameters             &prm;
    std::unique_ptr<io::FieldOutput>        vtu;
    std::unique_ptr<io::CrackSurfaceOutput> crack_vtu;
    unsigned int                            vtu_steps;
    double       next_output_time = 0.;
    unsigned int n_outputs = 0, last_step = 0;
    bool         wrote_now = false;
  };

  /// A progress line every 'Output/Progress interval' s of rank 0's wall
  /// clock (at series steps, all ranks alike) and at the last step.
  class ProgressReport : public RunObserver
  {
  public:
    ProgressReport(dealii::ConditionalOStream   &log,
                   const fracture::CrackTracker &tracker,
                   double                        interval,
                   double                        n_cells,
                   double                        end_time,
                   const solvers::StabilityWatch &watch,
                   MPI_Comm                      comm);
    /// The time loop starts at this step and time (its first rates count
    /// from here).
    void
    start(unsigned int step, double t);
    /// Whether observe() printed a line (the series files are then written).
    bool
    printed() const
    {
      return printed_now;
    }
    std::string
    observe(const StepState &state) override;

  private:
    using Clock = std::chrono::steady_clock;
    dealii::ConditionalOStream   &log;
    const fracture::CrackTracker &tracker;
    const solvers::StabilityWatch &watch;
    double                        interval, n_cells, t_end;
    MPI_Comm                      comm;
    Clock::time_point             last_clock;
    unsigned int                  last_step;
    double                        last_t;
    bool                          printed_now = false;
  };

  /// Checkpoints every 'Checkpoint/Every steps', every 'Every wall seconds'
  /// (rank 0's clock decides) and at a stop signal to any rank (one
  /// collective per step tells every rank); a signal stops the run there.
  /// The state is the solver's, the watch's, the loop's and every other
  /// observer's part (RunObserver::save): observe it last.
  class CheckpointObserver : public RunObserver
  {
  public:
    CheckpointObserver(const DynamicCheckpoint          &checkpoint,
                       const io::CheckpointParameters   &prm,
                       const std::string                &directory,
                       unsigned int                      verbosity,
                       dealii::ConditionalOStream       &log,
                       const solvers::StabilityWatch    &watch,
                       double                            stable_dt_initial,
                       const unsigned int               &last_series_step,
                       const std::vector<RunObserver *> &observers,
                       MPI_Comm                          comm);
    std::string
    observe(const StepState &state) override;
    void
    finish(const solvers::ExplicitSolver &solver, io::Json &results) override;
    /// Whether a signal stopped the run (its state is in the checkpoint).
    bool
    interrupted() const
    {
      return stop_signal != 0;
    }

  private:
    void
    write(const solvers::ExplicitSolver &solver);

    const DynamicCheckpoint          &checkpoint;
    const io::CheckpointParameters   &prm;
    std::string                       directory;
    unsigned int                      verbosity;
    dealii::ConditionalOStream       &log;
    const solvers::StabilityWatch    &watch;
    double                            stable_dt_initial;
    const unsigned int               &last_series_step;
    const std::vector<RunObserver *> &observers;
    MPI_Comm                          comm;
    io::StopSignals                   stop_signals; // as long as the run
    std::chrono::steady_clock::time_point last_clock;
    unsigned int                      n_written   = 0;
    int                               stop_signal = 0;
    std::string                       last_file;
  };
} // namespace clbc::problems

#endif
