// The series of one output (the volume fields or the crack surface) in the
// formats of 'Output/Format': VTU pieces + <name>.pvd and/or HDF5 +
// <name>.xdmf, and their records for checkpoints.
#ifndef clbc_io_output_series_h
#define clbc_io_output_series_h

#include <clbc/io/output_parameters.h>
#include <clbc/io/vtu_series.h>
#include <clbc/io/xdmf_series.h>

#include <memory>
#include <mpi.h>
#include <string>

namespace clbc::io
{
  /// What a checkpoint keeps of an output: the steps its .pvd and .xdmf list
  /// so far (rank 0's), so that a restart continues both.
  struct OutputRecords
  {
    VtuSeries::Records  vtu;  ///< empty without VTU
    XdmfSeries::Records xdmf; ///< empty without HDF5
    /// FieldOutput's static mesh file as the .xdmf names it ("" none yet)
    std::string mesh_file;
  };

  struct OutputSeries
  {
    /// The series `name` in prm.directory, of the formats prm asks for on
    /// a mesh of `n_cells` cells (all ranks'); `background`: VTU pieces on a
    /// second thread (see VtuSeries).
    OutputSeries(const OutputParameters &prm,
                 const std::string      &name,
                 MPI_Comm                comm,
                 bool                    background,
                 std::uint64_t           n_cells);

    /// Completes the background writing (collective).
    void
    finish();

    /// The records (rank 0's) after finish(), so that they list every step
    /// written (collective). No mesh_file: FieldOutput's own.
    OutputRecords
    records();

    /// Continues from a checkpoint's records; those of a format not written
    /// now are dropped.
    void
    restore(const OutputRecords &records);

    std::unique_ptr<VtuSeries>  vtu;  ///< nullptr without VTU
    std::unique_ptr<XdmfSeries> xdmf; ///< nullptr without HDF5
  };
} // namespace clbc::io

#endif
