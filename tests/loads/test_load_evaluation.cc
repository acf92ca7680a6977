// The loads evaluated per step: an item whose expression names none of x, y,
// z is evaluated once for all its DoFs, the others at each DoF. Both must
// give what the expression gives at the DoF's position (prescribed
// displacements and velocities, their accelerations, traction forces), and
// the decision "depends on position" must read whole names ('exp(t)' names
// no x). Run on 1 and on 2 ranks.
#include <deal.II/base/function_parser.h>
#include <deal.II/base/mpi.h>

#include <gtest/gtest.h>

#include <cmath>
#include <map>
#include <sstream>
#include <string>
#include <vector>

#include "box_loads.h"

using namespace dealii;
using namespace clbc;

namespace
{
  // by function index: displacement items, velocity items, tractions
  const std::vector<std::string> expressions = {
    "1e-3 * (1 + sin(y)) * t",           // displacement, 0: x
    "2e-6 * exp(t * 1e4)",               // displacement, 1: z
    "-0.065 * min(t / 196e-6, 1)",       // velocity, 1: y
    "1e3 * (y + 2 * z) * t + 1e-2",      // velocity, 0: y
    "1e6 * exp(t * 1e3)",                // traction, 2: x
    "1e6 * (1 + x) * max(0, t - 1e-6)"}; // traction, 3: y

  // the expression at p and t >= 0, evaluated directly
  double
  direct(const unsigned int item, const Point<3> &p, const double t)
  {
    FunctionParser<3> f(1);
    f.initialize("x,y,z,t",
                 expressions[item],
                 std::map<std::string, double>(),
                 true);
    f.set_time(t);
    return f.value(p);
  }

  // to 1e-15 of `scale`: the expected value's size, or for a difference
  // quotient the size of its terms (it cancels them, and the compiler may
  // round t + dt or a sum of terms differently here, e.g. fused)
  void
  expect_close(const double value,
               const double expected,
               const double scale,
               const char  *what)
  {
    EXPECT_NEAR(value, expected, 1e-15 * scale) << what;
  }
} // namespace

TEST(LoadEvaluation, DependsOnPositionReadsWholeNames)
{
  EXPECT_FALSE(loads::depends_on_position("0"));
  EXPECT_FALSE(loads::depends_on_position("-0.065 * min(t / 196e-6, 1)"));
  EXPECT_TRUE(loads::depends_on_position("x * t"));
  EXPECT_TRUE(loads::depends_on_position("sin(y)"));
  EXPECT_TRUE(loads::depends_on_position("1e-3*z"));
  EXPECT_FALSE(loads::depends_on_position("exp(t)"));
  EXPECT_FALSE(loads::depends_on_position("max(0, t - 1e-6)"));
  EXPECT_FALSE(loads::depends_on_position("2.5e-3 * exp(-t) + 1e+2"));
  EXPECT_TRUE(loads::depends_on_position("exp(x)"));
  // the items of the test below: 'max' names no x either
  const std::vector<bool> expected = {true, false, false, true, false, true};
  for (unsigned int i = 0; i < expressions.size(); ++i)
    EXPECT_EQ(loads::depends_on_position(expressions[i]), expected[i])
      << expressions[i];
}

