// The crack front, its branches and the roughness on crack surfaces laid into
// a box mesh by hand: each cell that a prescribed surface cuts gets the facet
// of the split the surface makes of its vertices (model::crack_facet_of_split
// in the reference configuration), so the expected front, branch count,
// branch point and roughness follow from the surface, not from a run.
// Tolerances are the mesh's: a facet lies within half a bond length of the
// surface, a front side within one cell of the front line. Run on 1 and on 2
// ranks.
#include <gtest/gtest.h>

#include <fstream>
#include <functional>
#include <unistd.h>

#include "laid_crack.h"

using namespace dealii;
using namespace clbc;

using namespace laid_crack;

// A Y: the crack along y = y_crack up to x = b, beyond it two branches at
// +-30 degrees (the level set of the pair of lines, by the cell's centre).
std::function<double(const Point<3> &, const Point<3> &)>
y_branches(const double b)
{
  const double k = std::tan(M_PI / 6.);
  return [b, k](const Point<3> &p, const Point<3> &centre) -> double {
    if (centre[0] < b)
      return p[1] - y_crack;
    return (p[1] - y_crack) * (p[1] - y_crack) -
           k * k * (p[0] - b) * (p[0] - b);
  };
}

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
  const double b = 35e-3, a = 60e-3;
  const auto   phi = y_branches(b);
  std::vector<fracture::Facet> facets;
  std::vector<std::uint8_t>    cracked;
  lay_crack(box, phi, between_notch_and(a), facets, cracked);
  fracture::CrackFront front(*box.sim->lattice, box.prm.fracture);
  front.observe(facets, cracked, 2e-6);
  EXPECT_NEAR(front.position(), a - x_notch, box.max_bond);
  EXPECT_EQ(front.n_branches(), 2u);
  EXPECT_EQ(front.state().max_branches, 2u);
  // not a branch until the front has run on by a section width with both
  // arms in the section
  EXPECT_TRUE(std::isnan(front.state().first_branch_time));
  const double a2 = a + 1.5 * front.section_width();
  lay_crack(box, phi, between_notch_and(a2), facets, cracked);
  front.observe(facets, cracked, 3e-6);
  EXPECT_EQ(front.n_branches(), 2u);
  // then it is, from the check that first saw it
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

