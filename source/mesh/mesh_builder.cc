#include <clbc/mesh/mesh_builder.h>
#include <clbc/mesh/msh_check.h>
#include <clbc/model/cell_kernel.h>

#include <deal.II/base/mpi.h>
#include <deal.II/grid/grid_generator.h>
#include <deal.II/grid/grid_in.h>
#include <deal.II/grid/grid_tools.h>
#include <deal.II/grid/tria_description.h>

#include <gmsh.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <sstream>

namespace clbc::mesh
{
  using namespace dealii;

  namespace
  {
    // Meshes a .geo file with the Gmsh API and writes an ASCII msh 4 file.
    // The file is read through a small wrapper that first defines
    // 'characteristic_length', Gmsh's Min/Max sizes and the user's geometry
    // variables, so that a graded .geo can override the sizes itself.
    void
    mesh_geo_file(const MeshParameters &prm, const std::string &msh)
    {
      const std::string &geo     = prm.input_file_resolved;
      const std::string  wrapper = msh.substr(0, msh.size() - 4) + ".wrapper.geo";
      {
        std::ofstream w(wrapper);
        w.precision(17);
        const double h = prm.characteristic_length;
        w << "characteristic_length = " << h << ";\n"
          << "Mesh.CharacteristicLengthMin = " << h << ";\n"
          << "Mesh.CharacteristicLengthMax = " << h << ";\n";
        for (const auto &[name, value] : prm.geometry_parameters)
          w << name << " = " << value << ";\n";
        w << "Include \"" << std::filesystem::absolute(geo).string() << "\";\n";
        if (!w)
          throw std::runtime_error("cannot write '" + wrapper + "'");
      }
      gmsh::initialize();
      try
        {
          gmsh::option::setNumber("General.Terminal", 0);
          gmsh::option::setNumber("General.NumThreads", 1);
          gmsh::open(wrapper);
          gmsh::model::mesh::generate(3);
          gmsh::option::setNumber("Mesh.MshFileVersion", 4.1);
          gmsh::option::setNumber("Mesh.Binary", 0);
          const std::string tmp = msh.substr(0, msh.size() - 4) + ".part.msh";
          gmsh::write(tmp);
          std::filesystem::rename(tmp, msh);
        }
      catch (...)
        {
          std::string err;
          try
            {
              gmsh::logger::getLastError(err);
            }
          catch (...)
            {}
          gmsh::finalize();
          std::filesystem::remove(wrapper);
          throw std::runtime_error("Gmsh could not mesh '" + geo + "': " +
                                   (err.empty() ? "unknown error" : err));
        }
      gmsh::finalize();
      std::filesystem::remove(wrapper);
    }

    void
    read_msh_file(const std::string &file, Triangulation<3> &tria)
    {
      // deal.II's reader asserts, crashes, hangs or allocates without bound
      // on some damaged files: it gets a file only after check_msh, and reads
      // from memory exactly the text that was checked.
      const std::string text = read_checked_msh(file);
      struct Buffer : std::streambuf
      {
        explicit Buffer(const std::string &s)
        {
          char *p = const_cast<char *>(s.data()); // read only
          setg(p, p, p + s.size());
        }
      } buffer(text);
      std::istream in(&buffer);
      GridIn<3>    grid_in;
      grid_in.attach_triangulation(tria);
      try
        {
          grid_in.read_msh(in);
        }
      catch (const ExceptionBase &e)
        {
          std::ostringstream m;
          e.print_info(m);
          throw std::runtime_error(
            "cannot read mesh file '" + file +
            "' (Gmsh ASCII format 2 or 4 with tetrahedra expected): " +
            m.str());
        }
      catch (const std::exception &e)
        {
          throw std::runtime_error("cannot read mesh file '" + file +
                                   "': " + e.what());
        }
      if (tria.n_active_cells() == 0)
        throw std::runtime_error("mesh file '" + file + "' holds no 3D cells");
    }
  } // namespace

