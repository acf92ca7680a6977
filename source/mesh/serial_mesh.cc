#include <clbc/mesh/msh_check.h>
#include <clbc/mesh/serial_mesh.h>

#include <deal.II/grid/grid_tools.h>
#include <deal.II/grid/reference_cell.h>

#include <algorithm>
#include <cmath>
#include <fstream>
#include <numeric>
#include <stdexcept>

namespace clbc::mesh
{
  using namespace dealii;

  void
  SerialMesh::clear()
  {
    // swap with empty vectors: clear() would keep the capacity
    std::vector<Point<3>>().swap(vertices);
    std::vector<std::array<unsigned int, 4>>().swap(cells);
    std::vector<types::material_id>().swap(material_ids);
    std::vector<std::array<types::boundary_id, 4>>().swap(face_boundary_ids);
  }

  std::pair<Point<3>, Point<3>>
  SerialMesh::bounding_box() const
  {
    Point<3> lo = vertices.at(cells.at(0)[0]), hi = lo;
    for (const auto &cell : cells)
      for (const unsigned int v : cell)
        for (unsigned int d = 0; d < 3; ++d)
          lo[d] = std::min(lo[d], vertices[v][d]),
          hi[d] = std::max(hi[d], vertices[v][d]);
    return {lo, hi};
  }

  std::array<unsigned int, 3>
  face_vertices(const std::array<unsigned int, 4> &cell, const unsigned int f)
  {
    std::array<unsigned int, 3> v;
    for (unsigned int k = 0; k < 3; ++k)
      v[k] = cell[ReferenceCells::Tetrahedron.face_to_cell_vertices(f, k, 1)];
    return v;
  }

  namespace
  {
    // a face by its sorted vertices, and where it comes from
    struct FaceKey
    {
      std::array<unsigned int, 3> v;
      unsigned int                cell;
      unsigned int                face;
    };

    std::array<unsigned int, 3>
    sorted(std::array<unsigned int, 3> v)
    {
      std::sort(v.begin(), v.end());
      return v;
    }
  } // namespace

  std::vector<std::array<unsigned int, 4>>
  face_neighbours(const std::vector<std::array<unsigned int, 4>> &cells)
  {
    const unsigned int none = numbers::invalid_unsigned_int;
    // the faces in the order of one sort by (vertices, cell), in about
    // linear time: counted into buckets by their lowest vertex, then each
    // bucket (some 20 faces) sorted (one sort of all faces was most of the
    // mesh's own share of the set-up)
    unsigned int n_vertices = 0;
    for (const auto &cell : cells)
      for (const unsigned int v : cell)
        n_vertices = std::max(n_vertices, v + 1);
    std::vector<std::size_t> begin(n_vertices + 1, 0);
    for (const auto &cell : cells)
      for (unsigned int f = 0; f < 4; ++f)
        ++begin[sorted(face_vertices(cell, f))[0] + 1];
    for (unsigned int v = 0; v < n_vertices; ++v)
      begin[v + 1] += begin[v];
    std::vector<FaceKey>     faces(4 * cells.size());
    std::vector<std::size_t> next(begin.begin(), begin.end() - 1);
    for (unsigned int c = 0; c < cells.size(); ++c)
      for (unsigned int f = 0; f < 4; ++f)
        {
          const auto key        = sorted(face_vertices(cells[c], f));
          faces[next[key[0]]++] = {key, c, f};
        }
    std::vector<std::size_t>().swap(next);
    for (unsigned int v = 0; v < n_vertices; ++v)
      std::sort(faces.begin() + begin[v],
                faces.begin() + begin[v + 1],
                [](const auto &a, const auto &b) {
                  return a.v < b.v || (a.v == b.v && a.cell < b.cell);
                });
    std::vector<std::array<unsigned int, 4>> neighbour(
      cells.size(), std::array<unsigned int, 4>{{none, none, none, none}});
    for (std::size_t i = 0; i < faces.size();)
      {
        std::size_t j = i + 1;
        while (j < faces.size() && faces[j].v == faces[i].v)
          ++j;
        if (j - i > 2)
          throw std::runtime_error("the mesh has a face shared by " +
                                   std::to_string(j - i) + " cells (cells " +
                                   std::to_string(faces[i].cell) + ", " +
                                   std::to_string(faces[i + 1].cell) + ", " +
                                   std::to_string(faces[i + 2].cell) + ")");
        if (j - i == 2)
          {
            neighbour[faces[i].cell][faces[i].face]         = faces[i + 1].cell;
            neighbour[faces[i + 1].cell][faces[i + 1].face] = faces[i].cell;
          }
        i = j;
      }
    return neighbour;
  }

