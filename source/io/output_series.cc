#include <clbc/io/output_series.h>

namespace clbc::io
{
  OutputSeries::OutputSeries(const OutputParameters &prm,
                             const std::string      &name,
                             MPI_Comm                comm,
                             const bool              background)
  {
    if (prm.format_vtu)
      vtu = std::make_unique<VtuSeries>(prm.directory, name, comm, background);
    if (prm.format_hdf5)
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
