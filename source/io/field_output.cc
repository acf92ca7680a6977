#include <clbc/io/field_output.h>
#include <clbc/io/files.h>
#include <clbc/io/node_field_output.h>
#include <clbc/lattice/fields.h>

#include <deal.II/base/mpi.h>
#include <deal.II/fe/fe_simplex_p.h>
#include <deal.II/fe/mapping_fe.h>
#include <deal.II/numerics/data_out.h>

#include <cstdio>
#include <type_traits>


namespace clbc::io
{
  using namespace dealii;

  namespace
  {
    using Ranges = std::vector<
      std::tuple<unsigned int,
                 unsigned int,
                 std::string,
                 DataComponentInterpretation::DataComponentInterpretation>>;

    // What the VTU writers need, owned: a DataOut refers to the vectors it
    // was given, which the time steps go on changing.
    struct Snapshot
    {
      std::vector<DataOutBase::Patch<3, 3>> patches;
      std::vector<std::string>              names;
      Ranges                                ranges;
    };

    class SnapshotDataOut : public DataOut<3>
    {
    public:
      // takes the patches (the DataOut is spent)
      std::shared_ptr<const Snapshot>
      take_snapshot()
      {
        auto s     = std::make_shared<Snapshot>();
        s->names   = get_dataset_names();
        s->ranges  = get_nonscalar_data_ranges();
        s->patches = std::move(patches);
        return s;
      }
    };

  } // namespace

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

    std::vector<double> x;
    lat.positions(u, x);
    const auto fields = lattice::cell_fields(lat, x);

    SnapshotDataOut data_out;
    data_out.attach_dof_handler(lat.layout().dof_handler());
    const std::vector<DataComponentInterpretation::DataComponentInterpretation>
      kinds(3, DataComponentInterpretation::component_is_part_of_vector);
    data_out.add_data_vector(u,
                             std::vector<std::string>(3, "displacement"),
                             DataOut<3>::type_dof_data,
                             kinds);
    if (v)
      data_out.add_data_vector(*v,
                               std::vector<std::string>(3, "velocity"),
                               DataOut<3>::type_dof_data,
                               kinds);
    // the names NodeFieldOutput gives the HDF5 datasets: energy density,
    // largest bond stretch, bonds at or past the potential's cut-off (they
    // carry nothing), bonds past their crack threshold, damage, material
    // id, rank
    const auto  values = NodeFieldOutput::cell_field_values(fields);
    const auto &names  = NodeFieldOutput::cell_field_names();
    for (unsigned int f = 0; f < names.size(); ++f)
      data_out.add_data_vector(*values[f],
                               names[f],
                               DataOut<3>::type_cell_data);
    const MappingFE<3> mapping(FE_SimplexP<3>(1));
    data_out.build_patches(mapping, 1);

    const auto                  s = data_out.take_snapshot();
    const DataOutBase::VtkFlags flags; // DataOut's default
    series.vtu->write(
      step,
      time,
      [s, flags](std::ostream &o) {
        DataOutBase::write_vtu(s->patches, s->names, s->ranges, flags, o);
      },
      [s, flags](std::ostream &o, const std::vector<std::string> &pieces) {
        DataOutBase::write_pvtu_record(o, pieces, s->names, s->ranges, flags);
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