TEST(LoadEvaluation, OncePerItemAndPerDofGiveTheExpression)
{
  std::ostringstream in;
  in << "subsection Mesh\n  set Box upper corner = 0.04, 0.01, 0.01\n"
     << "  set Box subdivisions = 4, 2, 2\n"
     << "  set Boundary ids = bounding box\nend\n"
     << "subsection Problem\n  set Type = dynamic fracture\nend\n"
     << "subsection Loads\n"
     << "  set Prescribed displacement = 0: x: " << expressions[0]
     << "; 1: z: " << expressions[1] << "\n"
     << "  set Prescribed velocity = 1: y: " << expressions[2]
     << "; 0: y: " << expressions[3] << "\n"
     << "  set Traction = 2: x: " << expressions[4]
     << "; 3: y: " << expressions[5] << "\nend\n";
  const box_loads::BoxLoads   box(in.str());
  const problems::Simulation &sim   = *box.sim;
  const loads::DynamicLoads  &loads = *box.loads;
  const auto                 &held  = loads.prescribed();
  const auto &trac = loads.traction_dofs();

  // every item has DoFs somewhere
  std::vector<unsigned int> n(expressions.size(), 0);
  for (const auto &p : held)
    ++n[p.item];
  for (const auto &d : trac)
    ++n[d.item];
  for (unsigned int i = 0; i < n.size(); ++i)
    EXPECT_GT(Utilities::MPI::sum(n[i], MPI_COMM_WORLD), 0u) << i;

  const double dt = 1e-7;
  for (const double t : {0., 3e-6, 2.5e-4})
    {
      // prescribed u and v; a velocity item advances u from its value
      lattice::DistributedVector u = sim.layout->make_distributed_vector();
      lattice::DistributedVector v = sim.layout->make_distributed_vector();
      for (unsigned int l = 0; l < u.locally_owned_size(); ++l)
        u.local_element(l) = 1e-3 * (l + 1);
      const bool advance = t > 0.;
      loads.apply_prescribed(t, dt, u, v, advance);
      std::vector<double> a(held.size()), F(trac.size());
      loads.prescribed_accelerations(t, dt, a.data());
      loads.traction_forces(t, F.data());
      for (unsigned int k = 0; k < held.size(); ++k)
        {
          const auto &p = held[k];
          // before t = 0: the quadratic through t = 0, s, 2s (see value())
          const auto g = [&](const double s) {
            return s < 0. ? 3. * direct(p.item, p.position, 0.) -
                              3. * direct(p.item, p.position, -s) +
                              direct(p.item, p.position, -2. * s) :
                            direct(p.item, p.position, s);
          };
          // the size of g's terms
          const auto G = [&](const double s) {
            return s < 0. ? 3. * std::abs(direct(p.item, p.position, 0.)) +
                              3. * std::abs(direct(p.item, p.position, -s)) +
                              std::abs(direct(p.item, p.position, -2. * s)) :
                            std::abs(g(s));
          };
          if (p.is_velocity)
            {
              const double u0 = 1e-3 * (p.local + 1);
              expect_close(u.local_element(p.local),
                           advance ? u0 + dt * g(t - 0.5 * dt) : u0,
                           u0 + dt * G(t - 0.5 * dt),
                           "u of a velocity item");
              expect_close(v.local_element(p.local), g(t), G(t), "v");
              expect_close(a[k],
                           (g(t + 0.5 * dt) - g(t - 0.5 * dt)) / dt,
                           (G(t + 0.5 * dt) + G(t - 0.5 * dt)) / dt,
                           "a of a velocity item");
            }
          else
            {
              expect_close(u.local_element(p.local), g(t), G(t), "u");
              expect_close(v.local_element(p.local),
                           (g(t + dt) - g(t - dt)) / (2. * dt),
                           (G(t + dt) + G(t - dt)) / (2. * dt),
                           "v of a displacement item");
              expect_close(a[k],
                           (g(t + dt) - 2. * g(t) + g(t - dt)) / (dt * dt),
                           (G(t + dt) + 2. * G(t) + G(t - dt)) / (dt * dt),
                           "a of a displacement item");
            }
          // the per-DoF query agrees to the bit
          EXPECT_EQ(a[k], loads.prescribed_acceleration(p, t, dt));
        }
      for (unsigned int k = 0; k < trac.size(); ++k)
        {
          const double f =
            trac[k].area * direct(trac[k].item, trac[k].position, t);
          expect_close(F[k], f, std::abs(f), "traction force");
          EXPECT_EQ(F[k], loads.traction_force(trac[k], t));
        }
    }
}
