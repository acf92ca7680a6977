// The crack front, its branches and the roughness on crack surfaces laid into
// a box mesh by hand: each cell that a prescribed surface cuts gets the facet
// of the split the surface makes of its vertices (model::crack_facet_of_split
// in the reference configuration), so the expected front, branch count,
// branch point and roughness follow from the surface, not from a run.
// Tolerances are the mesh's: a facet lies within half a bond length of the
// surface, a front side within one cell of the front line. Run on 1 and on 2
// ranks.
#include <clbc/fracture/crack_front.h>
#include <clbc/fracture/crack_tracker.h>
#include <clbc/model/crack_facet.h>
#include <clbc/problems/simulation.h>

#include <deal.II/base/mpi.h>

#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <functional>
#include <memory>
#include <sstream>

using namespace dealii;
using namespace clbc;

namespace
{
  // 80 x 40 x 4 mm, cubes of 1 mm cut into tetrahedra; notch tip at
  // (20, 20) mm, crack running along +x
  constexpr double h = 1e-3, Lx = 80e-3, Ly = 40e-3, Lz = 4e-3;
  constexpr double x_notch = 20e-3, y_crack = 20e-3;

  double
  box_cells(const Triangulation<3> &tria)
  {
    return tria.n_global_active_cells();
  }

  struct Box
  {
    ParameterHandler                      handler;
    problems::Parameters                  prm;
    std::ostringstream                    sink;
    ConditionalOStream                    log{sink, false};
    std::unique_ptr<problems::Simulation> sim;
    double                                max_bond = 0.;
    double h_mean = 0.; // the edge of a regular tet of the mean cell volume

    explicit Box(const std::string &fracture_entries = "")
    {
      problems::Parameters::declare_parameters(handler);
      std::ostringstream in;
      in << "subsection Mesh\n  set Box upper corner = " << Lx << ", " << Ly
         << ", " << Lz << "\n  set Box subdivisions = " << std::lround(Lx / h)
         << ", " << std::lround(Ly / h) << ", " << std::lround(Lz / h)
         << "\nend\nsubsection Fracture\n  set Thickness = " << Lz
         << "\n  set Notch tip = " << x_notch << ", " << y_crack
         << ", 0\n  set Tip direction = 1, 0, 0\n"
         << fracture_entries << "end\nsubsection Output\n  set Directory = "
         << std::filesystem::temp_directory_path().string()
         << "\n  set Verbosity = 0\nend\n";
      handler.parse_input_from_string(in.str());
      prm.parse_parameters(handler, ".");
      sim = std::make_unique<problems::Simulation>(prm, MPI_COMM_WORLD, log);
      const auto &A = sim->lattice->arrays();
      for (const double il : A.edge_inv_l0)
        max_bond = std::max(max_bond, 1. / il);
      max_bond = Utilities::MPI::max(max_bond, MPI_COMM_WORLD);
      h_mean =
        std::cbrt(6. * std::sqrt(2.) * Lx * Ly * Lz / box_cells(sim->tria));
    }
  };

  // The facets of the cells whose centroid passes `crack` and that the level
  // set phi(vertex, centroid) cuts, as if over-stretched at time
  // t(centroid). (A Y cannot be the zero set of one function of the vertex
  // alone: it parts three regions.)
  void
  lay_crack(
    const Box                                                       &box,
    const std::function<double(const Point<3> &, const Point<3> &)> &phi,
    const std::function<bool(const Point<3> &)>                     &crack,
    std::vector<fracture::Facet>                                    &facets,
    std::vector<std::uint8_t>                                       &cracked)
  {
    const auto &A = box.sim->lattice->arrays();
    facets.clear();
    cracked.assign(A.n_cells(), 0);
    for (unsigned int c = 0; c < A.n_cells(); ++c)
      {
        double Xc[12], il[6];
        A.gather_cell(c, A.X.data(), Xc, il);
        Point<3> centre;
        for (int v = 0; v < 4; ++v)
          centre += 0.25 * Point<3>(Xc[3 * v], Xc[3 * v + 1], Xc[3 * v + 2]);
        if (!crack(centre))
          continue;
        std::uint8_t positive = 0;
        for (int v = 0; v < 4; ++v)
          positive |= (phi(Point<3>(Xc[3 * v], Xc[3 * v + 1], Xc[3 * v + 2]),
                           centre) > 0.)
                      << v;
        if (positive == 0 || positive == 0xF)
          continue;
        // a lone vertex, or the pair holding vertex 0
        const int       n     = __builtin_popcount(positive);
        std::uint8_t    group = n == 1         ? positive :
                                n == 3         ? (~positive & 0xF) :
                                (positive & 1) ? positive :
                                                 (~positive & 0xF);
        fracture::Facet f;
        model::crack_facet_of_split(Xc, group, f.geometry);
        f.cell          = c;
        f.damage        = 1.;
        f.time_appeared = centre[0] / 1000.; // a crack at 1000 m/s
        facets.push_back(f);
        cracked[c] = 1;
      }
  }

