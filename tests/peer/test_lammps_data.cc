// The LAMMPS data of the peer benchmark (benchmarks/peer/lammps_data.h) must be
// the linear lattice exactly: coefficients in LAMMPS's conventions (no 1/2),
// shared edges summed, and the data file must say what the lists say.
#include <clbc/model/cell_kernel.h>
#include <clbc/model/force_loop.h>
#include <clbc/model/potential.h>

#include <gtest/gtest.h>

#include <cmath>
#include <map>
#include <random>
#include <sstream>
#include <string>

#include "peer/lammps_data.h"

using namespace clbc;

namespace
{
  // Two irregular tetrahedra sharing the face (1, 2, 3), and a third
  // sharing the edge (1, 2) with both; Lame constants of E = 30 GPa,
  // nu = 0.2.
  struct Fixture
  {
    std::vector<double> X     = {0.0,
                                 0.0,
                                 0.0,
                                 1.1,
                                 0.1,
                                 -0.05,
                                 0.2,
                                 0.9,
                                 0.1,
                                 0.05,
                                 0.15,
                                 1.0,
                                 1.0,
                                 1.1,
                                 0.9,
                                 0.9,
                                 -0.6,
                                 -0.3};
    std::vector<int>    cells = {0, 1, 2, 3, 1, 2, 3, 4, 1, 2, 0, 5};
    std::vector<double> a, b;
    model::TetLattice   lat;

    Fixture()
    {
      const model::LinearSW lin;
      for (unsigned int c = 0; c < cells.size() / 4; ++c)
        {
          double Xc[12];
          for (int v = 0; v < 4; ++v)
            for (int k = 0; k < 3; ++k)
              Xc[3 * v + k] = X[3 * cells[4 * c + v] + k];
          double ac, bc;
          lin.calibrate(
            30e9, 0.2, std::abs(model::tetrahedron_volume(Xc)), 4, ac, bc);
          a.push_back(ac);
          b.push_back(bc);
        }
      lat = model::TetLattice::build(6, X, cells, a, b);
    }

    double
    distance(int i, int j) const
    {
      double d2 = 0.;
      for (int k = 0; k < 3; ++k)
        d2 += (X[3 * i + k] - X[3 * j + k]) * (X[3 * i + k] - X[3 * j + k]);
      return std::sqrt(d2);
    }
  };
} // namespace

TEST(LammpsData, BondCoefficientsSumTheCellsOfAnEdge)
{
  const Fixture f;
  // by hand: every cell adds a_c / (2 l0^2) to each of its 6 edges
  std::map<std::pair<int, int>, double> K;
  for (unsigned int c = 0; c < 3; ++c)
    for (int p = 0; p < 4; ++p)
      for (int q = p + 1; q < 4; ++q)
        {
          const int    i = std::min(f.cells[4 * c + p], f.cells[4 * c + q]);
          const int    j = std::max(f.cells[4 * c + p], f.cells[4 * c + q]);
          const double l = f.distance(i, j);
          K[{i, j}] += f.a[c] / (2. * l * l);
        }
  const auto bonds = peer::harmonic_bonds(f.lat);
  ASSERT_EQ(bonds.size(), K.size());
  for (const auto &bd : bonds)
    {
      ASSERT_TRUE(K.count(std::make_pair(bd.i, bd.j))) << bd.i << "-" << bd.j;
      const double K_hand = K[{bd.i, bd.j}];
      EXPECT_NEAR(bd.K, K_hand, 1e-14 * K_hand);
      EXPECT_NEAR(bd.r0, f.distance(bd.i, bd.j), 1e-15);
    }
  EXPECT_EQ(bonds.size(), 12u); // 6 + 3 + 3: shared edges once
}

TEST(LammpsData, TwelveAnglesPerCellWithTheirOwnReference)
{
  const Fixture f;
  const auto    angles = peer::harmonic_angles(f.lat);
  ASSERT_EQ(angles.size(), 36u);
  for (unsigned int t = 0; t < angles.size(); ++t)
    {
      const auto        &A = angles[t];
      const unsigned int c = t / 12;
      EXPECT_EQ(A.K, 0.5 * f.b[c]);
      double dot = 0.;
      for (int k = 0; k < 3; ++k)
        dot += (f.X[3 * A.i + k] - f.X[3 * A.j + k]) *
               (f.X[3 * A.k + k] - f.X[3 * A.j + k]);
      const double theta0 =
        std::acos(dot / (f.distance(A.i, A.j) * f.distance(A.k, A.j)));
      EXPECT_NEAR(A.theta0_deg, theta0 * 180. / M_PI, 1e-12);
    }
}

