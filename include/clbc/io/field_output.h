// The volume fields of a run for ParaView, in the formats of 'Output/Format':
// VTU pieces (one per rank), a PVTU record per output step and solution.pvd
// (VtuSeries), and/or one HDF5 file per step for all ranks with the static
// mesh once and solution.xdmf (XdmfSeries). Displacement is one 3-component
// array (Warp By Vector works).
#ifndef clbc_io_field_output_h
#define clbc_io_field_output_h

#include <clbc/io/output_parameters.h>
#include <clbc/io/vtu_series.h>
#include <clbc/io/xdmf_series.h>
#include <clbc/lattice/lattice.h>

#include <memory>
#include <string>
#include <utility>
#include <vector>

namespace clbc::io
{
  class FieldOutput
  {
  public:
    /// Files go to prm.directory (vtu/, hdf5/, solution.pvd,
    /// solution.xdmf). With `background`, each rank's VTU pieces are
    /// written on a second thread (see VtuSeries): call finish() at the end.
    FieldOutput(const OutputParameters &prm,
                MPI_Comm                comm,
                bool                    background = false);

    /// Writes step `step` at pseudo-time `time` (load value or time): the
    /// displacement, the per-cell fields and (dynamic runs) the velocity.
    /// Collective.
    void
    write(const lattice::Lattice &lattice,
          const lattice::Vector  &u_ghosted,
          unsigned int            step,
          double                  time);
    void
    write(const lattice::Lattice           &lattice,
          const lattice::DistributedVector &u_ghosted,
          const lattice::DistributedVector &v_ghosted,
          unsigned int                      step,
          double                            time);

    /// Completes the background writing (collective).
    void
    finish();

    /// The VTU series (nullptr without VTU), for checkpoints.
    VtuSeries *
    vtu_series()
    {
      return vtu.get();
    }

  private:
    template <class VectorType>
    void
    write_step(const lattice::Lattice &lattice,
               const VectorType       &u_ghosted,
               const VectorType       *v_ghosted,
               unsigned int            step,
               double                  time);

    MPI_Comm                    comm;
    std::unique_ptr<VtuSeries>  vtu;
    std::unique_ptr<XdmfSeries> xdmf;
    std::string                 mesh_file; // written at the first step
  };
} // namespace clbc::io

#endif
