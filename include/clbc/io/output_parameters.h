// The "Output" subsection: where and how often results are written.
#ifndef clbc_io_output_parameters_h
#define clbc_io_output_parameters_h

#include <deal.II/base/parameter_handler.h>
#include <deal.II/base/point.h>

#include <cstdint>
#include <string>
#include <vector>

namespace clbc::io
{
  struct OutputParameters
  {
    std::string  directory;
    bool         write_vtu;            // field output on (in `format`)
    bool         format_auto;          // 'Format' = auto: by mesh size
    bool         format_vtu;           // 'Format': VTU pieces + .pvd
    bool         format_hdf5;          // 'Format': HDF5 + .xdmf
    bool         write_in_background;  // dynamic runs' VTU pieces
    unsigned int vtu_interval;         // load steps or time steps
    double       output_time_interval; // s of simulated time, 0: off
    unsigned int series_interval;      // time steps between CSV rows
    double       progress_interval;    // s of wall time between progress lines
    std::vector<dealii::Point<3>> probe_points; // m
    std::string                   regression_file;
    unsigned int                  verbosity;

    /// 'Format = auto' writes VTU up to this many cells (the whole mesh's),
    /// HDF5 above (doc/performance.md, section (i)).
    static constexpr std::uint64_t auto_hdf5_cells = 200000;

    /// Whether a mesh of `n_cells` cells (all ranks') gets VTU, HDF5
    /// field output ('Format', with auto resolved).
    bool
    vtu_for(const std::uint64_t n_cells) const
    {
      return format_auto ? n_cells <= auto_hdf5_cells : format_vtu;
    }
    bool
    hdf5_for(const std::uint64_t n_cells) const
    {
      return format_auto ? n_cells > auto_hdf5_cells : format_hdf5;
    }

    static void
    declare_parameters(dealii::ParameterHandler &prm);
    void
    parse_parameters(dealii::ParameterHandler &prm);
  };
} // namespace clbc::io

#endif