  void
  set_bounding_box_boundary_ids(Triangulation<3> &tria)
  {
    const auto   box = GridTools::compute_bounding_box(tria);
    const auto   lo  = box.get_boundary_points().first;
    const auto   hi  = box.get_boundary_points().second;
    const double tol = 1e-8 * lo.distance(hi);
    for (const auto &cell : tria.active_cell_iterators())
      for (const auto f : cell->face_indices())
        if (cell->face(f)->at_boundary())
          {
            types::boundary_id id = 6;
            for (unsigned int d = 0; d < 3 && id == 6; ++d)
              for (unsigned int side = 0; side < 2; ++side)
                {
                  const double plane = side == 0 ? lo[d] : hi[d];
                  bool         on    = true;
                  for (const auto v : cell->face(f)->vertex_indices())
                    on = on &&
                         std::abs(cell->face(f)->vertex(v)[d] - plane) <= tol;
                  if (on)
                    {
                      id = 2 * d + side;
                      break;
                    }
                }
            cell->face(f)->set_boundary_id(id);
          }
  }

  void
  make_serial_mesh(const MeshParameters   &prm,
                   Triangulation<3>         &tria,
                   const std::string        &scratch_directory)
  {
    if (prm.input_file.empty())
      {
        GridGenerator::subdivided_hyper_rectangle_with_simplices(
          tria, prm.box_subdivisions, prm.box_lower, prm.box_upper, false);
        set_bounding_box_boundary_ids(tria);
        return;
      }
    std::string msh = prm.input_file_resolved;
    if (std::filesystem::path(msh).extension() == ".geo")
      {
        const std::string out =
          (std::filesystem::path(scratch_directory) /
           (std::filesystem::path(msh).stem().string() + ".msh"))
            .string();
        mesh_geo_file(prm, out);
        try
          {
            read_msh_file(out, tria);
          }
        catch (const std::exception &e)
          {
            throw std::runtime_error(
              "meshing '" + msh +
              "' with Gmsh gave no usable volume mesh: " + e.what());
          }
      }
    else
      read_msh_file(msh, tria);
    if (prm.boundary_ids_from_bounding_box)
      set_bounding_box_boundary_ids(tria);
  }

