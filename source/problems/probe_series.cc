#include <clbc/problems/observer_helpers.h>
#include <clbc/problems/run_observers.h>

#include <deal.II/base/mpi.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <iomanip>
#include <limits>

namespace clbc::problems
{
  using namespace dealii;
  using namespace internal;

  ProbeSeries::ProbeSeries(const lattice::DofLayout            &layout,
                           const std::vector<dealii::Point<3>> &points,
                           const std::string                   &directory,
                           const MPI_Comm                       comm)
    : local(3 * points.size(), -1)
    , csv(directory + "/probes.csv",
          [&]() {
            std::vector<std::string> columns{"time"};
            for (unsigned int k = 0; k < points.size(); ++k)
              for (const char *c : {"_ux", "_uy", "_uz"})
                columns.push_back("p" + std::to_string(k) + c);
            return columns;
          }())
    , comm(comm)
  {
    const auto        &X       = layout.reference_positions();
    const unsigned int n_owned = layout.partitioner()->locally_owned_size();
    for (unsigned int k = 0; k < points.size(); ++k)
      {
        double best = std::numeric_limits<double>::max();
        int    node = -1;
        for (unsigned int i = 0; i < layout.n_nodes(); ++i)
          if (layout.node_local_index()[3 * i] < n_owned)
            {
              const double d = points[k].distance(
                Point<3>(X[3 * i], X[3 * i + 1], X[3 * i + 2]));
              if (d < best)
                best = d, node = i;
            }
        const auto mm = Utilities::MPI::min_max_avg(best, comm);
        if (Utilities::MPI::this_mpi_process(comm) == mm.min_index && node >= 0)
          for (unsigned int c = 0; c < 3; ++c)
            local[3 * k + c] = layout.node_local_index()[3 * node + c];
      }
  }

  std::string
  ProbeSeries::observe(const StepState &s)
  {
    if (!s.series || local.empty())
      return "";
    std::vector<double> row(local.size(), 0.);
    for (unsigned int k = 0; k < row.size(); ++k)
      if (local[k] >= 0)
        row[k] = s.solver.displacement().local_element(local[k]);
    MPI_Allreduce(MPI_IN_PLACE, row.data(), row.size(), MPI_DOUBLE, MPI_SUM, comm);
    row.insert(row.begin(), s.solver.time());
    csv.add_row(row);
    return "";
  }

  void
  ProbeSeries::write_files()
  {
    if (!local.empty())
      csv.write(comm);
  }

  void
  ProbeSeries::save(CheckpointData &d) const
  {
    save_series(d, 2, csv);
  }

  void
  ProbeSeries::restore(const CheckpointData &d, bool)
  {
    restore_series(d, 2, csv);
  }
} // namespace clbc::problems
