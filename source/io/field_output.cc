#include <clbc/io/field_output.h>
#include <clbc/io/files.h>
#include <clbc/io/node_field_output.h>
#include <clbc/io/vtu_piece.h>

#include <deal.II/base/mpi.h>

#include <cstdio>
#include <type_traits>


namespace clbc::io
{
  using namespace dealii;

  FieldOutput::FieldOutput(const OutputParameters &prm,
                           MPI_Comm                comm,
                           const std::uint64_t     n_cells,
                           const bool              background)
    : comm(comm)
    , series(prm, "solution", comm, background, n_cells)
  {}

  void
  FieldOutput::write(const lattice::Lattice &lat,
                     const lattice::Vector  &u,
                     const unsigned int      step,
                     const double            time)
  {
    write_step<lattice::Vector>(lat, u, nullptr, step, time);
  }

  void
  FieldOutput::write(const lattice::Lattice           &lat,
                     const lattice::DistributedVector &u,
                     const lattice::DistributedVector &v,
                     const unsigned int                step,
                     const double                      time)
  {
    write_step(lat, u, &v, step, time);
  }

  OutputRecords
  FieldOutput::records()
  {
    OutputRecords r = series.records();
    if (series.xdmf)
      r.mesh_file = mesh_file;
    return r;
  }

  void
  FieldOutput::restore(const OutputRecords &r, const bool same_partition)
  {
    series.restore(r);
    if (series.xdmf)
      {
        mesh_file     = same_partition ? r.mesh_file : std::string();
        numbered_mesh = !same_partition && !r.mesh_file.empty();
      }
  }

  template <class VectorType>
  void
  FieldOutput::write_step(const lattice::Lattice &lat,
                          const VectorType       &u,
                          const VectorType       *v,
                          const unsigned int      step,
                          const double            time)
  {
    if (series.xdmf)
      write_xdmf_step(lat, u, v, step, time);
    if (!series.vtu)
      return;

    std::shared_ptr<const VtuPiece> piece;
    if constexpr (std::is_same_v<VectorType, lattice::Vector>)
      piece = std::make_shared<const VtuPiece>(lat, u);
    else
      piece = std::make_shared<const VtuPiece>(lat, u, v);
    series.vtu->write(
      step,
      time,
      [piece](std::ostream &o) { piece->write(o); },
      [piece](std::ostream &o, const std::vector<std::string> &pieces) {
        piece->write_record(o, pieces);
      });
  }

  template <class VectorType>
  void
  FieldOutput::write_xdmf_step(const lattice::Lattice &lat,
                               const VectorType       &u,
                               const VectorType       *v,
                               const unsigned int      step,
                               const double            time)
  {
    if (!nodes || nodes_lattice != &lat)
      {
        nodes         = std::make_unique<NodeFieldOutput>(lat, block_rows);
        nodes_lattice = &lat;
      }
    // The mesh is static (the reference configuration): its own file, once
    // per run or partition.
    const bool write_mesh = mesh_file.empty();
    char       number[16] = "";
    if (numbered_mesh)
      std::snprintf(number, sizeof(number), "_%05u", step);
    const std::string mesh = "hdf5/solution_mesh" + std::string(number) + ".h5";
    const std::string file = series.xdmf->h5_file(step);
    std::string       error;
    try
      {
        if (write_mesh)
          error = nodes->write_mesh(series.xdmf->path(mesh) + ".tmp");
        if (!error.empty())
          error =
            "cannot write file '" + series.xdmf->path(mesh) + "': " + error;
        else
          {
            if constexpr (std::is_same_v<VectorType, lattice::Vector>)
              error = nodes->write_step(series.xdmf->path(file) + ".tmp", u);
            else
              error = nodes->write_step(series.xdmf->path(file) + ".tmp", u, v);
            if (!error.empty())
              error =
                "cannot write file '" + series.xdmf->path(file) + "': " + error;
          }
      }
    catch (const std::exception &e)
      {
        error =
          "cannot write file '" + series.xdmf->path(file) + "': " + e.what();
      }
    // the mesh first: a step is never published without its mesh
    std::vector<std::string> written;
    if (write_mesh)
      written.push_back(series.xdmf->path(mesh));
    written.push_back(series.xdmf->path(file));
    publish_on_root(comm, written, error);
    if (write_mesh)
      mesh_file = mesh;
    series.xdmf->add(nodes->xdmf_grid(mesh_file, file, time, v != nullptr));
  }
} // namespace clbc::io
