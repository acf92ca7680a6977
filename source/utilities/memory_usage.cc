#include <clbc/utilities/memory_usage.h>

#include <deal.II/base/mpi.h>
#include <deal.II/base/utilities.h>

#include <cmath>
#include <sstream>

namespace clbc::utilities
{
  MemoryUsage
  memory_usage(MPI_Comm comm)
  {
    dealii::Utilities::System::MemoryStats stats;
    dealii::Utilities::System::get_memory_stats(stats);
    const double rss  = stats.VmRSS / 1024.; // kB -> MiB
    const double peak = stats.VmHWM / 1024.;
    const bool   root = dealii::Utilities::MPI::this_mpi_process(comm) == 0;
    MemoryUsage  m;
    m.rss_max    = dealii::Utilities::MPI::max(rss, comm);
    m.peak_max   = dealii::Utilities::MPI::max(peak, comm);
    m.peak_all   = dealii::Utilities::MPI::sum(peak, comm);
    m.rss_rank_0 = dealii::Utilities::MPI::broadcast(comm, root ? rss : 0., 0);
    m.peak_rank_0 =
      dealii::Utilities::MPI::broadcast(comm, root ? peak : 0., 0);
    return m;
  }

  std::string
  to_string(const MemoryUsage &m, const unsigned int n_ranks)
  {
    std::ostringstream s;
    s << "memory " << std::lround(m.rss_rank_0) << " MiB";
    if (n_ranks > 1)
      s << " on rank 0, " << std::lround(m.rss_max) << " max over ranks";
    s << "; peak " << std::lround(m.peak_rank_0) << " MiB";
    if (n_ranks > 1)
      s << " on rank 0, " << std::lround(m.peak_max) << " max, "
        << std::lround(m.peak_all) << " all ranks";
    return s.str();
  }
} // namespace clbc::utilities
