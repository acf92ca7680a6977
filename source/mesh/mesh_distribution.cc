#include <clbc/mesh/mesh_distribution.h>
#include <clbc/utilities/agreed_error.h>

#include <deal.II/base/mpi.h>
#include <deal.II/grid/cell_id.h>
#include <deal.II/lac/sparsity_pattern.h>
#include <deal.II/lac/sparsity_tools.h>

#include <algorithm>
#include <cstdint>
#include <iostream>
#include <new>
#include <stdexcept>
#include <type_traits>

namespace clbc::mesh
{
  using namespace dealii;

  std::vector<unsigned int>
  partition_cells(const SerialMesh  &mesh,
                  const unsigned int n_parts,
                  const std::string &partitioner)
  {
    const unsigned int        n = mesh.n_cells();
    std::vector<unsigned int> owner(n, 0);
    if (n_parts == 1)
      return owner;
    // the graph of GridTools::get_face_connectivity_of_cells: each cell
    // with itself and its face neighbours
    SparsityPattern graph;
    {
      const auto neighbour = face_neighbours(mesh.cells);
      graph.reinit(n, n, 5);
      for (unsigned int c = 0; c < n; ++c)
        {
          graph.add(c, c);
          for (const unsigned int o : neighbour[c])
            if (o != numbers::invalid_unsigned_int)
              graph.add(c, o);
        }
    }
    graph.compress();
    SparsityTools::partition(graph,
                             std::vector<unsigned int>(),
                             n_parts,
                             owner,
                             partitioner == "zoltan" ?
                               SparsityTools::Partitioner::zoltan :
                               SparsityTools::Partitioner::metis);
    return owner;
  }

  std::vector<std::vector<unsigned int>>
  cells_of_parts(const SerialMesh                &mesh,
                 const std::vector<unsigned int> &owner,
                 const unsigned int               n_parts)
  {
    // the parts at each vertex (as a sorted list of vertex-part pairs)
    std::vector<std::pair<unsigned int, unsigned int>> at_vertex;
    at_vertex.reserve(4 * mesh.n_cells());
    for (unsigned int c = 0; c < mesh.n_cells(); ++c)
      for (const unsigned int v : mesh.cells[c])
        at_vertex.emplace_back(v, owner[c]);
    std::sort(at_vertex.begin(), at_vertex.end());
    at_vertex.erase(std::unique(at_vertex.begin(), at_vertex.end()),
                    at_vertex.end());
    std::vector<std::size_t> first(mesh.vertices.size() + 1, 0);
    for (const auto &[v, p] : at_vertex)
      ++first[v + 1];
    for (std::size_t v = 0; v < mesh.vertices.size(); ++v)
      first[v + 1] += first[v];

    // a cell belongs to every part at one of its vertices
    std::vector<std::vector<unsigned int>> cells(n_parts);
    std::vector<unsigned int>              parts;
    for (unsigned int c = 0; c < mesh.n_cells(); ++c)
      {
        parts.clear();
        for (const unsigned int v : mesh.cells[c])
          for (std::size_t k = first[v]; k < first[v + 1]; ++k)
            parts.push_back(at_vertex[k].second);
        std::sort(parts.begin(), parts.end());
        parts.erase(std::unique(parts.begin(), parts.end()), parts.end());
        for (const unsigned int p : parts)
          cells[p].push_back(c);
      }
    return cells;
  }

  MeshPart
  extract_part(const SerialMesh                &mesh,
               const std::vector<unsigned int> &owner,
               const std::vector<unsigned int> &cells)
  {
    MeshPart                  part;
    std::vector<unsigned int> used;
    used.reserve(4 * cells.size());
    for (const unsigned int c : cells)
      used.insert(used.end(), mesh.cells[c].begin(), mesh.cells[c].end());
    std::sort(used.begin(), used.end());
    used.erase(std::unique(used.begin(), used.end()), used.end());
    part.vertices.reserve(used.size());
    for (const unsigned int v : used)
      part.vertices.push_back(mesh.vertices[v]);
    const auto local = [&](const unsigned int v) {
      return static_cast<unsigned int>(
        std::lower_bound(used.begin(), used.end(), v) - used.begin());
    };
    part.cells.reserve(cells.size());
    for (const unsigned int c : cells)
      {
        std::array<unsigned int, 4> v;
        for (unsigned int k = 0; k < 4; ++k)
          v[k] = local(mesh.cells[c][k]);
        part.cells.push_back(v);
        part.material_ids.push_back(mesh.material_ids[c]);
        part.face_boundary_ids.push_back(mesh.face_boundary_ids[c]);
        part.global_ids.push_back(c);
        part.owners.push_back(owner[c]);
      }
    return part;
  }