// Two pieces in the section that join again while the front stands are a
// crack with a bridge, not a branch (the 0.9 mm slab of issue 16 had one for
// 0.8 us): the Y seen once, then the straight crack to the same front, is no
// first branch; the Y that later runs on a section width with both arms is,
// from the check that saw it first.
TEST(CrackFront, PiecesThatJoinAgainAreNotAFirstBranch)
{
  Box          box;
  const double b = 35e-3, a = 50e-3;
  const auto   y = y_branches(b);
  std::vector<fracture::Facet> facets;
  std::vector<std::uint8_t>    cracked;
  fracture::CrackFront         front(*box.sim->lattice, box.prm.fracture);
  lay_crack(box, y, between_notch_and(a), facets, cracked);
  front.observe(facets, cracked, 1e-6);
  EXPECT_EQ(front.n_branches(), 2u);
  lay_crack(box, flat, between_notch_and(a), facets, cracked);
  front.observe(facets, cracked, 2e-6);
  EXPECT_EQ(front.n_branches(), 1u);
  EXPECT_EQ(front.state().max_branches, 2u);
  const double w = front.section_width();
  lay_crack(box, flat, between_notch_and(a + 2. * w), facets, cracked);
  front.observe(facets, cracked, 3e-6);
  EXPECT_TRUE(std::isnan(front.state().first_branch_time));

  const double c = a + 2. * w + 4e-3;
  lay_crack(box, y, between_notch_and(c), facets, cracked);
  front.observe(facets, cracked, 4e-6);
  EXPECT_EQ(front.n_branches(), 2u);
  EXPECT_TRUE(std::isnan(front.state().first_branch_time));
  lay_crack(box, y, between_notch_and(c + 1.2 * w), facets, cracked);
  front.observe(facets, cracked, 5e-6);
  EXPECT_EQ(front.state().first_branch_time, 4e-6);
  EXPECT_NEAR(front.state().first_branch_position[0], b, w + box.max_bond);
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
      const auto                   extra   = add_cells_beside(
        box,
        section,
        [](const Point<3> &p) { return std::abs(p[2] - 0.5 * Lz) < 0.5 * h; },
        facets,
        cracked);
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

// A column of over-stretched cells through the whole thickness in the
// section band, 8 mm beside a straight crack (process-zone cells across the
// thickness): Lz = 4 mm tall, more than the minimum branch width 2 h, but
// within one cube of the box in the specimen plane (its diagonal sqrt 2 h
// there, below 2 h). Still one branch: the thickness coordinate does not
// measure a branch.
TEST(CrackFront, AColumnThroughTheThicknessIsNotABranch)
{
  const double                 a = 45e-3;
  Box                          box;
  std::vector<fracture::Facet> facets;
  std::vector<std::uint8_t>    cracked;
  lay_crack(box, flat, between_notch_and(a), facets, cracked);
  fracture::CrackFront         front(*box.sim->lattice, box.prm.fracture);
  const double                 section = a - x_notch - front.section_lag();
  const auto                   column  = add_cells_beside(
    box, section, [](const Point<3> &) { return true; }, facets, cracked);
  // the column does span the thickness
  double z_lo = Lz, z_hi = 0.;
  for (const auto &f : column)
    z_lo = std::min(z_lo, f.geometry.centroid[2]),
    z_hi = std::max(z_hi, f.geometry.centroid[2]);
  z_lo = Utilities::MPI::min(z_lo, MPI_COMM_WORLD);
  z_hi = Utilities::MPI::max(z_hi, MPI_COMM_WORLD);
  ASSERT_GE(z_hi - z_lo, Lz - 2. * box.max_bond);
  ASSERT_GE(z_hi - z_lo, front.min_branch_width());
  front.observe(facets, cracked, 1e-6);
  EXPECT_EQ(front.n_branches(), 1u);
}

// A mesh graded across the crack: cells of hx x hy x hz = 1 x 0.5 x 1 mm
// within 4 mm of the crack plane, 1 x 4 x 1 mm beyond (each brick cut
// into 6 tetrahedra of a sixth of its volume). The windows' h is the edge
// of a regular tetrahedron of the crack cells' volume, cbrt(sqrt 2 hx hy
// hz) = 0.89 mm, not that of the mesh's mean cell (1.33 mm).
TEST(CrackFront, WindowsFromTheCrackCellsOfAGradedMesh)
{
  // y node planes: coarse, fine within 4 mm of y_crack, coarse
  std::vector<double> ys;
  for (double y = 0.; y < y_crack - 4e-3 - 1e-9; y += 4e-3)
    ys.push_back(y);
  for (double y = y_crack - 4e-3; y < y_crack + 4e-3 - 1e-9; y += 0.5e-3)
    ys.push_back(y);
  for (double y = y_crack + 4e-3; y <= Ly + 1e-9; y += 4e-3)
    ys.push_back(y);
  const unsigned int nx = std::lround(Lx / h), ny = ys.size() - 1,
                     nz = std::lround(Lz / h);
  std::string path      = (std::filesystem::temp_directory_path() /
                      ("clbc_graded_box_" + std::to_string(getpid()) + ".msh"))
                       .string();
  path = Utilities::MPI::broadcast(MPI_COMM_WORLD, path, 0);
  if (Utilities::MPI::this_mpi_process(MPI_COMM_WORLD) == 0)
    {
      std::ofstream out(path);
      out.precision(17);
      const auto node = [&](unsigned i, unsigned j, unsigned k) {
        return 1 + i + (nx + 1) * (j + (ny + 1) * k);
      };
      out << "$MeshFormat\n2.2 0 8\n$EndMeshFormat\n$Nodes\n"
          << (nx + 1) * (ny + 1) * (nz + 1) << "\n";
      for (unsigned k = 0; k <= nz; ++k)
        for (unsigned j = 0; j <= ny; ++j)
          for (unsigned i = 0; i <= nx; ++i)
            out << node(i, j, k) << " " << i * h << " " << ys[j] << " " << k * h
                << "\n";
      out << "$EndNodes\n$Elements\n" << 6 * nx * ny * nz << "\n";
      // Kuhn's 6 tetrahedra along the diagonal (0,0,0)-(1,1,1), alike in
      // every brick so that the faces match
      const int axes[6][3] = {
        {0, 1, 2}, {0, 2, 1}, {1, 0, 2}, {1, 2, 0}, {2, 0, 1}, {2, 1, 0}};
      unsigned int id = 1;
      for (unsigned k = 0; k < nz; ++k)
        for (unsigned j = 0; j < ny; ++j)
          for (unsigned i = 0; i < nx; ++i)
            for (const auto &ax : axes)
              {
                unsigned int c[3] = {0, 0, 0}, v[4];
                v[0]              = node(i, j, k);
                for (int s = 0; s < 3; ++s)
                  {
                    c[ax[s]] = 1;
                    v[s + 1] = node(i + c[0], j + c[1], k + c[2]);
                  }
                // positive orientation: the sign of (e1 x e2) . e3
                const int sign =
                  ((ax[0] + 1) % 3 == ax[1]) ? 1 : -1; // even permutation
                if (sign < 0)
                  std::swap(v[1], v[2]);
                out << id++ << " 4 2 1 1 " << v[0] << " " << v[1] << " " << v[2]
                    << " " << v[3] << "\n";
              }
      out << "$EndElements\n";
    }
  MPI_Barrier(MPI_COMM_WORLD);
  Box          box("",
          "  set Input file = " + path +
            "\n  set Boundary ids = bounding box\n");
  const double h_crack = std::cbrt(std::sqrt(2.) * h * 0.5e-3 * h);
  const double h_mesh =
    std::cbrt(6. * std::sqrt(2.) * Lx * Ly * Lz / box_cells(box.sim->tria));
  ASSERT_GT(h_mesh, 1.4 * h_crack);
  std::vector<fracture::Facet> facets;
  std::vector<std::uint8_t>    cracked;
  lay_crack(box, flat, between_notch_and(45e-3), facets, cracked);
  fracture::CrackFront front(*box.sim->lattice, box.prm.fracture);
  front.observe(facets, cracked, 1e-6);
  EXPECT_NEAR(front.section_lag(), 6. * h_crack, 1e-9 * h);
  EXPECT_NEAR(front.roughness_window(), 5. * h_crack, 1e-9 * h);
  if (Utilities::MPI::this_mpi_process(MPI_COMM_WORLD) == 0)
    std::filesystem::remove(path);
}

// The tracker on a body opened along y = y_crack from x = 0 to x = a
// (crack_opening) with a fragment torn off at the loaded face y = 0 at the
// far end (x >= 74 mm), both at the first check: the fragment's facets lie
// farther along the tip direction, but the tip is the crack's, within a
// bond of x = a, and the crack starts where the crack is, its facets'
// centroid (a / 2, y_crack) within a bond, not pulled towards the fragment
// (its facets, some 12 mm x Lz of surface against the crack's a x Lz, would
// move the mean of both 10 mm).
TEST(CrackTracker, TheTipAndTheStartAreTheMainCrack)
{
  const double           a = 45e-3;
  Box                    box;
  fracture::CrackTracker tracker(*box.sim->lattice, box.prm.fracture);
  tracker.observe(displaced(box,
                            [&](const Point<3> &X) {
                              return crack_opening(X, a) + fragment(X);
                            }),
                  1e-6,
                  5);
  ASSERT_TRUE(tracker.initiated());
  EXPECT_NEAR(tracker.tip()[0], a, box.max_bond) << tracker.tip();
  EXPECT_NEAR(tracker.tip()[1], y_crack, box.max_bond) << tracker.tip();
  const auto &p = tracker.initiation_position();
  EXPECT_NEAR(p[0], 0.5 * a, box.max_bond) << p;
  EXPECT_NEAR(p[1], y_crack, box.max_bond) << p;
}

// A crack running at v = 1000 m/s (its tip at x = 25 mm + v t, checks every
// 0.5 us = 5 steps), and from halfway over-stretched cells at a support far
// ahead (pulled_node): the front of the crack moves by at most a bond more
// than v between checks, so its 15-step speed stays within 2 bonds / 1.5 us
// of v (the cluster's front, 40 mm ahead of the crack's when it appears,
// is not the crack's).
TEST(CrackTracker, CellsCrackedAtASupportDoNotMoveTheFront)
{
  const double           v = 1000., dt = 0.5e-6;
  Box                    box;
  fracture::CrackTracker tracker(*box.sim->lattice, box.prm.fracture);
  for (unsigned int k = 1; k <= 40; ++k)
    {
      const double t = k * dt, a = 25e-3 + v * t;
      tracker.observe(displaced(box,
                                [&](const Point<3> &X) {
                                  return crack_opening(X, a) +
                                         (k > 20 ? pulled_node(X) :
                                                   Tensor<1, 3>());
                                }),
                      t,
                      5 * k);
    }
  EXPECT_LE(tracker.max_front_speed(), v + 2. * box.max_bond / (3. * dt));
  EXPECT_NEAR(tracker.front().position(),
              25e-3 + v * 40 * dt - x_notch,
              box.max_bond);
}
