#include <clbc/io/crack_surface_output.h>
#include <clbc/io/files.h>
#include <clbc/io/hdf5_file.h>

#include <deal.II/base/data_out_base.h>
#include <deal.II/base/mpi.h>

#include <sstream>
#include <stdexcept>


namespace clbc::io
{
  using namespace dealii;

  namespace
  {
    // per facet: n_points, 4 x 3 coordinates, time_appeared, damage, area
    constexpr int facet_size = 16;

    // the grid's heavy data: `file`:/<name>
    void
    data_item(std::ostream      &o,
              const std::string &dimensions,
              const char        *number_type,
              int                precision,
              const std::string &file,
              const std::string &name)
    {
      o << "          <DataItem Dimensions=\"" << dimensions
        << "\" NumberType=\"" << number_type << "\" Precision=\"" << precision
        << "\" Format=\"HDF\">" << file << ":/" << name << "</DataItem>\n";
    }

    // Rank 0's part of a step: the gathered facets `all` to the HDF5 file
    // `tmp` (to be published as `file`), unless there are none; returns the
    // step's <Grid>. Throws std::runtime_error.
    std::string
    write_facets(const std::vector<double> &all,
                 const std::string         &file,
                 const std::string         &tmp,
                 const double               time,
                 bool                      &written)
    {
      // XDMF Mixed topology: per cell its type (4 triangle, 5
      // quadrilateral) and its vertices, here each facet's own
      std::vector<double>        x, fields[3];
      std::vector<std::uint32_t> conn;
      for (std::size_t f = 0; f < all.size(); f += facet_size)
        {
          const int n = all[f];
          conn.push_back(n == 3 ? 4 : 5);
          for (int v = 0; v < n; ++v)
            {
              conn.push_back(x.size() / 3);
              for (int c = 0; c < 3; ++c)
                x.push_back(all[f + 1 + 3 * v + c]);
            }
          for (int k = 0; k < 3; ++k)
            fields[k].push_back(all[f + 13 + k]);
        }
      const std::size_t  n_facets = fields[0].size();
      std::ostringstream o;
      o.precision(17);
      o << "      <Grid Name=\"crack_surface\" GridType=\"Uniform\">\n"
        << "        <Time Value=\"" << time << "\"/>\n"
        << "        <Geometry GeometryType=\"XYZ\">\n";
      if (n_facets == 0)
        {
          // ParaView's XDMF 2 reader fails on an empty geometry: one unused
          // point, inline, and no file
          o << "          <DataItem Dimensions=\"1 3\" NumberType=\"Float\" "
               "Precision=\"8\" Format=\"XML\">0 0 0</DataItem>\n"
            << "        </Geometry>\n"
            << "        <Topology TopologyType=\"Mixed\" NumberOfElements=\"0\"/>\n"
            << "      </Grid>\n";
          return o.str();
        }
      const std::vector<std::string> names{"time_appeared", "damage", "area"};
      {
        Hdf5File h5(tmp, Hdf5File::Mode::create, MPI_COMM_SELF);
        written = true; // (a temporary to remove, whatever happens)
        h5.write_rows("nodes", x, 3);
        h5.write_rows("cells", conn, 1);
        for (int k = 0; k < 3; ++k)
          h5.write_rows(names[k], fields[k], 1);
        const std::string error = h5.close();
        if (!error.empty())
          throw std::runtime_error(error);
      }

      // Hdf5File's tables are two-dimensional: n x 1 for the lists
      data_item(
        o, std::to_string(x.size() / 3) + " 3", "Float", 8, file, "nodes");
      o << "        </Geometry>\n"
        << "        <Topology TopologyType=\"Mixed\" NumberOfElements=\""
        << n_facets << "\">\n";
      data_item(
        o, std::to_string(conn.size()) + " 1", "UInt", 4, file, "cells");
      o << "        </Topology>\n";
      for (const auto &name : names)
        {
          o << "        <Attribute Name=\"" << name
            << "\" AttributeType=\"Scalar\" Center=\"Cell\">\n";
          data_item(o, std::to_string(n_facets) + " 1", "Float", 8, file, name);
          o << "        </Attribute>\n";
        }
      o << "      </Grid>\n";
      return o.str();
    }
  } // namespace

  CrackSurfaceOutput::CrackSurfaceOutput(const OutputParameters &prm,
                                         MPI_Comm                comm,
                                         const std::uint64_t     n_cells,
                                         const bool              background)
    : comm(comm)
    , series(prm, "crack_surface", comm, background, n_cells)
  {}

  void
  CrackSurfaceOutput::write(const std::vector<fracture::Facet> &facets,
                            const unsigned int                  step,
                            const double                        time)
  {
    if (series.xdmf)
      write_hdf5(facets, step, time);
    if (series.vtu)
      write_vtu(facets, step, time);
  }