  // the cells whose centroid lies between the notch tip and x = a
  std::function<bool(const Point<3> &)>
  between_notch_and(const double a)
  {
    return [a](const Point<3> &p) { return p[0] > x_notch && p[0] < a; };
  }

  double
  flat(const Point<3> &p, const Point<3> &)
  {
    return p[1] - y_crack;
  }
} // namespace

// A straight crack from the notch to x = a: the front is the line x = a,
// every front side lies within a cell of it, none on the outer faces z = 0,
// z = Lz (the surface's edge there is not front); one branch, no branch
// point.
TEST(CrackFront, StraightCrackFrontAndOneBranch)
{
  Box                          box;
  const double                 a = 45e-3;
  std::vector<fracture::Facet> facets;
  std::vector<std::uint8_t>    cracked;
  lay_crack(box, flat, between_notch_and(a), facets, cracked);
  fracture::CrackFront front(*box.sim->lattice, box.prm.fracture);
  front.observe(facets, cracked, 1e-6);

  EXPECT_NEAR(front.position(), a - x_notch, box.max_bond);
  // the front sides: about one per cell along the front line across the
  // thickness, each within a cell of x = a or of the notch line x = x_notch
  // (the crack's back edge borders uncracked cells too)
  EXPECT_GT(front.n_front_sides(), 2 * Lz / h);
  unsigned long n_outer = 0;
  for (const auto &side : front.local_sides())
    for (const auto &p : side)
      {
        const double to_front =
          std::min(std::abs(p[0] - a), std::abs(p[0] - x_notch));
        EXPECT_LE(to_front, box.max_bond) << p;
      }
  for (const auto &side : front.local_sides())
    n_outer +=
      std::abs(side[0][2] - side[1][2]) < 1e-12 &&
      (std::abs(side[0][2]) < 1e-12 || std::abs(side[0][2] - Lz) < 1e-12);
  EXPECT_EQ(n_outer, 0u);
  // on 2 ranks the crack must cross the ranks' interface for the test to
  // see the ghost cells' flags
  fracture::CellNeighbours nb(*box.sim->lattice);
  unsigned long            n_at_ghost = 0;
  for (const auto &f : facets)
    for (int k = 0; k < f.geometry.n_points; ++k)
      n_at_ghost +=
        nb.across(f.cell, model::facet_side_opposite_vertex(f.geometry, k)) <=
        -2;
  n_at_ghost = Utilities::MPI::sum(n_at_ghost, MPI_COMM_WORLD);
  if (Utilities::MPI::n_mpi_processes(MPI_COMM_WORLD) > 1)
    EXPECT_GT(n_at_ghost, 0u);
  else
    EXPECT_EQ(n_at_ghost, 0u);
  EXPECT_EQ(front.n_branches(), 1u);
  EXPECT_EQ(front.state().max_branches, 1u);
  EXPECT_TRUE(std::isnan(front.state().first_branch_time));
}

// A Y: the stem to x = b, then two branches at +-30 degrees to x = a. The
// section, 6 h behind the front, cuts both; the branch point found behind it
// is (b, y_crack) within the band width and a cell.
TEST(CrackFront, BranchedCrackTwoBranchesAndTheBranchPoint)
{
  Box          box;
  const double b = 35e-3, a = 60e-3, k = std::tan(M_PI / 6.);
  const auto   phi = [&](const Point<3> &p, const Point<3> &centre) -> double {
    if (centre[0] < b)
      return p[1] - y_crack;
    return (p[1] - y_crack) * (p[1] - y_crack) -
           k * k * (p[0] - b) * (p[0] - b);
  };
  std::vector<fracture::Facet> facets;
  std::vector<std::uint8_t>    cracked;
  lay_crack(box, phi, between_notch_and(a), facets, cracked);
  fracture::CrackFront front(*box.sim->lattice, box.prm.fracture);
  front.observe(facets, cracked, 2e-6);
  EXPECT_NEAR(front.position(), a - x_notch, box.max_bond);
  EXPECT_EQ(front.n_branches(), 2u);
  EXPECT_EQ(front.state().max_branches, 2u);
  EXPECT_EQ(front.state().first_branch_time, 2e-6);
  const auto &p = front.state().first_branch_position;
  EXPECT_NEAR(p[0], b, front.section_width() + box.max_bond) << p;
  EXPECT_NEAR(p[1], y_crack, box.max_bond) << p;

  // the same surface before the branches separate by a piece's width: one
  // branch at the section
  lay_crack(
    box,
    phi,
    [&](const Point<3> &q) { return q[0] > x_notch && q[0] < b + 4 * h; },
    facets,
    cracked);
  fracture::CrackFront early(*box.sim->lattice, box.prm.fracture);
  early.observe(facets, cracked, 1e-6);
  EXPECT_EQ(early.n_branches(), 1u);
}

