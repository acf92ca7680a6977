// Resident and peak memory of the ranks (Linux /proc/self/status, through
// deal.II), for the set-up's progress lines and summary.json.
#ifndef clbc_utilities_memory_usage_h
#define clbc_utilities_memory_usage_h

#include <mpi.h>
#include <string>

namespace clbc::utilities
{
  /// Memory of the ranks in MiB: resident now and peak resident (high-water
  /// mark) so far, of rank 0 and the largest over the ranks, and the sum of
  /// the peaks. 0 where the system does not report it.
  struct MemoryUsage
  {
    double rss_rank_0  = 0.;
    double rss_max     = 0.;
    double peak_rank_0 = 0.;
    double peak_max    = 0.;
    double peak_all    = 0.; // sum over the ranks
  };

  /// Collective over `comm`.
  MemoryUsage
  memory_usage(MPI_Comm comm);

  /// e.g. "memory 512 MiB on rank 0, 530 max over ranks; peak 1020 MiB on
  /// rank 0, 1020 max, 1720 all ranks" (on one rank: "memory 512 MiB; peak
  /// 1020 MiB")
  std::string
  to_string(const MemoryUsage &m, unsigned int n_ranks);
} // namespace clbc::utilities

#endif
