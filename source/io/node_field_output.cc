#include <clbc/io/hdf5_file.h>
#include <clbc/io/node_field_output.h>
#include <clbc/lattice/fields.h>

#include <deal.II/base/mpi.h>

#include <sstream>
#include <stdexcept>

namespace clbc::io
{
  using namespace dealii;

  namespace
  {
    std::string
    data_item(const std::string  &file,
              const std::string  &dataset,
              const std::uint64_t rows,
              const unsigned int  width,
              const bool          integer)
    {
      std::ostringstream o;
      o << "<DataItem Dimensions=\"" << rows << " " << width
        << "\" NumberType=\"" << (integer ? "Int" : "Float")
        << "\" Precision=\"8\" Format=\"HDF\">" << file << ":/" << dataset
        << "</DataItem>";
      return o.str();
    }
  } // namespace

  double
  dof_value(const lattice::DistributedVector &u,
            const lattice::DofLayout         &layout,
            const unsigned int                i)
  {
    return u.local_element(layout.node_local_index()[i]);
  }

  double
  dof_value(const lattice::Vector    &u,
            const lattice::DofLayout &layout,
            const unsigned int        i)
  {
    return u.trilinos_vector()[0][layout.node_trilinos_ghosted_lid()[i]];
  }

  std::array<int, 4>
  positively_oriented(const std::vector<double> &X, const int *v)
  {
    // VTK's tetrahedron is positively oriented: (1 - 0) x (2 - 0) points
    // towards 3 (the flat arrays keep the nodes sorted, in either sense)
    double e[3][3];
    for (unsigned int j = 0; j < 3; ++j)
      for (unsigned int c = 0; c < 3; ++c)
        e[j][c] = X[3 * v[j + 1] + c] - X[3 * v[0] + c];
    const double det = e[0][0] * (e[1][1] * e[2][2] - e[1][2] * e[2][1]) -
                       e[0][1] * (e[1][0] * e[2][2] - e[1][2] * e[2][0]) +
                       e[0][2] * (e[1][0] * e[2][1] - e[1][1] * e[2][0]);
    if (det < 0)
      return {{v[0], v[2], v[1], v[3]}};
    return {{v[0], v[1], v[2], v[3]}};
  }

  NodeFieldOutput::NodeFieldOutput(const lattice::Lattice &lattice,
                                   const std::uint64_t     block_rows)
    : lat(lattice)
    , comm(lattice.layout().communicator())
    , block(block_rows)
  {
    const auto         &layout = lat.layout();
    const auto         &owned  = lat.owned_particles();
    const std::uint64_t mine   = owned.size();
    std::uint64_t       first  = 0;
    MPI_Exscan(&mine, &first, 1, MPI_UINT64_T, MPI_SUM, comm);
    if (Utilities::MPI::this_mpi_process(comm) == 0)
      first = 0;
    n_nodes = Utilities::MPI::sum(mine, comm);
    n_cells = Utilities::MPI::sum<std::uint64_t>(lat.arrays().n_cells(), comm);

    // The ghosts learn their owner's numbers through the x-DoFs of a
    // distributed vector (exact in a double up to 2^53 nodes).
    auto numbers = layout.make_distributed_vector();
    for (std::uint64_t k = 0; k < mine; ++k)
      numbers.local_element(layout.node_local_index()[3 * owned[k]]) =
        static_cast<double>(first + k);
    numbers.update_ghost_values();
    node_number.resize(layout.n_nodes());
    for (unsigned int p = 0; p < layout.n_nodes(); ++p)
      node_number[p] = static_cast<std::uint64_t>(
        numbers.local_element(layout.node_local_index()[3 * p]));
  }

  const std::vector<std::string> &
  NodeFieldOutput::cell_field_names()
  {
    static const std::vector<std::string> names{"energy_density",
                                                "max_bond_stretch",
                                                "broken_bonds",
                                                "overstretched_bonds",
                                                "damage",
                                                "material_id",
                                                "mpi_rank"};
    return names;
  }

  std::array<const dealii::Vector<float> *, 7>
  NodeFieldOutput::cell_field_values(const lattice::CellFields &fields)
  {
    return {{&fields.energy_density,
             &fields.max_stretch,
             &fields.n_broken,
             &fields.n_overstretched,
             &fields.damage,
             &fields.material_id,
             &fields.rank}};
  }

