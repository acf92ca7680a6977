#include <clbc/io/output_series.h>

namespace clbc::io
{
  OutputSeries::OutputSeries(const OutputParameters &prm,
                             const std::string      &name,
                             MPI_Comm                comm,
                             const bool              background,
                             const std::uint64_t     n_cells)
  {
    if (prm.vtu_for(n_cells))
      vtu = std::make_unique<VtuSeries>(prm.directory, name, comm, background);
    if (prm.hdf5_for(n_cells))
      xdmf = std::make_unique<XdmfSeries>(prm.directory, name, comm);
  }

  void
  OutputSeries::finish()
  {
    if (vtu)
      vtu->finish();
  }

  OutputRecords
  OutputSeries::records()
  {
    finish();
    OutputRecords r;
    if (vtu)
      r.vtu = vtu->records();
    if (xdmf)
      r.xdmf = xdmf->records();
    return r;
  }

  void
  OutputSeries::restore(const OutputRecords &r)
  {
    if (vtu)
      vtu->set_records(r.vtu);
    if (xdmf)
      xdmf->set_records(r.xdmf);
  }
} // namespace clbc::io
