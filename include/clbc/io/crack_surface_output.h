// The crack surface as its own time series for ParaView: one VTU piece per
// rank and step (one cell per crack facet: a triangle for a 1|3 split, a
// quadrilateral for 2|2), a PVTU record per step and crack_surface.pvd, with
// each facet's appearance time and its cell's damage.
#ifndef clbc_io_crack_surface_output_h
#define clbc_io_crack_surface_output_h

#include <clbc/fracture/crack_tracker.h>
#include <clbc/io/vtu_series.h>

#include <mpi.h>

#include <string>
#include <utility>
#include <vector>

namespace clbc::io
{
  class CrackSurfaceOutput
  {
  public:
    /// Files go to `directory`/vtu, the series to `directory`/crack_surface.pvd.
    CrackSurfaceOutput(const std::string &directory, MPI_Comm comm);

    /// Writes the local facets of step `step` at time `time` (collective).
    void
    write(const std::vector<fracture::Facet> &facets,
          unsigned int                        step,
          double                              time);

    /// The series' records, for checkpoints.
    VtuSeries &
    vtu_series()
    {
      return series;
    }

  private:
    VtuSeries series;
  };
} // namespace clbc::io

#endif
