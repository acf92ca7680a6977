// The volume fields of a run for ParaView, in the formats of 'Output/Format':
// VTU pieces (one per rank, deal.II DataOut patches: each cell its own
// vertices), a PVTU record per output step and solution.pvd (VtuSeries),
// and/or one HDF5 file per step for all ranks with the static mesh once and
// solution.xdmf (XdmfSeries), each vertex once, straight from the lattice's
// arrays (NodeFieldOutput). Displacement is one 3-component array (Warp By
// Vector works).
#ifndef clbc_io_field_output_h
#define clbc_io_field_output_h

#include <clbc/io/node_field_output.h>
#include <clbc/io/output_series.h>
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
    /// solution.xdmf), in the formats prm gives a mesh of `n_cells` cells
    /// (all ranks'). With `background`, each rank's VTU pieces are written
    /// on a second thread (see VtuSeries): call finish() at the end.
    FieldOutput(const OutputParameters &prm,
                MPI_Comm                comm,
                std::uint64_t           n_cells,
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
    finish()
    {
      series.finish();
    }

    /// The series' records for a checkpoint (see OutputSeries::records()),
    /// with the mesh file.
    OutputRecords
    records();

    /// Continues the series from a checkpoint's records (those of a format
    /// not written now are dropped). Unless `same_partition`, the next step
    /// writes a mesh file of its own: the cell order of the HDF5 data is the
    /// partition's.
    void
    restore(const OutputRecords &records, bool same_partition);

    /// Rows per collective HDF5 write (NodeFieldOutput); small in tests.
    void
    set_block_rows(const std::uint64_t rows)
    {
      block_rows = rows;
      nodes.reset();
    }

  private:
    template <class VectorType>
    void
    write_step(const lattice::Lattice &lattice,
               const VectorType       &u_ghosted,
               const VectorType       *v_ghosted,
               unsigned int            step,
               double                  time);

    template <class VectorType>
    void
    write_xdmf_step(const lattice::Lattice &lattice,
                    const VectorType       &u_ghosted,
                    const VectorType       *v_ghosted,
                    unsigned int            step,
                    double                  time);

    MPI_Comm     comm;
    OutputSeries series;
    // the HDF5 node numbering, made at the first step of a lattice
    std::unique_ptr<NodeFieldOutput> nodes;
    const lattice::Lattice          *nodes_lattice = nullptr;
    std::uint64_t                    block_rows    = 1 << 15;
    std::string                      mesh_file; // written at the first step
    bool numbered_mesh = false;                 // solution_mesh_<step>
  };
} // namespace clbc::io

#endif