  void
  CrackSurfaceOutput::write_vtu(const std::vector<fracture::Facet> &facets,
                                const unsigned int                  step,
                                const double                        time)
  {
    const std::vector<std::string> names{"time_appeared", "damage", "area"};
    auto patches = std::make_shared<std::vector<DataOutBase::Patch<2, 3>>>();
    patches->reserve(facets.size());
    for (const auto &f : facets)
      {
        DataOutBase::Patch<2, 3> p;
        const auto              &g = f.geometry;
        p.n_subdivisions           = 1;
        p.points_are_available     = false;
        p.patch_index              = patches->size();
        if (g.n_points == 3)
          {
            p.reference_cell = ReferenceCells::Triangle;
            for (unsigned int v = 0; v < 3; ++v)
              p.vertices[v] =
                Point<3>(g.points[v][0], g.points[v][1], g.points[v][2]);
          }
        else
          {
            // deal.II's quadrilateral patches number their vertices
            // lexicographically: the cyclic polygon 0 1 2 3 is 0 1 3 2
            p.reference_cell            = ReferenceCells::Quadrilateral;
            const unsigned int order[4] = {0, 1, 3, 2};
            for (unsigned int v = 0; v < 4; ++v)
              p.vertices[v] = Point<3>(g.points[order[v]][0],
                                       g.points[order[v]][1],
                                       g.points[order[v]][2]);
          }
        p.data.reinit(names.size(), g.n_points);
        for (int v = 0; v < g.n_points; ++v)
          {
            p.data(0, v) = f.time_appeared;
            p.data(1, v) = f.damage;
            p.data(2, v) = g.area;
          }
        patches->push_back(std::move(p));
      }
    DataOutBase::VtkFlags flags;
    flags.time = time;
    // zlib's fastest level: 2.4 times faster than deal.II's default (best
    // compression) for 4 % larger files on the beam
    flags.compression_level = DataOutBase::VtkFlags::best_speed;
    using Ranges            = std::vector<
      std::tuple<unsigned int,
                 unsigned int,
                 std::string,
                 DataComponentInterpretation::DataComponentInterpretation>>;
    // the writers own their data: they may run after this returns
    series.vtu->write(
      step,
      time,
      [patches, names, flags](std::ostream &o) {
        DataOutBase::write_vtu(*patches, names, Ranges(), flags, o);
      },
      [names, flags](std::ostream &o, const std::vector<std::string> &pieces) {
        DataOutBase::write_pvtu_record(o, pieces, names, Ranges(), flags);
      });
  }

  void
  CrackSurfaceOutput::write_hdf5(const std::vector<fracture::Facet> &facets,
                                 const unsigned int                  step,
                                 const double                        time)
  {
    std::vector<double> local;
    local.reserve(facet_size * facets.size());
    for (const auto &f : facets)
      {
        const auto &g = f.geometry;
        local.push_back(g.n_points);
        for (int v = 0; v < 4; ++v)
          for (int c = 0; c < 3; ++c)
            local.push_back(v < g.n_points ? g.points[v][c] : 0.);
        local.push_back(f.time_appeared);
        local.push_back(f.damage);
        local.push_back(g.area);
      }
    // gather to rank 0 in rank order (the order of the VTU pieces)
    const int        rank = Utilities::MPI::this_mpi_process(comm);
    const int        size = local.size();
    std::vector<int> sizes(rank == 0 ? Utilities::MPI::n_mpi_processes(comm) :
                                       0);
    MPI_Gather(&size, 1, MPI_INT, sizes.data(), 1, MPI_INT, 0, comm);
    std::vector<int> offsets(sizes.size(), 0);
    for (unsigned int r = 1; r < sizes.size(); ++r)
      offsets[r] = offsets[r - 1] + sizes[r - 1];
    std::vector<double> all(rank == 0 ? offsets.back() + sizes.back() : 0);
    MPI_Gatherv(local.data(),
                size,
                MPI_DOUBLE,
                all.data(),
                sizes.data(),
                offsets.data(),
                MPI_DOUBLE,
                0,
                comm);

    const std::string file = series.xdmf->h5_file(step);
    const std::string path = series.xdmf->path(file);
    std::string       grid, error;
    bool              written = false;
    if (rank == 0)
      try
        {
          grid = write_facets(all, file, path + ".tmp", time, written);
        }
      catch (const std::exception &e)
        {
          error = "cannot write file '" + path + "': " + e.what();
        }
    // whole or not at all; a failure is every rank's
    publish_on_root(comm,
                    written ? std::vector<std::string>{path} :
                              std::vector<std::string>(),
                    error);
    series.xdmf->add(grid);
  }
} // namespace clbc::io