// Over-stretched cells scattered in the section beside a straight crack (the
// process zone) are pieces narrower than the minimum width: still one
// branch. With the minimum width set below a cell they count.
TEST(CrackFront, ScatteredCellsAreNotBranches)
{
  const double a = 45e-3;
  for (const bool strict : {true, false})
    {
      Box box(strict ? "" : "  set Minimum branch width = 1e-6\n");
      std::vector<fracture::Facet> facets;
      std::vector<std::uint8_t>    cracked;
      lay_crack(box, flat, between_notch_and(a), facets, cracked);
      fracture::CrackFront front(*box.sim->lattice, box.prm.fracture);
      EXPECT_NEAR(front.section_lag(), 6. * box.h_mean, 1e-9 * h);
      // lone cells well off the crack plane, in the section band
      const double                 section = a - x_notch - front.section_lag();
      std::vector<fracture::Facet> extra;
      std::vector<std::uint8_t>    extra_flags;
      lay_crack(
        box,
        [&](const Point<3> &p, const Point<3> &) {
          return p[1] - (y_crack + 8e-3);
        },
        [&](const Point<3> &p) {
          return std::abs(p[0] - x_notch - section) < 0.5 * h &&
                 std::abs(p[2] - 0.5 * Lz) < 0.5 * h;
        },
        extra,
        extra_flags);
      for (unsigned int c = 0; c < extra_flags.size(); ++c)
        cracked[c] |= extra_flags[c];
      facets.insert(facets.end(), extra.begin(), extra.end());
      const auto n_extra = Utilities::MPI::sum(extra.size(), MPI_COMM_WORLD);
      ASSERT_GT(n_extra, 0u);
      front.observe(facets, cracked, 1e-6);
      if (strict)
        EXPECT_EQ(front.n_branches(), 1u);
      else
        EXPECT_GE(front.n_branches(), 2u);
    }
}

// A triangle-wave path of amplitude A and period P, windows of one period,
// the wave even about each window's middle (so the least-squares line is
// its mean, 0): the residual RMS is the wave's, A / sqrt(3) (its slope is
// constant in size, so the area weights are uniform along x). The facet
// centroids lie within half a bond of the surface, which bounds the RMS
// error by that much (Minkowski). A flat crack's RMS is within the same
// bound of 0.
TEST(CrackFront, RoughnessOfATriangleWave)
{
  const double A = 5e-3, P = 40e-3; // slope 0.5
  Box          box("  set Roughness window = " + std::to_string(P) + "\n");
  const auto   tri = [&](const double x) {
    const double u = std::fmod((x - x_notch) / P + 10., 1.); // 0..1
    return A * (1. - 4. * std::abs(u - 0.5));
  };
  std::vector<fracture::Facet> facets;
  std::vector<std::uint8_t>    cracked;
  lay_crack(
    box,
    [&](const Point<3> &p, const Point<3> &) {
      return p[1] - y_crack - tri(p[0]);
    },
    [&](const Point<3> &p) { return p[0] > x_notch && p[0] < x_notch + P; },
    facets,
    cracked);
  fracture::CrackFront front(*box.sim->lattice, box.prm.fracture);
  front.observe(facets, cracked, 1e-6);
  double       rms     = 0.;
  const auto   windows = front.roughness(facets, rms);
  const double bound   = 0.5 * box.max_bond;
  EXPECT_NEAR(rms, A / std::sqrt(3.), bound);
  if (Utilities::MPI::this_mpi_process(MPI_COMM_WORLD) == 0)
    {
      ASSERT_GE(windows.size(), 1u);
      double area = 0.;
      for (const auto &w : windows)
        if (w.start >= 0.)
          {
            EXPECT_NEAR(w.rms, A / std::sqrt(3.), bound);
            // the times of the facets: x / 1000 m/s, mean at the window's
            // middle within a cell
            EXPECT_NEAR(w.mean_time,
                        (x_notch + w.start + 0.5 * P) / 1000.,
                        box.max_bond / 1000.);
            area += w.area;
          }
      // the surface's area, P / cos(atan 0.5) per unit thickness: the
      // facets' zig-zag is no smaller, and not much larger in this mesh
      EXPECT_GE(area, Lz * P * std::sqrt(1.25));
      EXPECT_LE(area, 1.5 * Lz * P * std::sqrt(1.25));
    }

  lay_crack(
    box,
    flat,
    [&](const Point<3> &p) { return p[0] > x_notch && p[0] < x_notch + P; },
    facets,
    cracked);
  front.roughness(facets, rms);
  EXPECT_LE(rms, bound);
}
