// The HDF5 heavy data of the field output with each mesh vertex once,
// written from the lattice's flat arrays (no DataOut patches): the static
// mesh (reference node coordinates, tetrahedra as indices into the global
// node numbering) and, per step, the node fields (displacement, velocity) as
// global node arrays and the cell fields (lattice::cell_fields) as global
// cell arrays. Each rank writes the rows of its owned nodes and cells into
// the one dataset of all ranks (collective hyperslabs, Hdf5File), in blocks:
// no rank holds more than one block beyond the lattice's own arrays.
//
// Global numbering: the nodes owned by rank 0 (in owned_particles() order),
// then rank 1's, ...; the cells rank by rank in flat cell order. Both depend
// only on the partition, so a restart on the same partition can go on
// naming the mesh file of the earlier run.
#ifndef clbc_io_node_field_output_h
#define clbc_io_node_field_output_h

#include <clbc/lattice/fields.h>
#include <clbc/lattice/lattice.h>

#include <array>
#include <cstdint>
#include <mpi.h>
#include <string>
#include <vector>

namespace clbc::io
{
  /// Local DoF i (3 per particle: 3 p + c) of a ghosted vector.
  double
  dof_value(const lattice::DistributedVector &u,
            const lattice::DofLayout         &layout,
            unsigned int                      i);
  double
  dof_value(const lattice::Vector    &u,
            const lattice::DofLayout &layout,
            unsigned int              i);

  /// The 4 particles v of a tetrahedron (reference positions X, 3 per
  /// particle) in an order VTK calls positive: (1 - 0) x (2 - 0) points
  /// towards 3.
  std::array<int, 4>
  positively_oriented(const std::vector<double> &X, const int *v);

  class NodeFieldOutput
  {
  public:
    /// Numbers the nodes of `lattice` (collective: a ghost exchange).
    /// `block_rows`: rows per collective write.
    NodeFieldOutput(const lattice::Lattice &lattice,
                    std::uint64_t           block_rows = 1 << 15);

    /// Writes the mesh ("nodes": N x 3 reference coordinates, "cells":
    /// M x 4 node numbers, every tetrahedron positively oriented) to the
    /// HDF5 file `path` (created). Returns the agreed error, "" if none
    /// (collective).
    std::string
    write_mesh(const std::string &path) const;

    /// Writes one step's fields to `path`: "displacement" and, if given,
    /// "velocity" (N x 3), and the cell fields (M x 1, the names of
    /// cell_field_names()) at displacement u. Returns the agreed error
    /// (collective).
    std::string
    write_step(const std::string &path, const lattice::Vector &u_ghosted) const;
    std::string
    write_step(const std::string                &path,
               const lattice::DistributedVector &u_ghosted,
               const lattice::DistributedVector *v_ghosted) const;

    /// The <Grid> element of one step for the .xdmf (files relative to it).
    std::string
    xdmf_grid(const std::string &mesh_file,
              const std::string &step_file,
              double             time,
              bool               velocity) const;

    std::uint64_t
    n_global_nodes() const
    {
      return n_nodes;
    }
    std::uint64_t
    n_global_cells() const
    {
      return n_cells;
    }
    /// Per local particle (owned and ghost): its global node number.
    const std::vector<std::uint64_t> &
    global_node_numbers() const
    {
      return node_number;
    }

    /// The cell fields, in the order and with the names the VTU has.
    static const std::vector<std::string> &
    cell_field_names();
    /// The values of those fields, in the same order.
    static std::array<const dealii::Vector<float> *, 7>
    cell_field_values(const lattice::CellFields &fields);

  private:
    template <class VectorType>
    std::string
    write_fields(const std::string &path,
                 const VectorType  &u,
                 const VectorType  *v) const;

    const lattice::Lattice    &lat;
    MPI_Comm                   comm;
    std::uint64_t              block;
    std::uint64_t              n_nodes = 0, n_cells = 0;
    std::vector<std::uint64_t> node_number;
  };
} // namespace clbc::io

#endif
