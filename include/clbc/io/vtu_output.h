// VTU pieces (one per rank), a PVTU record per output step and a .pvd series
// for ParaView. Displacement is one 3-component array (Warp By Vector works).
#ifndef clbc_io_vtu_output_h
#define clbc_io_vtu_output_h

#include <clbc/io/vtu_series.h>
#include <clbc/lattice/lattice.h>

#include <string>
#include <utility>
#include <vector>

namespace clbc::io
{
  class VtuOutput
  {
  public:
    /// Files go to `directory`/vtu, the series to `directory`/solution.pvd.
    VtuOutput(const std::string &directory, MPI_Comm comm);

    /// Writes step `step` at pseudo-time `time` (load value or time): the
    /// displacement, the per-cell fields and (dynamic runs) the velocity.
    void
    write(const lattice::Lattice &lattice,
          const lattice::Vector  &u_ghosted,
          unsigned int            step,
          double                  time);
    void
    write(const lattice::Lattice             &lattice,
          const lattice::DistributedVector   &u_ghosted,
          const lattice::DistributedVector   &v_ghosted,
          unsigned int                        step,
          double                              time);

    /// The series' records, for checkpoints.
    VtuSeries &
    vtu_series()
    {
      return series;
    }

  private:
    template <class VectorType>
    void
    write_step(const lattice::Lattice &lattice,
               const VectorType       &u_ghosted,
               const VectorType       *v_ghosted,
               unsigned int            step,
               double                  time);

    VtuSeries series;
  };
} // namespace clbc::io

#endif