// LAMMPS's energy of the written system equals the linear potential's at any
// deformed state (the conventions' factors of 2 and the summed edges).
TEST(LammpsData, EnergyEqualsTheLinearLattice)
{
  const Fixture                          f;
  const model::LinearSW                  lin;
  std::mt19937_64                        rng(7);
  std::uniform_real_distribution<double> u(-0.02, 0.02);
  const auto                             bonds  = peer::harmonic_bonds(f.lat);
  const auto                             angles = peer::harmonic_angles(f.lat);
  for (int trial = 0; trial < 5; ++trial)
    {
      std::vector<double> x = f.X;
      for (double &xi : x)
        xi += u(rng);
      double W = 0.;
      for (unsigned int c = 0; c < f.lat.n_cells(); ++c)
        W +=
          model::evaluate_tet(lin, f.lat, c, x.data(), nullptr, nullptr).energy;
      EXPECT_NEAR(peer::lammps_energy(bonds, angles, x.data()),
                  W,
                  1e-12 * std::abs(W));
    }
}

// The data file, read back section by section, is the same system: types
// numbered in the file's own order map to the right atoms.
TEST(LammpsData, DataFileRoundTrip)
{
  const Fixture       f;
  const auto          bonds  = peer::harmonic_bonds(f.lat);
  const auto          angles = peer::harmonic_angles(f.lat);
  std::vector<double> mass   = {1., 2., 3., 4., 5., 6.};
  std::vector<double> x      = f.X;
  x[4] += 0.01;
  std::ostringstream out;
  peer::write_lammps_data(out, bonds, angles, x, mass, {}, 0.5);

  std::istringstream                 in(out.str());
  std::string                        line, section;
  std::map<int, std::vector<double>> bond_coeff, angle_coeff;
  std::vector<peer::HarmonicBond>    rb;
  std::vector<peer::HarmonicAngle>   ra;
  std::vector<double>                rx(18), rm(6);
  int                                n_atoms = 0;
  while (std::getline(in, line))
    {
      if (line.empty())
        continue;
      if (std::isalpha(static_cast<unsigned char>(line[0])))
        {
          section = line.substr(0, line.find(" #"));
          continue;
        }
      std::istringstream l(line);
      if (section == "Bond Coeffs" || section == "Angle Coeffs")
        {
          int    t;
          double K, r;
          l >> t >> K >> r;
          (section[0] == 'B' ? bond_coeff : angle_coeff)[t] = {K, r};
        }
      else if (section == "Atoms")
        {
          int id, mol, type;
          l >> id >> mol >> type;
          l >> rx[3 * id - 3] >> rx[3 * id - 2] >> rx[3 * id - 1];
          ++n_atoms;
        }
      else if (section == "Bonds")
        {
          int id, t, i, j;
          l >> id >> t >> i >> j;
          rb.push_back(
            {i - 1, j - 1, bond_coeff.at(t)[0], bond_coeff.at(t)[1]});
        }
      else if (section == "Angles")
        {
          int id, t, i, j, k;
          l >> id >> t >> i >> j >> k;
          ra.push_back(
            {i - 1, j - 1, k - 1, angle_coeff.at(t)[0], angle_coeff.at(t)[1]});
        }
      else if (section == "PerAtomMass")
        {
          int id;
          l >> id;
          l >> rm[id - 1];
        }
    }
  EXPECT_EQ(n_atoms, 6);
  EXPECT_EQ(rx, x);
  EXPECT_EQ(rm, mass);
  ASSERT_EQ(rb.size(), bonds.size());
  ASSERT_EQ(ra.size(), angles.size());
  // same energy at another state: the read-back lists are the same system
  std::vector<double> y = f.X;
  for (unsigned int i = 0; i < y.size(); ++i)
    y[i] += 0.003 * std::sin(1. + i);
  const double W = peer::lammps_energy(bonds, angles, y.data());
  EXPECT_NEAR(peer::lammps_energy(rb, ra, y.data()), W, 1e-13 * W);
}
