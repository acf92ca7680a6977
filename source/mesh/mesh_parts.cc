#include <clbc/mesh/mesh_parts.h>
#include <clbc/mesh/msh_check.h>
#include <clbc/utilities/agreed_error.h>

#include <deal.II/base/mpi.h>
#include <deal.II/grid/grid_tools.h>

#include <algorithm>
#include <array>
#include <charconv>
#include <climits>
#include <filesystem>
#include <fstream>
#include <limits>
#include <new>
#include <sstream>
#include <stdexcept>
#include <type_traits>

namespace clbc::mesh
{
  using namespace dealii;

  unsigned int
  part_count(const std::string &file)
  {
    std::ifstream in(file, std::ios::binary);
    if (!in)
      throw std::runtime_error("cannot open mesh file '" + file +
                               "' (a part of the split mesh)");
    std::string line;
    std::size_t number = 0;
    const auto  trimmed = [](std::string &s) {
      while (!s.empty() && (s.back() == '\r' || s.back() == ' '))
        s.pop_back();
      return s;
    };
    while (std::getline(in, line))
      {
        ++number;
        trimmed(line);
        if (line == "$PartitionedEntities")
          {
            std::string  count;
            unsigned int n = 0;
            if (std::getline(in, count))
              {
                trimmed(count);
                const auto r =
                  std::from_chars(count.data(), count.data() + count.size(), n);
                if (r.ec == std::errc() && r.ptr == count.data() + count.size() &&
                    n > 0)
                  return n;
              }
            throw std::runtime_error(file + ":" + std::to_string(number + 1) +
                                     ": expected the number of parts after "
                                     "$PartitionedEntities");
          }
        if (line == "$Nodes" || line == "$Elements")
          break;
      }
    throw std::runtime_error(
      "'" + file +
      "' is not a part of a mesh split by Gmsh (no $PartitionedEntities "
      "before $Nodes): split the mesh with 'gmsh MESH.msh -0 -part N "
      "-part_split -format msh41 -o NAME.msh' (files NAME_1.msh ... "
      "NAME_N.msh) and set Mesh/Input file = NAME_*.msh, or name a whole "
      "mesh without a *");
  }

  std::pair<unsigned int, unsigned int>
  parts_of_rank(const unsigned int rank,
                const unsigned int n_ranks,
                const unsigned int n_parts)
  {
    const auto first = [&](const std::uint64_t r) {
      return static_cast<unsigned int>((r * n_parts + n_ranks - 1) / n_ranks);
    };
    return {first(rank), first(rank + 1)};
  }

  namespace
  {
    constexpr int exchange_tag = 3148; // distinct from deal.II's and 3147

    // Collective: send[q] to rank q, what each rank sent here back (by
    // rank), as bytes in messages of at most 1 GiB (MPI counts are int).
    template <typename T>
    std::vector<std::vector<T>>
    exchange_with_ranks(const std::vector<std::vector<T>> &send, const MPI_Comm comm)
    {
      static_assert(std::is_trivially_copyable_v<T>);
      const unsigned int         n = Utilities::MPI::n_mpi_processes(comm);
      std::vector<std::uint64_t> n_send(n), n_receive(n);
      for (unsigned int q = 0; q < n; ++q)
        n_send[q] = send[q].size();
      MPI_Alltoall(n_send.data(),
                   1,
                   MPI_UINT64_T,
                   n_receive.data(),
                   1,
                   MPI_UINT64_T,
                   comm);
      std::vector<std::vector<T>> received(n);
      std::vector<MPI_Request>    requests;
      // one request per chunk of at most 1 GiB of `bytes` from p, to or
      // from rank q
      const auto post = [&](auto *p, const std::size_t bytes, const int q,
                            auto &&mpi_call) {
        constexpr std::size_t chunk = std::size_t(1) << 30;
        for (std::size_t b = 0; b < bytes; b += chunk)
          {
            requests.emplace_back();
            mpi_call(p + b,
                     static_cast<int>(std::min(chunk, bytes - b)),
                     MPI_BYTE,
                     q,
                     exchange_tag,
                     comm,
                     &requests.back());
          }
      };
      for (unsigned int q = 0; q < n; ++q)
        {
          received[q].resize(n_receive[q]);
          post(reinterpret_cast<char *>(received[q].data()),
               n_receive[q] * sizeof(T),
               q,
               MPI_Irecv);
        }
      for (unsigned int q = 0; q < n; ++q)
        post(reinterpret_cast<const char *>(send[q].data()),
             send[q].size() * sizeof(T),
             q,
             MPI_Isend);
      MPI_Waitall(static_cast<int>(requests.size()),
                  requests.data(),
                  MPI_STATUSES_IGNORE);
      return received;
    }

