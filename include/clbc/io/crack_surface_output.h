// The crack surface as its own time series for ParaView, in the formats of
// 'Output/Format', with each facet's appearance time, its cell's damage and
// its area:
//  - VTU: one piece per rank and step (one cell per crack facet: a triangle
//    for a 1|3 split, a quadrilateral for 2|2), a PVTU record per step and
//    crack_surface.pvd;
//  - HDF5: hdf5/crack_surface_<step>.h5 per step (XDMF Mixed topology, the
//    same cells, the fields as cell data) and crack_surface.xdmf. The facets
//    are gathered to rank 0, which writes the file alone: they are a surface,
//    few beside the cells, and a serial write keeps a failed file from
//    leaving the other ranks inside a collective call.
#ifndef clbc_io_crack_surface_output_h
#define clbc_io_crack_surface_output_h

#include <clbc/fracture/crack_tracker.h>
#include <clbc/io/output_series.h>

#include <mpi.h>
#include <string>
#include <utility>
#include <vector>

namespace clbc::io
{
  class CrackSurfaceOutput
  {
  public:
    /// Files go to prm.directory (vtu/, hdf5/, crack_surface.pvd,
    /// crack_surface.xdmf). With `background`, the VTU pieces are written
    /// on a second thread (see VtuSeries): call finish() at the end. The
    /// formats: prm's for a mesh of `n_cells` cells (all ranks').
    CrackSurfaceOutput(const OutputParameters &prm,
                       MPI_Comm                comm,
                       std::uint64_t           n_cells,
                       bool                    background = false);

    /// Writes the local facets of step `step` at time `time` (collective).
    void
    write(const std::vector<fracture::Facet> &facets,
          unsigned int                        step,
          double                              time);

    /// Completes the background writing (collective).
    void
    finish()
    {
      series.finish();
    }

    /// The series' records for a checkpoint (see OutputSeries::records()).
    OutputRecords
    records()
    {
      return series.records();
    }
    /// Continues the series from a checkpoint's records.
    void
    restore(const OutputRecords &records)
    {
      series.restore(records);
    }

  private:
    void
    write_vtu(const std::vector<fracture::Facet> &facets,
              unsigned int                        step,
              double                              time);
    void
    write_hdf5(const std::vector<fracture::Facet> &facets,
               unsigned int                        step,
               double                              time);

    MPI_Comm     comm;
    OutputSeries series;
  };
} // namespace clbc::io

#endif
