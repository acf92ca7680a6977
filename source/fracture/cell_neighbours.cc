#include <clbc/fracture/cell_neighbours.h>

#include <deal.II/distributed/tria_base.h>

#include <algorithm>
#include <stdexcept>

namespace clbc::fracture
{
  using namespace dealii;

  CellNeighbours::CellNeighbours(const lattice::Lattice &lattice)
  {
    const auto &dofs = lattice.layout().dof_handler();
    const auto *tria = dynamic_cast<const parallel::TriangulationBase<3> *>(
      &dofs.get_triangulation());
    if (tria == nullptr)
      throw std::logic_error("CellNeighbours: the triangulation is not a "
                             "parallel one");
    const auto partitioner =
      tria->global_active_cell_index_partitioner().lock();
    values.reinit(partitioner);
    n_owned = partitioner->locally_owned_size();

    const auto        &active  = lattice.cell_active_index();
    const unsigned int n_cells = active.size();
    std::vector<int>   flat_of_active(tria->n_active_cells(), -1);
    for (unsigned int c = 0; c < n_cells; ++c)
      flat_of_active[active[c]] = c;

    neighbour.assign(4 * n_cells, boundary);
    owned_element.assign(n_cells, 0);
    for (const auto &cell : dofs.active_cell_iterators())
      {
        if (!cell->is_locally_owned())
          continue;
        const int c = flat_of_active[cell->active_cell_index()];
        owned_element[c] =
          partitioner->global_to_local(cell->global_active_cell_index());
        for (const unsigned int f : cell->face_indices())
          {
            // the vertex not on face f
            unsigned int opposite = 4;
            for (unsigned int v = 0; v < 4 && opposite == 4; ++v)
              {
                bool on_face = false;
                for (const unsigned int w : cell->face(f)->vertex_indices())
                  on_face |=
                    cell->face(f)->vertex_index(w) == cell->vertex_index(v);
                if (!on_face)
                  opposite = v;
              }
            if (opposite == 4)
              throw std::logic_error(
                "CellNeighbours: a face holds every vertex");
            // the lattice sorts each cell's nodes: its slot of that vertex
            const int node =
              lattice.layout().node_of_dof(cell->vertex_dof_index(opposite, 0));
            const int *nodes = &lattice.arrays().cell_nodes[4 * c];
            const int  slot  = std::find(nodes, nodes + 4, node) - nodes;
            if (slot == 4)
              throw std::logic_error(
                "CellNeighbours: a vertex not in the lattice cell");
            int &n = neighbour[4 * c + slot];
            if (cell->at_boundary(f))
              n = boundary;
            else if (cell->neighbor(f)->is_locally_owned())
              n = flat_of_active[cell->neighbor(f)->active_cell_index()];
            else
              n = -2 - int(partitioner->global_to_local(
                             cell->neighbor(f)->global_active_cell_index()) -
                           n_owned);
          }
      }
  }

  void
  CellNeighbours::exchange(const std::vector<std::uint8_t> &flag)
  {
    values.zero_out_ghost_values();
    for (unsigned int c = 0; c < flag.size(); ++c)
      values.local_element(owned_element[c]) = flag[c];
    values.update_ghost_values();
  }
} // namespace clbc::fracture