    // A cell of this rank's parts.
    struct OwnedCell
    {
      long long tag; // Gmsh element tag
      int       nodes[4];
      int       physical;
    };

    // A cell as its owner sends it to the ranks that share one of its
    // nodes: with their positions.
    struct GhostCell
    {
      long long tag;
      int       nodes[4];
      int       physical;
      double    x[12];
    };

    // Node tag -> position in a list of distinct tags: a table for the
    // usual dense tags, else a sorted search.
    class TagIndex
    {
    public:
      explicit TagIndex(const std::vector<int> &tags)
      {
        int max_tag = 0;
        for (const int t : tags)
          max_tag = std::max(max_tag, t);
        if (static_cast<std::size_t>(max_tag) <= 2 * tags.size() + 1024)
          {
            dense.assign(static_cast<std::size_t>(max_tag) + 1, 0);
            for (std::size_t i = 0; i < tags.size(); ++i)
              dense[tags[i]] = static_cast<unsigned int>(i);
          }
        else
          {
            sparse.resize(tags.size());
            for (std::size_t i = 0; i < tags.size(); ++i)
              sparse[i] = {tags[i], static_cast<unsigned int>(i)};
            std::sort(sparse.begin(), sparse.end());
          }
      }

      // `tag` must be one of the tags
      unsigned int
      operator()(const int tag) const
      {
        if (!dense.empty())
          return dense[tag];
        return std::lower_bound(sparse.begin(),
                                sparse.end(),
                                std::make_pair(tag, 0u))
          ->second;
      }

    private:
      std::vector<unsigned int>                 dense;
      std::vector<std::pair<int, unsigned int>> sparse;
    };

    template <typename T>
    T
    sorted(T v)
    {
      std::sort(v.begin(), v.end());
      return v;
    }
  } // namespace

