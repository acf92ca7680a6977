// 'Loads/Traction layers': a uniform traction sigma on the face x = L of a
// box, spread over 0 to 3 cell layers. Independent of the spreading: the
// nodal forces sum to sigma times the face's area (the spreading only moves
// force between nodes); with n layers no force lands deeper than n cells
// (n times the longest bond from the face), and the face's own nodes keep
// less of it as n grows. Run on 1 and on 2 ranks.
// (With n layers, force lands exactly n vertex planes deep: L / 16 apart.)
#include <deal.II/base/mpi.h>

#include <gtest/gtest.h>

#include <sstream>

#include "box_loads.h"

using namespace dealii;
using namespace clbc;

namespace
{
  constexpr double L = 0.04, W = 0.01, sigma = 2.9e6;

  struct Loaded
  {
    double total = 0., on_face = 0., deepest = 0.;
  };

  Loaded
  run(const unsigned int layers)
  {
    std::ostringstream in;
    in << "subsection Mesh\n  set Box upper corner = " << L << ", " << W << ", "
       << W << "\n  set Box subdivisions = 16, 4, 4\n"
       << "  set Boundary ids = bounding box\nend\n"
       << "subsection Problem\n  set Type = dynamic fracture\nend\n"
       << "subsection Loads\n  set Prescribed displacement =\n"
       << "  set Prescribed velocity =\n  set Traction = 1: x: " << sigma
       << "\n  set Traction layers = " << layers << "\nend\n";
    const box_loads::BoxLoads  box(in.str());
    const loads::DynamicLoads &loads = *box.loads;
    Loaded                     r;
    for (const auto &d : loads.traction_dofs())
      {
        const double f = loads.traction_force(d, 0.);
        r.total += f;
        if (std::abs(d.position[0] - L) < 1e-12)
          r.on_face += f;
        if (f != 0.)
          r.deepest = std::max(r.deepest, L - d.position[0]);
      }
    const MPI_Comm comm = MPI_COMM_WORLD;
    r.total             = Utilities::MPI::sum(r.total, comm);
    r.on_face           = Utilities::MPI::sum(r.on_face, comm);
    r.deepest           = Utilities::MPI::max(r.deepest, comm);
    return r;
  }
} // namespace

TEST(TractionLayers, ForceKeptAndSpreadNoDeeperThanTheLayers)
{
  const double F        = sigma * W * W;
  double       face_was = 0.;
  for (unsigned int n = 0; n <= 3; ++n)
    {
      const Loaded r = run(n);
      EXPECT_NEAR(r.total, F, 1e-12 * F) << n << " layers";
      // the box's vertices lie on planes L / 16 apart in x, and one pass
      // moves a force to the vertices of the cells at its node: exactly one
      // plane deeper
      EXPECT_NEAR(r.deepest, n * L / 16., 1e-12) << n << " layers";
      if (n == 0)
        {
          EXPECT_NEAR(r.on_face, F, 1e-12 * F);
          EXPECT_EQ(r.deepest, 0.);
        }
      else
        {
          EXPECT_LT(r.on_face, 0.9 * face_was) << n << " layers";
          EXPECT_GT(r.deepest, 0.) << n << " layers";
        }
      face_was = r.on_face;
    }
}