  MeshInfo
  check_cells(const Triangulation<3> &tria,
              const double            tolerance,
              const std::string      &source)
  {
    MeshInfo info;
    info.source     = source;
    info.n_cells    = tria.n_active_cells();
    info.n_vertices = tria.n_used_vertices();
    // signed volume and shape quality q = 6 sqrt(2) |V| / l_rms^3 (1 for the
    // regular tetrahedron, towards 0 for slivers, needles and flat cells;
    // independent of the cell's size, so a graded mesh passes)
    std::vector<double> volume, quality;
    volume.reserve(info.n_cells);
    quality.reserve(info.n_cells);
    for (const auto &cell : tria.active_cell_iterators())
      {
        if (cell->reference_cell() != ReferenceCells::Tetrahedron)
          throw std::runtime_error(
            source + ": cell " + std::to_string(cell->active_cell_index()) +
            " at " + Utilities::to_string(cell->center()[0]) + ", " +
            Utilities::to_string(cell->center()[1]) + ", " +
            Utilities::to_string(cell->center()[2]) + " is a " +
            cell->reference_cell().to_string() +
            ": only tetrahedral unit cells are supported so far");
        double X[12];
        for (unsigned int v = 0; v < 4; ++v)
          for (unsigned int d = 0; d < 3; ++d)
            X[3 * v + d] = cell->vertex(v)[d];
        double l2 = 0.; // sum of the squared edge lengths
        for (unsigned int a = 0; a < 4; ++a)
          for (unsigned int b = a + 1; b < 4; ++b)
            for (unsigned int d = 0; d < 3; ++d)
              l2 +=
                (X[3 * a + d] - X[3 * b + d]) * (X[3 * a + d] - X[3 * b + d]);
        const double V     = model::tetrahedron_volume(X);
        const double l_rms = std::sqrt(l2 / 6.);
        const double q =
          6. * std::sqrt(2.) * std::abs(V) / (l_rms * l_rms * l_rms);
        volume.push_back(V);
        // a cell with coordinates too large for its volume (inf, nan) counts
        // as degenerate
        quality.push_back(std::isfinite(V) && std::isfinite(q) ? q : 0.);
        info.material_ids.push_back(cell->material_id());
      }
    std::sort(info.material_ids.begin(), info.material_ids.end());
    info.material_ids.erase(std::unique(info.material_ids.begin(),
                                        info.material_ids.end()),
                            info.material_ids.end());
    if (volume.empty())
      throw std::runtime_error(source + ": the mesh holds no cells");
    double sum_abs = 0., sum = 0.;
    for (unsigned int c = 0; c < volume.size(); ++c)
      if (std::isfinite(volume[c]))
        sum_abs += std::abs(volume[c]), sum += volume[c];
    const double sign  = sum >= 0. ? 1. : -1.;
    unsigned int n_bad = 0, first_bad = 0, n_inverted = 0;
    for (unsigned int c = 0; c < volume.size(); ++c)
      {
        const bool degenerate = quality[c] < tolerance || quality[c] == 0.;
        const bool inverted   = !degenerate && sign * volume[c] < 0.;
        if (inverted || degenerate)
          {
            if (n_bad == 0)
              first_bad = c;
            ++n_bad;
            n_inverted += inverted;
          }
      }
    const double worst = *std::min_element(quality.begin(), quality.end());
    if (n_bad > 0)
      {
        auto cell = tria.begin_active();
        std::advance(cell, first_bad);
        std::ostringstream m;
        m << source << ": " << n_bad << " of " << volume.size()
          << " cells are degenerate or inverted (" << n_inverted
          << " inverted; degenerate means a shape quality q = 6 sqrt(2) |V| / "
             "l_rms^3 (l_rms the root mean square edge length) below "
          << tolerance
          << ", see Mesh/Degenerate cell tolerance: q is 1 for the regular "
             "tetrahedron, 0 for a flat one; the worst is "
          << worst << "); the first is cell " << first_bad << " with volume "
          << volume[first_bad] << " m^3 and q = " << quality[first_bad]
          << " at " << cell->center();
        throw std::runtime_error(m.str());
      }
    info.total_volume      = sum_abs;
    info.min_shape_quality = worst;
    info.min_volume        = std::abs(
      *std::min_element(volume.begin(), volume.end(), [](double a, double b) {
        return std::abs(a) < std::abs(b);
      }));
    info.max_volume = std::abs(
      *std::max_element(volume.begin(), volume.end(), [](double a, double b) {
        return std::abs(a) < std::abs(b);
      }));
    const auto box = GridTools::compute_bounding_box(tria);
    info.lower     = box.get_boundary_points().first;
    info.upper     = box.get_boundary_points().second;
    return info;
  }

  void
  distribute(Triangulation<3>                                     &serial,
             dealii::parallel::fullydistributed::Triangulation<3> &tria,
             const std::string                                    &partitioner)
  {
    const MPI_Comm     comm        = tria.get_communicator();
    const unsigned int n_ranks     = Utilities::MPI::n_mpi_processes(comm);
    const auto         description = TriangulationDescription::Utilities::
      create_description_from_triangulation_in_groups<3, 3>(
        [&](Triangulation<3> &t) {
          // moved, not copied: rank 0 never holds the serial mesh twice
          t = std::move(serial);
        },
        [&](Triangulation<3> &t, const MPI_Comm &, const unsigned int) {
          GridTools::partition_triangulation(
            n_ranks,
            t,
            partitioner == "zoltan" ? SparsityTools::Partitioner::zoltan :
                                      SparsityTools::Partitioner::metis);
        },
        comm,
        n_ranks);
    tria.create_triangulation(description);
  }
} // namespace clbc::mesh