  SerialMesh
  read_msh(const std::string &file)
  {
    MshEntries        e = read_msh_entries(file);
    SerialMesh        mesh;
    const std::size_t n_vertices = e.node_tags.size();
    mesh.vertices.resize(n_vertices);
    for (std::size_t i = 0; i < n_vertices; ++i)
      mesh.vertices[i] =
        Point<3>(e.coordinates[i][0], e.coordinates[i][1], e.coordinates[i][2]);
    std::vector<std::array<double, 3>>().swap(e.coordinates);
    // node tag -> vertex index (tags are unique and positive: checked)
    std::vector<std::pair<int, unsigned int>> index(n_vertices);
    for (std::size_t i = 0; i < n_vertices; ++i)
      index[i] = {e.node_tags[i], static_cast<unsigned int>(i)};
    std::sort(index.begin(), index.end());
    std::vector<int>().swap(e.node_tags);
    const auto vertex = [&](const int tag) {
      return std::lower_bound(index.begin(),
                              index.end(),
                              std::make_pair(tag, 0u))
        ->second;
    };

    mesh.cells.resize(e.tetrahedra.size());
    mesh.material_ids.resize(e.tetrahedra.size());
    for (std::size_t c = 0; c < e.tetrahedra.size(); ++c)
      {
        auto &cell = mesh.cells[c];
        for (unsigned int k = 0; k < 4; ++k)
          cell[k] = vertex(e.tetrahedra[c][k]);
        mesh.material_ids[c] = e.tetrahedron_physical[c];
        // as GridIn (GridTools::invert_cells_with_negative_measure)
        if (GridTools::cell_measure<3>(
              mesh.vertices, ArrayView<const unsigned int>(cell.data(), 4)) <
            0.)
          std::swap(cell[2], cell[3]);
      }
    std::vector<std::array<int, 4>>().swap(e.tetrahedra);
    std::vector<int>().swap(e.tetrahedron_physical);

    // boundary ids: a triangle's physical tag, else 0 (as deal.II's
    // create_triangulation gives boundary faces without sub-cell data)
    std::vector<std::pair<std::array<unsigned int, 3>, types::boundary_id>>
      tagged(e.triangles.size());
    for (std::size_t t = 0; t < e.triangles.size(); ++t)
      {
        std::array<unsigned int, 3> v;
        for (unsigned int k = 0; k < 3; ++k)
          v[k] = vertex(e.triangles[t][k]);
        tagged[t] = {sorted(v),
                     static_cast<types::boundary_id>(e.triangle_physical[t])};
      }
    std::sort(tagged.begin(), tagged.end());
    const auto neighbour = face_neighbours(mesh.cells);
    mesh.face_boundary_ids.resize(mesh.n_cells());
    for (std::size_t c = 0; c < mesh.n_cells(); ++c)
      for (unsigned int f = 0; f < 4; ++f)
        {
          auto &id = mesh.face_boundary_ids[c][f];
          id       = numbers::internal_face_boundary_id;
          if (neighbour[c][f] != numbers::invalid_unsigned_int)
            continue;
          const auto key = sorted(face_vertices(mesh.cells[c], f));
          const auto t =
            std::lower_bound(tagged.begin(),
                             tagged.end(),
                             std::make_pair(key, types::boundary_id(0)));
          id = (t != tagged.end() && t->first == key) ? t->second : 0;
        }
    return mesh;
  }

  SerialMesh
  from_triangulation(const Triangulation<3> &tria)
  {
    SerialMesh mesh;
    mesh.vertices = tria.get_vertices();
    mesh.cells.reserve(tria.n_active_cells());
    for (const auto &cell : tria.active_cell_iterators())
      {
        if (cell->reference_cell() != ReferenceCells::Tetrahedron)
          throw std::runtime_error("only tetrahedral cells are supported");
        std::array<unsigned int, 4>       v;
        std::array<types::boundary_id, 4> b;
        for (unsigned int k = 0; k < 4; ++k)
          v[k] = cell->vertex_index(k);
        for (unsigned int f = 0; f < 4; ++f)
          b[f] = cell->face(f)->at_boundary() ?
                   cell->face(f)->boundary_id() :
                   numbers::internal_face_boundary_id;
        mesh.cells.push_back(v);
        mesh.material_ids.push_back(cell->material_id());
        mesh.face_boundary_ids.push_back(b);
      }
    return mesh;
  }

  void
  set_bounding_box_boundary_ids(SerialMesh &mesh)
  {
    const auto [lo, hi] = mesh.bounding_box();
    set_bounding_box_boundary_ids(mesh, lo, hi);
  }

  void
  set_bounding_box_boundary_ids(SerialMesh     &mesh,
                                const Point<3> &lo,
                                const Point<3> &hi)
  {
    const double tol = 1e-8 * lo.distance(hi);
    for (std::size_t c = 0; c < mesh.n_cells(); ++c)
      for (unsigned int f = 0; f < 4; ++f)
        {
          auto &id = mesh.face_boundary_ids[c][f];
          if (id == numbers::internal_face_boundary_id)
            continue;
          const auto v = face_vertices(mesh.cells[c], f);
          id           = 6;
          for (unsigned int d = 0; d < 3 && id == 6; ++d)
            for (unsigned int side = 0; side < 2; ++side)
              {
                const double plane = side == 0 ? lo[d] : hi[d];
                bool         on    = true;
                for (const auto k : v)
                  on = on && std::abs(mesh.vertices[k][d] - plane) <= tol;
                if (on)
                  {
                    id = 2 * d + side;
                    break;
                  }
              }
        }
  }
} // namespace clbc::mesh