  TriangulationDescription::Description<3, 3>
  make_description(const MeshPart &part, const MPI_Comm comm)
  {
    TriangulationDescription::Description<3, 3> d;
    d.comm                 = comm;
    d.settings             = TriangulationDescription::default_setting;
    d.smoothing            = Triangulation<3>::none;
    d.coarse_cell_vertices = part.vertices;
    d.coarse_cell_index_to_coarse_cell_id = part.global_ids;
    d.coarse_cells.reserve(part.cells.size());
    d.cell_infos.resize(1);
    d.cell_infos[0].reserve(part.cells.size());
    for (std::size_t c = 0; c < part.cells.size(); ++c)
      {
        dealii::CellData<3> cell(4);
        std::copy(part.cells[c].begin(),
                  part.cells[c].end(),
                  cell.vertices.begin());
        cell.material_id = part.material_ids[c];
        cell.manifold_id = numbers::flat_manifold_id;
        d.coarse_cells.push_back(std::move(cell));

        TriangulationDescription::CellData<3> info;
        info.id = CellId(part.global_ids[c], 0, nullptr).to_binary<3>();
        info.subdomain_id       = part.owners[c];
        info.level_subdomain_id = numbers::artificial_subdomain_id;
        info.manifold_id        = numbers::flat_manifold_id;
        info.manifold_line_ids.fill(numbers::flat_manifold_id);
        info.manifold_quad_ids.fill(numbers::flat_manifold_id);
        for (unsigned int f = 0; f < 4; ++f)
          if (part.face_boundary_ids[c][f] !=
              numbers::internal_face_boundary_id)
            info.boundary_ids.emplace_back(f, part.face_boundary_ids[c][f]);
        d.cell_infos[0].push_back(std::move(info));
      }
    return d;
  }

  namespace
  {
    constexpr int part_tag = 3147; // distinct from deal.II's internal tags

    // A vector of trivially copyable entries as bytes, in messages of at
    // most 1 GiB (MPI counts are int).
    template <typename T>
    void
    send_vector(const std::vector<T> &v, const int dest, const MPI_Comm comm)
    {
      static_assert(std::is_trivially_copyable_v<T>);
      const std::uint64_t n = v.size();
      MPI_Send(&n, 1, MPI_UINT64_T, dest, part_tag, comm);
      const char       *p     = reinterpret_cast<const char *>(v.data());
      const std::size_t bytes = n * sizeof(T), chunk = std::size_t(1) << 30;
      for (std::size_t b = 0; b < bytes; b += chunk)
        MPI_Send(p + b,
                 static_cast<int>(std::min(chunk, bytes - b)),
                 MPI_BYTE,
                 dest,
                 part_tag,
                 comm);
    }

    // the header rank 0 sends instead of a part it could not make
    constexpr std::uint64_t no_part = ~std::uint64_t(0);

    template <typename T>
    void
    receive_vector(std::vector<T> &v, const MPI_Comm comm)
    {
      std::uint64_t n = 0;
      MPI_Recv(&n, 1, MPI_UINT64_T, 0, part_tag, comm, MPI_STATUS_IGNORE);
      if (n == no_part)
        throw std::runtime_error(
          "rank 0 could not make this rank's part of the mesh (see its "
          "message)");
      v.resize(n);
      char             *p     = reinterpret_cast<char *>(v.data());
      const std::size_t bytes = n * sizeof(T), chunk = std::size_t(1) << 30;
      for (std::size_t b = 0; b < bytes; b += chunk)
        MPI_Recv(p + b,
                 static_cast<int>(std::min(chunk, bytes - b)),
                 MPI_BYTE,
                 0,
                 part_tag,
                 comm,
                 MPI_STATUS_IGNORE);
    }

    template <typename F>
    void
    for_each_array(MeshPart &part, F &&f)
    {
      f(part.vertices);
      f(part.cells);
      f(part.material_ids);
      f(part.face_boundary_ids);
      f(part.global_ids);
      f(part.owners);
    }
  } // namespace

  void
  distribute(SerialMesh                                           &serial,
             dealii::parallel::fullydistributed::Triangulation<3> &tria,
             const std::string                                    &partitioner)
  {
    const MPI_Comm     comm    = tria.get_communicator();
    const unsigned int n_ranks = Utilities::MPI::n_mpi_processes(comm);
    const unsigned int rank    = Utilities::MPI::this_mpi_process(comm);
    MeshPart           mine;
    std::string        error; // why this rank has no part
    if (rank == 0)
      {
        // ranks 1 .. unserved still wait for their part: if rank 0 fails
        // (a bad partition, out of memory), they get the no-part header
        unsigned int unserved = n_ranks - 1;
        try
          {
            const auto owner = partition_cells(serial, n_ranks, partitioner);
            auto       cells = cells_of_parts(serial, owner, n_ranks);
            for (unsigned int r = n_ranks; r-- > 0;)
              {
                MeshPart part = extract_part(serial, owner, cells[r]);
                std::vector<unsigned int>().swap(cells[r]);
                if (r == 0)
                  mine = std::move(part);
                else
                  {
                    for_each_array(part,
                                   [&](auto &v) { send_vector(v, r, comm); });
                    unserved = r - 1;
                  }
              }
          }
        catch (const std::exception &e)
          {
            error = e.what();
            for (unsigned int q = 1; q <= unserved; ++q)
              MPI_Send(&no_part, 1, MPI_UINT64_T, q, part_tag, comm);
          }
        serial.clear();
      }
    else
      {
        try
          {
            for_each_array(mine, [&](auto &v) { receive_vector(v, comm); });
          }
        catch (const std::bad_alloc &)
          {
            // rank 0 goes on sending: no way back but to end every rank
            std::cerr << "clbc: rank " << rank
                      << " has no memory for its part of the mesh" << std::endl;
            MPI_Abort(comm, 1);
          }
        catch (const std::runtime_error &e) // the no-part header
          {
            error = e.what();
          }
      }
    // every rank, served or not, learns of a failure before the collective
    // create_triangulation
    if (Utilities::MPI::max(error.empty() ? 0 : 1, comm) != 0)
      throw Agreed<std::runtime_error>(
        "distributing the mesh over the ranks: " +
        (error.empty() ? std::string("another rank failed (see rank 0)") :
                         error));
    auto description = make_description(mine, comm);
    mine             = MeshPart();
    tria.create_triangulation(description);
  }
} // namespace clbc::mesh