  MeshPart
  read_mesh_part(const std::string &pattern,
                 const double       degenerate_tolerance,
                 const bool         boundary_ids_from_bounding_box,
                 const MPI_Comm     comm,
                 MeshInfo          &info)
  {
    const unsigned int n_ranks = Utilities::MPI::n_mpi_processes(comm);
    const unsigned int rank    = Utilities::MPI::this_mpi_process(comm);
    std::string        error;

    // 1. This rank's parts: nodes (by tag), tetrahedra (oriented as
    // read_msh turns them), boundary triangles.
    std::vector<std::pair<int, Point<3>>> nodes; // tag, position
    std::vector<OwnedCell>                owned;
    std::vector<std::array<int, 3>>       triangles; // sorted node tags
    std::vector<int>                      triangle_physical;
    std::string                           source = pattern;
    // the number of parts from part 1, read by rank 0 alone
    unsigned int n_parts = 0;
    if (rank == 0)
      try
        {
          n_parts = part_count(part_file(pattern, 1));
        }
      catch (const std::exception &e)
        {
          error = e.what();
        }
    throw_if_any(comm, error);
    n_parts = Utilities::MPI::broadcast(comm, n_parts, 0);
    try
      {
        if (n_parts < n_ranks)
          throw std::runtime_error(
            "Mesh/Input file '" + pattern + "': the mesh is split into " +
            std::to_string(n_parts) + " parts, fewer than the " +
            std::to_string(n_ranks) +
            " MPI ranks: run on at most as many ranks as parts, or split it "
            "into more (gmsh -part N -part_split)");
        const auto [first, last] = parts_of_rank(rank, n_ranks, n_parts);
        for (unsigned int k = first + 1; k <= last; ++k)
          {
            const std::string file = part_file(pattern, k);
            source = k == first + 1 ? file : source + ", " + file;
            MshContents c;
            MshEntries  e = read_msh_entries(file, &c, true);
            if (c.n_partitions != n_parts || c.partition != k)
              throw std::runtime_error(
                file + ": holds part " + std::to_string(c.partition) + " of " +
                std::to_string(c.n_partitions) + ", where part " +
                std::to_string(k) + " of " + std::to_string(n_parts) +
                " (as in " + part_file(pattern, 1) +
                ") belongs: the files come from different splits");
            const TagIndex    index(e.node_tags);
            std::vector<char> used(e.node_tags.size(), 0); // by a tetrahedron
            const auto        position = [&](const int tag) {
              const unsigned int i = index(tag);
              used[i]              = 1;
              const auto &x = e.coordinates[i];
              return Point<3>(x[0], x[1], x[2]);
            };
            std::vector<Point<3>>             X(4);
            const std::array<unsigned int, 4> local = {{0, 1, 2, 3}};
            for (std::size_t c = 0; c < e.tetrahedra.size(); ++c)
              {
                OwnedCell cell;
                cell.tag      = e.tetrahedron_tags[c];
                cell.physical = e.tetrahedron_physical[c];
                for (unsigned int v = 0; v < 4; ++v)
                  X[v] = position(e.tetrahedra[c][v]);
                // as read_msh (GridTools::invert_cells_with_negative_measure)
                const bool turn =
                  GridTools::cell_measure<3>(
                    X, ArrayView<const unsigned int>(local.data(), 4)) < 0.;
                std::array<int, 4> n = e.tetrahedra[c];
                if (turn)
                  std::swap(n[2], n[3]), std::swap(X[2], X[3]);
                for (unsigned int v = 0; v < 4; ++v)
                  cell.nodes[v] = n[v];
                owned.push_back(cell);
              }
            for (std::size_t i = 0; i < used.size(); ++i)
              if (used[i])
                nodes.emplace_back(e.node_tags[i],
                                   Point<3>(e.coordinates[i][0],
                                            e.coordinates[i][1],
                                            e.coordinates[i][2]));
            triangles.insert(triangles.end(),
                             e.triangles.begin(),
                             e.triangles.end());
            triangle_physical.insert(triangle_physical.end(),
                                     e.triangle_physical.begin(),
                                     e.triangle_physical.end());
          }
      }
    catch (const std::bad_alloc &)
      {
        error = source + ": no memory to read this rank's part of the mesh";
      }
    catch (const std::exception &e)
      {
        error = e.what();
      }
    throw_if_any(comm, error);

    // the nodes of this rank's cells, once each, by tag
    const auto by_tag = [](const auto &a, const auto &b) {
      return a.first < b.first;
    };
    const auto same_tag = [](const auto &a, const auto &b) {
      return a.first == b.first;
    };
    // each node once: the copies of one tag (in several parts, or a ghost's)
    // at one position, else the parts come from different splits
    const auto merge_nodes = [&](const bool stable) {
      if (stable)
        std::stable_sort(nodes.begin(), nodes.end(), by_tag);
      else
        std::sort(nodes.begin(), nodes.end(), by_tag);
      for (std::size_t i = 1; i < nodes.size() && error.empty(); ++i)
        if (nodes[i].first == nodes[i - 1].first &&
            nodes[i].second != nodes[i - 1].second)
          {
            std::ostringstream m;
            m << pattern << ": the node tag " << nodes[i].first
              << " is at (" << nodes[i - 1].second << ") in one part and at ("
              << nodes[i].second
              << ") in another: the files come from different splits";
            error = m.str();
          }
      nodes.erase(std::unique(nodes.begin(), nodes.end(), same_tag),
                  nodes.end());
    };
    merge_nodes(false);
    throw_if_any(comm, error);

    // 2. Which ranks share each node: a directory, node tag t on rank
    // t mod n_ranks, collects the ranks that have t and tells each of them
    // the others.
    std::uint64_t n_distinct_nodes = 0; // of the whole mesh, summed below
    std::vector<std::pair<int, int>> sharers; // (node tag, other rank)
    {
      std::vector<std::vector<int>> to_directory(n_ranks);
      for (const auto &n : nodes)
        to_directory[n.first % n_ranks].push_back(n.first);
      const auto at_directory = exchange_with_ranks(to_directory, comm);
      std::vector<std::vector<int>>().swap(to_directory);
      std::vector<std::pair<int, int>> holders; // (tag, rank)
      for (unsigned int q = 0; q < n_ranks; ++q)
        for (const int t : at_directory[q])
          holders.emplace_back(t, static_cast<int>(q));
      std::sort(holders.begin(), holders.end());
      std::vector<std::vector<std::array<int, 2>>> reply(n_ranks);
      for (std::size_t i = 0; i < holders.size();)
        {
          std::size_t j = i + 1;
          while (j < holders.size() && holders[j].first == holders[i].first)
            ++j;
          ++n_distinct_nodes;
          for (std::size_t a = i; j - i > 1 && a < j; ++a)
            for (std::size_t b = i; b < j; ++b)
              if (a != b)
                reply[holders[a].second].push_back(
                  {{holders[i].first, holders[b].second}});
          i = j;
        }
      for (auto &from : exchange_with_ranks(reply, comm))
        for (const auto &[t, q] : from)
          sharers.emplace_back(t, q);
      std::sort(sharers.begin(), sharers.end());
    }

    // 3. The ghost layer: each rank sends each cell to the ranks that share
    // one of its nodes.
    std::vector<std::vector<GhostCell>> sent(n_ranks);
    {
      std::vector<int> to;
      for (const auto &cell : owned)
        {
          to.clear();
          for (const int t : cell.nodes)
            for (auto s = std::lower_bound(sharers.begin(),
                                           sharers.end(),
                                           std::make_pair(t, INT_MIN));
                 s != sharers.end() && s->first == t;
                 ++s)
              to.push_back(s->second);
          std::sort(to.begin(), to.end());
          to.erase(std::unique(to.begin(), to.end()), to.end());
          if (to.empty())
            continue;
          GhostCell g;
          g.tag      = cell.tag;
          g.physical = cell.physical;
          for (unsigned int v = 0; v < 4; ++v)
            {
              g.nodes[v]    = cell.nodes[v];
              const auto &x = std::lower_bound(nodes.begin(),
                                               nodes.end(),
                                               std::make_pair(cell.nodes[v],
                                                              Point<3>()),
                                               by_tag)
                                ->second;
              for (unsigned int d = 0; d < 3; ++d)
                g.x[3 * v + d] = x[d];
            }
          for (const int q : to)
            sent[q].push_back(g);
        }
      std::vector<std::pair<int, int>>().swap(sharers);
    }
    const auto ghosts = exchange_with_ranks(sent, comm);
    // what step 6 needs of the sent cells: their tags
    std::vector<std::vector<long long>> sent_tags(n_ranks);
    for (unsigned int q = 0; q < n_ranks; ++q)
      {
        for (const auto &cell : sent[q])
          sent_tags[q].push_back(cell.tag);
        std::vector<GhostCell>().swap(sent[q]);
      }

    // 4. The part: its vertices and cells (owned and ghost) by tag.
    MeshPart part;
    for (const auto &from : ghosts)
      for (const auto &cell : from)
        for (unsigned int v = 0; v < 4; ++v)
          nodes.emplace_back(cell.nodes[v],
                             Point<3>(cell.x[3 * v],
                                      cell.x[3 * v + 1],
                                      cell.x[3 * v + 2]));
    merge_nodes(true); // its error is thrown after step 5, on every rank
    part.vertices.reserve(nodes.size());
    std::vector<int> vertex_tags;
    vertex_tags.reserve(nodes.size());
    for (const auto &n : nodes)
      part.vertices.push_back(n.second), vertex_tags.push_back(n.first);
    std::vector<std::pair<int, Point<3>>>().swap(nodes);
    const TagIndex vertex(vertex_tags);
    // (element tag, owner, index in owned or in ghosts[owner])
    std::vector<std::array<long long, 3>> order;
    order.reserve(owned.size());
    for (std::size_t i = 0; i < owned.size(); ++i)
      order.push_back({{owned[i].tag, rank, static_cast<long long>(i)}});
    for (unsigned int q = 0; q < n_ranks; ++q)
      for (std::size_t i = 0; i < ghosts[q].size(); ++i)
        order.push_back({{ghosts[q][i].tag, q, static_cast<long long>(i)}});
    std::sort(order.begin(), order.end());
    std::vector<unsigned int> owned_index(owned.size()); // in the part
    for (std::size_t c = 0; c < order.size(); ++c)
      {
        if (c > 0 && order[c][0] == order[c - 1][0] && error.empty())
          error = pattern + ": the element tag " + std::to_string(order[c][0]) +
                  " is a tetrahedron of two parts (read by ranks " +
                  std::to_string(order[c - 1][1]) + " and " +
                  std::to_string(order[c][1]) +
                  "): the files come from different splits";
        const unsigned int q   = static_cast<unsigned int>(order[c][1]);
        const auto         add = [&](const auto &cell) {
          std::array<unsigned int, 4> v;
          for (unsigned int k = 0; k < 4; ++k)
            v[k] = vertex(cell.nodes[k]);
          part.cells.push_back(v);
          part.material_ids.push_back(cell.physical);
          part.global_ids.push_back(
            static_cast<types::coarse_cell_id>(cell.tag));
          part.owners.push_back(q);
        };
        if (q == rank)
          {
            owned_index[order[c][2]] = static_cast<unsigned int>(c);
            add(owned[order[c][2]]);
          }
        else
          add(ghosts[q][order[c][2]]);
      }
    part.face_boundary_ids.assign(
      part.cells.size(),
      {{numbers::internal_face_boundary_id,
        numbers::internal_face_boundary_id,
        numbers::internal_face_boundary_id,
        numbers::internal_face_boundary_id}});

    // 5. Boundary ids of the owned cells (all their face neighbours are in
    // the part): a triangle's physical tag, else 0, as read_msh.
    SerialMesh mine; // the owned cells, for check_cells
    try
      {
        const auto neighbour = face_neighbours(part.cells);
        std::vector<std::pair<std::array<unsigned int, 3>, int>> tagged;
        tagged.reserve(triangles.size());
        for (std::size_t t = 0; t < triangles.size(); ++t)
          tagged.push_back({sorted(std::array<unsigned int, 3>{
                              {vertex(triangles[t][0]),
                               vertex(triangles[t][1]),
                               vertex(triangles[t][2])}}),
                            triangle_physical[t]});
        std::sort(tagged.begin(), tagged.end());
        std::vector<char> matched(tagged.size(), 0);
        mine.vertices = part.vertices;
        for (std::size_t i = 0; i < owned.size(); ++i)
          {
            const unsigned int c = owned_index[i];
            for (unsigned int f = 0; f < 4; ++f)
              {
                if (neighbour[c][f] != numbers::invalid_unsigned_int)
                  continue;
                const auto key = sorted(face_vertices(part.cells[c], f));
                const auto t   = std::lower_bound(tagged.begin(),
                                                tagged.end(),
                                                std::make_pair(key, INT_MIN));
                auto      &id  = part.face_boundary_ids[c][f];
                id             = 0;
                for (auto u = t; u != tagged.end() && u->first == key; ++u)
                  matched[u - tagged.begin()] = 1,
                                     id = static_cast<types::boundary_id>(
                                       u->second);
              }
          }
        for (std::size_t t = 0; t < tagged.size(); ++t)
          if (!matched[t] && error.empty())
            error = pattern +
                    ": a triangle with physical tag " +
                    std::to_string(tagged[t].second) +
                    " is the interior face between tetrahedra of two parts: "
                    "deal.II reads triangles as boundary faces only (define "
                    "physical groups that leave the inner surface out)";
        for (std::size_t i = 0; i < owned.size(); ++i)
          {
            const unsigned int c = owned_index[i];
            mine.cells.push_back(part.cells[c]);
            mine.material_ids.push_back(part.material_ids[c]);
            mine.face_boundary_ids.push_back(part.face_boundary_ids[c]);
          }
      }
    catch (const std::exception &e)
      {
        if (error.empty())
          error = source + ": " + e.what();
      }
    throw_if_any(comm, error);

    // the statistics of the whole mesh, and the bounding-box boundary ids
    try
      {
        info = check_cells(mine, degenerate_tolerance, source);
      }
    catch (const std::exception &e)
      {
        error = e.what();
      }
    throw_if_any(comm, error);
    for (unsigned int d = 0; d < 3; ++d)
      {
        info.lower[d] = Utilities::MPI::min(info.lower[d], comm);
        info.upper[d] = Utilities::MPI::max(info.upper[d], comm);
      }
    if (boundary_ids_from_bounding_box)
      {
        set_bounding_box_boundary_ids(mine, info.lower, info.upper);
        for (std::size_t i = 0; i < owned.size(); ++i)
          part.face_boundary_ids[owned_index[i]] = mine.face_boundary_ids[i];
      }
    info.source  = pattern;
    info.n_parts = n_parts;
    info.n_cells =
      Utilities::MPI::sum(static_cast<std::uint64_t>(info.n_cells), comm);
    info.n_vertices   = Utilities::MPI::sum(n_distinct_nodes, comm);
    info.total_volume = Utilities::MPI::sum(info.total_volume, comm);
    info.min_volume   = Utilities::MPI::min(info.min_volume, comm);
    info.max_volume   = Utilities::MPI::max(info.max_volume, comm);
    info.min_shape_quality =
      Utilities::MPI::min(info.min_shape_quality, comm);
    {
      std::vector<unsigned int> ids;
      for (const auto &from : Utilities::MPI::all_gather(comm, info.material_ids))
        ids.insert(ids.end(), from.begin(), from.end());
      std::sort(ids.begin(), ids.end());
      ids.erase(std::unique(ids.begin(), ids.end()), ids.end());
      info.material_ids = ids;
    }

    // 6. The ghost cells' boundary ids, from their owners, in the order the
    // cells were sent.
    {
      std::vector<std::vector<std::array<types::boundary_id, 4>>> ids(n_ranks);
      // the owned cells by tag, to find each sent cell's part index
      std::vector<std::pair<long long, unsigned int>> by_cell_tag;
      for (std::size_t i = 0; i < owned.size(); ++i)
        by_cell_tag.emplace_back(owned[i].tag, owned_index[i]);
      std::sort(by_cell_tag.begin(), by_cell_tag.end());
      for (unsigned int q = 0; q < n_ranks; ++q)
        for (const long long tag : sent_tags[q])
          ids[q].push_back(
            part.face_boundary_ids[std::lower_bound(by_cell_tag.begin(),
                                                    by_cell_tag.end(),
                                                    std::make_pair(tag, 0u))
                                     ->second]);
      const auto received = exchange_with_ranks(ids, comm);
      for (std::size_t c = 0; c < order.size(); ++c)
        {
          const unsigned int q = static_cast<unsigned int>(order[c][1]);
          if (q != rank)
            part.face_boundary_ids[c] = received[q][order[c][2]];
        }
    }
    return part;
  }

  unsigned int
  read_parts(const MeshParameters                                 &prm,
             dealii::parallel::fullydistributed::Triangulation<3> &tria,
             MeshInfo                                             &info)
  {
    MeshPart part = read_mesh_part(prm.input_file_resolved,
                                   prm.degenerate_tolerance,
                                   prm.boundary_ids_from_bounding_box,
                                   tria.get_communicator(),
                                   info);
    auto description = make_description(part, tria.get_communicator());
    part             = MeshPart();
    tria.create_triangulation(description);
    return info.n_parts;
  }
} // namespace clbc::mesh
