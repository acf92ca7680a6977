#include <clbc/io/crack_surface_output.h>
#include <clbc/io/files.h>

#include <deal.II/base/data_out_base.h>
#include <deal.II/base/mpi.h>


namespace clbc::io
{
  using namespace dealii;

  CrackSurfaceOutput::CrackSurfaceOutput(const std::string &dir, MPI_Comm comm)
    : series(dir, "crack_surface", comm)
  {}

  void
  CrackSurfaceOutput::write(const std::vector<fracture::Facet> &facets,
                            const unsigned int                  step,
                            const double                        time)
  {
    const std::vector<std::string> names{"time_appeared", "damage", "area"};
    std::vector<DataOutBase::Patch<2, 3>> patches;
    patches.reserve(facets.size());
    for (const auto &f : facets)
      {
        DataOutBase::Patch<2, 3> p;
        const auto              &g = f.geometry;
        p.n_subdivisions           = 1;
        p.points_are_available     = false;
        p.patch_index              = patches.size();
        if (g.n_points == 3)
          {
            p.reference_cell = ReferenceCells::Triangle;
            for (unsigned int v = 0; v < 3; ++v)
              p.vertices[v] = Point<3>(g.points[v][0], g.points[v][1], g.points[v][2]);
          }
        else
          {
            // deal.II's quadrilateral patches number their vertices
            // lexicographically: the cyclic polygon 0 1 2 3 is 0 1 3 2
            p.reference_cell            = ReferenceCells::Quadrilateral;
            const unsigned int order[4] = {0, 1, 3, 2};
            for (unsigned int v = 0; v < 4; ++v)
              p.vertices[v] = Point<3>(g.points[order[v]][0],
                                       g.points[order[v]][1],
                                       g.points[order[v]][2]);
          }
        p.data.reinit(names.size(), g.n_points);
        for (int v = 0; v < g.n_points; ++v)
          {
            p.data(0, v) = f.time_appeared;
            p.data(1, v) = f.damage;
            p.data(2, v) = g.area;
          }
        patches.push_back(std::move(p));
      }
    DataOutBase::VtkFlags flags;
    flags.time = time;
    const std::vector<std::tuple<unsigned int,
                                 unsigned int,
                                 std::string,
                                 DataComponentInterpretation::DataComponentInterpretation>>
      no_vectors;
    series.write(
      step,
      time,
      [&](std::ostream &o) {
        DataOutBase::write_vtu(patches, names, no_vectors, flags, o);
      },
      [&](std::ostream &o, const std::vector<std::string> &pieces) {
        DataOutBase::write_pvtu_record(o, pieces, names, no_vectors, flags);
      });
  }
} // namespace clbc::io
