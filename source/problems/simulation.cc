#include <clbc/io/files.h>
#include <clbc/mesh/mesh_distribution.h>
#include <clbc/mesh/mesh_parts.h>
#include <clbc/model/fracture_law.h>
#include <clbc/problems/simulation.h>
#include <clbc/utilities/agreed_error.h>
#include <clbc/utilities/memory_usage.h>

#include <deal.II/base/mpi.h>
#include <deal.II/base/timer.h>

#include <algorithm>
#include <cstdint>
#include <filesystem>
#include <limits>
#include <sstream>

namespace clbc::problems
{
  using namespace dealii;

  Simulation::Simulation(const Parameters   &prm,
                         MPI_Comm            comm,
                         ConditionalOStream &log)
    : prm(prm)
    , comm(comm)
    , log(log)
    , tria(comm)
  {
    Timer      timer; // progress: the set-up of a large mesh takes a while
    const auto n_ranks = Utilities::MPI::n_mpi_processes(comm);
    const auto memory  = [&]() {
      return utilities::to_string(utilities::memory_usage(comm), n_ranks);
    };
    {
      mesh::SerialMesh  serial;
      const std::string source = prm.mesh.input_file.empty() ?
                                   std::string("built-in box") :
                                   prm.mesh.input_file_resolved;
      log << "Mesh: " << source;
      if (std::filesystem::path(source).extension() == ".geo")
        log << " (meshing with Gmsh at characteristic length "
            << prm.mesh.characteristic_length << " m)";
      log << std::endl;
      const bool split = mesh::is_part_pattern(prm.mesh.input_file);
      if (split) // each rank reads its own parts
        mesh::read_parts(prm.mesh, tria, mesh_info);
      else // rank 0 alone reads (or meshes) and checks the whole mesh
        {
          io::on_root(comm, [&]() {
            serial = mesh::make_serial_mesh(prm.mesh, prm.output.directory);
            mesh_info =
              mesh::check_cells(serial, prm.mesh.degenerate_tolerance, source);
          });
          mesh_info = Utilities::MPI::broadcast(comm, mesh_info, 0);
        }
      log << "  " << mesh_info.n_cells << " tetrahedra, "
          << mesh_info.n_vertices << " vertices, volume "
          << mesh_info.total_volume << " m^3, bounding box " << mesh_info.lower
          << " to " << mesh_info.upper << " (" << timer.wall_time() << " s, "
          << memory() << ")" << std::endl;
      if (split)
        log << "  read in " << mesh_info.n_parts
            << " parts (Gmsh's partition) by "
            << Utilities::MPI::n_mpi_processes(comm) << " rank(s), ghost "
            << "layers found, triangulation made (" << timer.wall_time()
            << " s, " << memory() << ")" << std::endl;
      else
        {
          mesh::distribute(serial, tria, prm.mesh.partitioner);
          log << "  partitioned over " << Utilities::MPI::n_mpi_processes(comm)
              << " rank(s) with " << prm.mesh.partitioner << " ("
              << timer.wall_time() << " s, " << memory() << ")" << std::endl;
        }
    }
    layout = std::make_unique<lattice::DofLayout>(
      tria, lattice::node_ordering(prm.mesh.node_ordering));
    lattice = std::make_unique<lattice::Lattice>(*layout,
                                                 prm.material,
                                                 mesh_info.material_ids);
    log << "  lattice: " << layout->dof_handler().n_dofs()
        << " degrees of freedom, " << lattice->arrays().n_edges()
        << " bonds on rank 0 (" << timer.wall_time() << " s, " << memory()
        << ")" << std::endl;
    // what 'fracture energy' mode made of G_f and f_t, for the user to check
    for (unsigned int g = 0; g < lattice->materials().size(); ++g)
      {
        const auto &m = lattice->materials()[g];
        if (!m.stretch.active())
          continue;
        const double s_min = lattice->min_stretch_scale(g);
        log << "  material id " << lattice->group_material_ids()[g]
            << ", fracture energy law: G_f = " << m.fracture_energy
            << " J/m^2, f_t = " << m.tensile_strength
            << " Pa: cut-off r0 = " << m.shape.r0 << " (strength factor "
            << m.strength_factor
            << (prm.mesh.input_file.empty() ? ", the built-in box's lattice" :
                                              ", an unstructured lattice's")
            << ")"
            << ", crack strain eps_t = " << m.crack_strain
            << ", post-peak stretch s >= " << s_min << " (1: the paper's law)"
            << std::endl;
        const auto &fit = lattice->fracture_law_fit(g);
        log << "    bonds up to " << model::full_share_bond_length(m.stretch)
            << " m take their share of G_f (" << fit.peak_softened_bonds
            << " of " << fit.bonds << " over "
            << model::tail_share_bond_length(m.stretch)
            << " m soften faster from the peak); " << fit.clamped_bonds
            << " are longer (s held at " << m.stretch.s_min
            << "), so the cells take " << 100. * fit.mean_cell_excess
            << " % more on average, " << 100. * fit.max_cell_excess
            << " % at most (refused above "
            << 100. * model::max_cell_energy_excess << " %)" << std::endl;
      }
  }

