#include <clbc/mesh/mesh_builder.h>
#include <clbc/model/cell_kernel.h>

#include <deal.II/base/mpi.h>
#include <deal.II/grid/grid_generator.h>
#include <deal.II/grid/grid_tools.h>

#include <gmsh.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <tuple>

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
      const std::string &geo = prm.input_file_resolved;
      const std::string  wrapper =
        msh.substr(0, msh.size() - 4) + ".wrapper.geo";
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

  } // namespace

  SerialMesh
  make_serial_mesh(const MeshParameters &prm,
                   const std::string    &scratch_directory)
  {
    if (prm.input_file.empty())
      {
        SerialMesh mesh;
        {
          Triangulation<3> tria;
          GridGenerator::subdivided_hyper_rectangle_with_simplices(
            tria, prm.box_subdivisions, prm.box_lower, prm.box_upper, false);
          mesh = from_triangulation(tria);
        }
        set_bounding_box_boundary_ids(mesh);
        return mesh;
      }
    std::string msh = prm.input_file_resolved;
    SerialMesh  mesh;
    if (std::filesystem::path(msh).extension() == ".geo")
      {
        const std::string out =
          (std::filesystem::path(scratch_directory) /
           (std::filesystem::path(msh).stem().string() + ".msh"))
            .string();
        mesh_geo_file(prm, out);
        try
          {
            mesh = read_msh(out);
          }
        catch (const std::exception &e)
          {
            throw std::runtime_error(
              "meshing '" + msh +
              "' with Gmsh gave no usable volume mesh: " + e.what());
          }
      }
    else
      mesh = read_msh(msh);
    if (prm.boundary_ids_from_bounding_box)
      set_bounding_box_boundary_ids(mesh);
    return mesh;
  }

  MeshInfo
  check_cells(const SerialMesh  &mesh,
              const double       tolerance,
              const std::string &source)
  {
    MeshInfo info;
    info.source     = source;
    info.n_cells    = mesh.n_cells();
    info.n_vertices = mesh.vertices.size();
    // signed volume and shape quality q = 6 sqrt(2) |V| / l_rms^3 (1 for the
    // regular tetrahedron, towards 0 for slivers, needles and flat cells;
    // independent of the cell's size, so a graded mesh passes)
    std::vector<double> volume, quality;
    volume.reserve(info.n_cells);
    quality.reserve(info.n_cells);
    for (std::size_t c = 0; c < mesh.n_cells(); ++c)
      {
        double X[12];
        for (unsigned int v = 0; v < 4; ++v)
          for (unsigned int d = 0; d < 3; ++d)
            X[3 * v + d] = mesh.vertices[mesh.cells[c][v]][d];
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
        info.material_ids.push_back(mesh.material_ids[c]);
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
        Point<3> center;
        for (const unsigned int v : mesh.cells[first_bad])
          center += 0.25 * mesh.vertices[v];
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
          << " at " << center;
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
    std::tie(info.lower, info.upper) = mesh.bounding_box();
    return info;
  }

} // namespace clbc::mesh