  std::string
  NodeFieldOutput::write_mesh(const std::string &path) const
  {
    const auto &owned = lat.owned_particles();
    const auto &a     = lat.arrays();
    const auto &X     = a.X;
    Hdf5File    h5(path, Hdf5File::Mode::create, comm);
    h5.write_rows_in_blocks(
      "nodes",
      owned.size(),
      3,
      [&](const std::uint64_t first, const std::uint64_t n, double *out) {
        for (std::uint64_t k = 0; k < n; ++k)
          for (unsigned int c = 0; c < 3; ++c)
            out[3 * k + c] = X[3 * owned[first + k] + c];
      },
      block);
    h5.write_rows_in_blocks(
      "cells",
      a.n_cells(),
      4,
      [&](const std::uint64_t first,
          const std::uint64_t n,
          std::uint64_t      *out) {
        for (std::uint64_t k = 0; k < n; ++k)
          {
            const auto v =
              positively_oriented(X, &a.cell_nodes[4 * (first + k)]);
            for (unsigned int j = 0; j < 4; ++j)
              out[4 * k + j] = node_number[v[j]];
          }
      },
      block);
    return h5.close();
  }

  template <class VectorType>
  std::string
  NodeFieldOutput::write_fields(const std::string &path,
                                const VectorType  &u,
                                const VectorType  *v) const
  {
    const auto         &owned  = lat.owned_particles();
    const auto         &layout = lat.layout();
    std::vector<double> x;
    lat.positions(u, x);
    const auto fields       = lattice::cell_fields(lat, x);
    x                       = std::vector<double>(); // not held while writing
    const auto  cell_values = cell_field_values(fields);
    const auto &active      = lat.cell_active_index();

    Hdf5File   h5(path, Hdf5File::Mode::create, comm);
    const auto node_field = [&](const std::string &name, const VectorType &w) {
      h5.write_rows_in_blocks(
        name,
        owned.size(),
        3,
        [&](const std::uint64_t first, const std::uint64_t n, double *out) {
          for (std::uint64_t k = 0; k < n; ++k)
            for (unsigned int c = 0; c < 3; ++c)
              out[3 * k + c] = dof_value(w, layout, 3 * owned[first + k] + c);
        },
        block);
    };
    node_field("displacement", u);
    if (v != nullptr)
      node_field("velocity", *v);
    for (unsigned int f = 0; f < cell_field_names().size(); ++f)
      h5.write_rows_in_blocks(
        cell_field_names()[f],
        lat.arrays().n_cells(),
        1,
        [&](const std::uint64_t first, const std::uint64_t n, double *out) {
          for (std::uint64_t k = 0; k < n; ++k)
            out[k] = (*cell_values[f])[active[first + k]];
        },
        block);
    return h5.close();
  }

  std::string
  NodeFieldOutput::write_step(const std::string     &path,
                              const lattice::Vector &u) const
  {
    return write_fields<lattice::Vector>(path, u, nullptr);
  }

  std::string
  NodeFieldOutput::write_step(const std::string                &path,
                              const lattice::DistributedVector &u,
                              const lattice::DistributedVector *v) const
  {
    return write_fields(path, u, v);
  }

  std::string
  NodeFieldOutput::xdmf_grid(const std::string &mesh_file,
                             const std::string &step_file,
                             const double       time,
                             const bool         velocity) const
  {
    std::ostringstream o;
    o.precision(17); // close output times must stay apart
    o << "      <Grid Name=\"mesh\" GridType=\"Uniform\">\n"
      << "        <Time Value=\"" << time << "\"/>\n"
      << "        <Geometry GeometryType=\"XYZ\">\n"
      << "          " << data_item(mesh_file, "nodes", n_nodes, 3, false)
      << "\n        </Geometry>\n"
      << "        <Topology TopologyType=\"Tetrahedron\" NumberOfElements=\""
      << n_cells << "\">\n"
      << "          " << data_item(mesh_file, "cells", n_cells, 4, true)
      << "\n        </Topology>\n";
    std::vector<std::string> node_fields{"displacement"};
    if (velocity)
      node_fields.push_back("velocity");
    for (const auto &f : node_fields)
      o << "        <Attribute Name=\"" << f
        << "\" AttributeType=\"Vector\" Center=\"Node\">\n"
        << "          " << data_item(step_file, f, n_nodes, 3, false)
        << "\n        </Attribute>\n";
    for (const auto &f : cell_field_names())
      o << "        <Attribute Name=\"" << f
        << "\" AttributeType=\"Scalar\" Center=\"Cell\">\n"
        << "          " << data_item(step_file, f, n_cells, 1, false)
        << "\n        </Attribute>\n";
    o << "      </Grid>\n";
    return o.str();
  }
} // namespace clbc::io