  std::vector<global_dof_index>
  Simulation::boundary_dofs(const unsigned int boundary_id,
                            const unsigned int component,
                            const std::string &entry) const
  {
    std::vector<global_dof_index> d;
    for (const auto &cell : layout->dof_handler().active_cell_iterators())
      if (!cell->is_artificial())
        for (const auto f : cell->face_indices())
          if (cell->face(f)->at_boundary() &&
              cell->face(f)->boundary_id() == boundary_id)
            for (const auto v : cell->face(f)->vertex_indices())
              d.push_back(cell->face(f)->vertex_dof_index(v, component));
    std::sort(d.begin(), d.end());
    d.erase(std::unique(d.begin(), d.end()), d.end());
    if (Utilities::MPI::sum(d.size(), comm) == 0)
      throw Agreed<std::runtime_error>(
        "entry '" + entry + "': the mesh has no boundary face with id " +
        std::to_string(boundary_id) +
        " (the built-in box and 'Mesh/Boundary ids = bounding box' "
        "number the faces 0 x-min, 1 x-max, 2 y-min, 3 y-max, 4 z-min, 5 z-max)");
    return d;
  }

  std::vector<global_dof_index>
  Simulation::node_set_dofs(const std::string &name,
                            const unsigned int component,
                            const std::string &entry) const
  {
    const auto *box = prm.mesh.node_set(name);
    if (box == nullptr)
      throw Agreed<std::invalid_argument>("entry '" + entry +
                                          "': no node set '" + name +
                                          "' in 'Mesh/Node sets'");
    const double tol = 1e-6 * mesh_info.lower.distance(mesh_info.upper);
    std::vector<global_dof_index> d;
    for (const auto &cell : layout->dof_handler().active_cell_iterators())
      if (!cell->is_artificial())
        for (const auto v : cell->vertex_indices())
          {
            bool inside = true;
            for (unsigned int k = 0; k < 3; ++k)
              inside = inside && cell->vertex(v)[k] >= box->lower[k] - tol &&
                       cell->vertex(v)[k] <= box->upper[k] + tol;
            if (inside)
              d.push_back(cell->vertex_dof_index(v, component));
          }
    std::sort(d.begin(), d.end());
    d.erase(std::unique(d.begin(), d.end()), d.end());
    if (Utilities::MPI::sum(d.size(), comm) == 0)
      {
        std::ostringstream m;
        m << "entry '" << entry << "': node set '" << name << "' (box "
          << box->lower << " to " << box->upper
          << " m in 'Mesh/Node sets') selects no mesh vertex; the mesh spans "
          << mesh_info.lower << " to " << mesh_info.upper << " m";
        throw Agreed<std::invalid_argument>(m.str());
      }
    return d;
  }

  std::vector<global_dof_index>
  Simulation::plane_dofs(const unsigned int axis,
                         const double       value,
                         const unsigned int component) const
  {
    const double tol = 1e-8 * mesh_info.lower.distance(mesh_info.upper);
    std::vector<global_dof_index> d;
    for (const auto &cell : layout->dof_handler().active_cell_iterators())
      if (!cell->is_artificial())
        for (const auto v : cell->vertex_indices())
          if (std::abs(cell->vertex(v)[axis] - value) <= tol)
            d.push_back(cell->vertex_dof_index(v, component));
    std::sort(d.begin(), d.end());
    d.erase(std::unique(d.begin(), d.end()), d.end());
    return d;
  }

  std::vector<global_dof_index>
  Simulation::vertex_dofs(const Point<3>                  &p,
                          const std::vector<unsigned int> &components,
                          const std::string               &entry) const
  {
    const double tol     = 1e-6 * mesh_info.lower.distance(mesh_info.upper);
    double       nearest = std::numeric_limits<double>::max();
    Point<3>     nearest_point;
    std::vector<global_dof_index> d;
    for (const auto &cell : layout->dof_handler().active_cell_iterators())
      if (!cell->is_artificial())
        for (const auto v : cell->vertex_indices())
          {
            const double dist = cell->vertex(v).distance(p);
            if (dist < nearest)
              nearest = dist, nearest_point = cell->vertex(v);
            if (dist <= tol)
              for (const auto c : components)
                d.push_back(cell->vertex_dof_index(v, c));
          }
    std::sort(d.begin(), d.end());
    d.erase(std::unique(d.begin(), d.end()), d.end());
    const double global_nearest = Utilities::MPI::min(nearest, comm);
    if (global_nearest > tol)
      {
        std::ostringstream m;
        m << "entry '" << entry << "': no mesh vertex at (" << p
          << "); the nearest is " << global_nearest << " m away";
        if (nearest == global_nearest)
          m << " at (" << nearest_point << ")";
        throw Agreed<std::runtime_error>(m.str());
      }
    return d;
  }

  double
  Simulation::mean(const lattice::Vector               &u,
                   const std::vector<global_dof_index> &dofs) const
  {
    double       sum = 0.;
    unsigned int n   = 0;
    for (const auto d : dofs)
      if (layout->locally_owned_dofs().is_element(d))
        sum += u(d), ++n;
    return Utilities::MPI::sum(sum, comm) / Utilities::MPI::sum(n, comm);
  }

  void
  Simulation::describe(io::Json &s) const
  {
    s["n_cells"]    = mesh_info.n_cells;
    s["n_vertices"] = mesh_info.n_vertices;
    // counts and ids as JSON integers (14886, not 14886.0)
    s["n_dofs"]  = static_cast<std::uint64_t>(layout->dof_handler().n_dofs());
    s["n_ranks"] = Utilities::MPI::n_mpi_processes(comm);
    s["mesh_source"]  = mesh_info.source;
    s["mesh_volume"]  = mesh_info.total_volume;
    s["material_ids"] = mesh_info.material_ids;
  }
} // namespace clbc::problems
