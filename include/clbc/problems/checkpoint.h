// The checkpoint of a dynamic fracture run: its whole state in one HDF5 file
// (io::Hdf5File), checkpoint_<step>.h5 in the output directory.
//
// Values are stored raw (doubles bit for bit) and keyed by the mesh, not by
// rank-local numbers: a DoF by its vertex (the smallest coarse cell id x 4 +
// local vertex of the cells around it) and component, a cell by its coarse
// cell id, an external-work DoF by its DoF and load item. A restart on the
// same ranks (the same partition) thus continues bit for bit; one on other
// ranks gets every value back exactly, and only the order of later sums
// changes (round-off). The file also holds a fingerprint of the mesh and the
// input (io::restart_relevant_parameters), refused when they differ, and the
// program that wrote it (utilities::BuildInfo): a restart by another build
// goes on, with a warning that it is no longer bit-identical.
#ifndef clbc_problems_checkpoint_h
#define clbc_problems_checkpoint_h

#include <clbc/fracture/crack_tracker.h>
#include <clbc/io/output_series.h>
#include <clbc/loads/dynamic_loads.h>
#include <clbc/problems/simulation.h>
#include <clbc/solvers/explicit_solver.h>
#include <clbc/solvers/stability_watch.h>
#include <clbc/utilities/agreed_error.h>
#include <clbc/utilities/build_info.h>

#include <cstdint>
#include <stdexcept>
#include <string>
#include <vector>

namespace clbc::problems
{
  /// A checkpoint refused on reading (missing, damaged, foreign, of another
  /// mesh or input); the message names the file. The ranks decide on a
  /// refusal together: every rank throws it alike.
  struct CheckpointError : Agreed<std::invalid_argument>
  {
    using Agreed<std::invalid_argument>::Agreed;
  };

  /// The run loop's own state (dynamic_fracture.cc).
  struct RunState
  {
    /// the stability watch's step and counters (its counters 0 from a
    /// format 3 checkpoint)
    solvers::WatchState watch;
    double       stable_dt_initial = 0.;
    double       K0 = 0., U0 = 0., energy_floor = 0.;
    double       max_relative_residual = 0., max_work = 0.;
    double       last_crack_row_area = -1., next_output_time = 0.;
    unsigned int n_outputs = 0, last_output_step = 0, last_series_step = 0;
  };

  /// A CSV series' columns and rows.
  struct SeriesRows
  {
    std::vector<std::string>         columns;
    std::vector<std::vector<double>> rows;
  };

  struct CheckpointData
  {
    solvers::ExplicitState         solver;
    fracture::TrackerState         tracker;
    RunState                       run;
    std::vector<SeriesRows>        series;  // energy, crack, probes
    /// the stability watch's per-cell state (empty: not armed, or a format
    /// 3 checkpoint: the windows are then set from the restored state)
    solvers::WatchArrays           watch;
    std::vector<io::OutputRecords> outputs; // field, crack surface; rank
                                            // 0's; empty without output

    /// Set by read(): the program that wrote the checkpoint (of a format 3
    /// file, which predates the record, the version and revision alone and
    /// an empty build), and whether it is this one (false for format 3:
    /// unknown). Only then does a restart on the same partition continue
    /// bit for bit.
    utilities::BuildInfo written_by;
    bool                 same_build = false;
    /// Set by read(): the file, for the messages of those who restore from
    /// it.
    std::string path;
  };

  /// Test hook: when this environment variable is set, write() records its
  /// value as the build string instead of this program's, so that a test can
  /// take the restart path of a checkpoint of another build.
  constexpr const char *test_build_variable = "CLBC_TEST_CHECKPOINT_BUILD";

  class DynamicCheckpoint
  {
  public:
    /// The keys of this rank's DoFs, cells and work DoFs and the mesh's
    /// fingerprint (collective). `parameters`: the run's
    /// io::restart_relevant_parameters.
    DynamicCheckpoint(const Simulation          &sim,
                      const loads::DynamicLoads &loads,
                      const std::string         &parameters);

    /// Writes `data` to `directory`/checkpoint_<step>.h5 through a temporary
    /// file and a rename, then removes all but the newest `keep` such files
    /// (of steps up to this one). Collective; on failure (e.g. a full disk)
    /// throws std::runtime_error on every rank, the earlier checkpoints
    /// untouched. Returns the file's path.
    std::string
    write(const CheckpointData &data,
          const std::string    &directory,
          unsigned int          keep) const;

    /// Reads a checkpoint of this mesh and input (collective); throws
    /// CheckpointError naming the file. `same_partition` tells whether it
    /// was written on these ranks with this partition (bit-for-bit restart
    /// if also `same_build`). Of another build (or one not recorded) it
    /// prints a warning to the log.
    CheckpointData
    read(const std::string &path, bool &same_partition) const;

  private:
    const Simulation          &sim;
    const loads::DynamicLoads &loads;
    std::string                parameters;
    std::uint64_t              mesh_fingerprint = 0;
    std::vector<std::uint64_t> dof_keys;  // per owned DoF, local order
    std::vector<std::uint64_t> cell_keys; // per flat cell
    std::vector<std::uint64_t> work_keys; // per external-work DoF
    std::uint64_t              layout_fingerprint = 0; // of this rank's keys
  };

  /// The file name of the checkpoint of step `step` in `directory`.
  std::string
  checkpoint_file_name(const std::string &directory, unsigned int step);

  /// Refuses (CheckpointError on every rank) a checkpoint that is missing,
  /// not an HDF5 file, not a clbc checkpoint, of a format version it does
  /// not read (this one's or the previous, 3),
  /// written with other input `parameters` or at a time after `end_time`;
  /// cheap, before the mesh is set up.
  void
  check_checkpoint_file(const std::string &path,
                        const std::string &parameters,
                        double             end_time,
                        MPI_Comm           comm);
} // namespace clbc::problems

#endif
