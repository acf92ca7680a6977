// The observers of a dynamic run, each alone on hand-made states of a small
// box (16 x 4 x 4 hexahedra, 1280 cells), on 1 and 2 ranks: what each writes,
// when, what it stops for, and that its checkpoint part restores it.
#include <clbc/io/checkpoint_parameters.h>
#include <clbc/loads/dynamic_loads.h>
#include <clbc/model/fracture_law.h>
#include <clbc/problems/run_observers.h>
#include <clbc/problems/simulation.h>
#include <clbc/solvers/explicit_solver.h>

#include <deal.II/base/mpi.h>

#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <iostream>
#include <memory>
#include <random>
#include <sstream>

using namespace dealii;
using namespace clbc;
using namespace clbc::problems;

namespace
{
  constexpr double L = 0.04, W = 0.01, rho = 2400.;

  std::string
  directory()
  {
    const auto d = std::filesystem::temp_directory_path() / "observers";
    if (Utilities::MPI::this_mpi_process(MPI_COMM_WORLD) == 0)
      std::filesystem::create_directories(d);
    MPI_Barrier(MPI_COMM_WORLD);
    return d.string();
  }

  struct Box
  {
    Parameters                           prm;
    std::ostringstream                   sink;
    ConditionalOStream                   log{sink, false};
    std::unique_ptr<Simulation>          sim;
    std::unique_ptr<loads::DynamicLoads> loads;
    std::unique_ptr<solvers::ExplicitSolver> solver;

    explicit Box(const std::string &extra = "")
    {
      ParameterHandler handler;
      Parameters::declare_parameters(handler);
      std::ostringstream in;
      in << "subsection Mesh\n  set Box upper corner = " << L << ", " << W
         << ", " << W << "\n  set Box subdivisions = 16, 4, 4\nend\n"
         << "subsection Problem\n  set Type = dynamic fracture\nend\n"
         << "subsection Material\n  set Density = " << rho
         << "\n  set Young modulus = 50e9\n  set Poisson ratio = 0.2\nend\n"
         << "subsection Potential\n  set Type = nonlinear\n  set Cut-off = "
            "1.0114\nend\n"
         << "subsection Loads\n  set Prescribed displacement =\n"
         << "  set Prescribed velocity =\n  set Initial velocity = 0.5; 0; 0\n"
         << "end\n"
         << "subsection Output\n  set Directory = " << directory()
         << "\n  set Probe points = 0.02, 0.005, 0.005\nend\n"
         << extra;
      handler.parse_input_from_string(in.str());
      prm.parse_parameters(handler, ".");
      sim   = std::make_unique<Simulation>(prm, MPI_COMM_WORLD, log);
      loads = std::make_unique<loads::DynamicLoads>(
        prm.loads,
        *sim->layout,
        [&](const loads::Target &t, unsigned int c, const std::string &e) {
          return sim->boundary_dofs(t.boundary_id, c, e);
        });
      solver = std::make_unique<solvers::ExplicitSolver>(*sim->lattice,
                                                         *loads,
                                                         1e-8);
      solver->initialize();
    }

    /// u = (I + H) X - X on every owned DoF, v scaled by `v_scale`; the
    /// strain energy of that state
    void
    set(const double strain_x, const double v_scale)
    {
      auto        s   = solver->state();
      const auto &lid = sim->layout->node_local_index();
      const auto &X   = sim->layout->reference_positions();
      for (unsigned int i = 0; i < lid.size(); ++i)
        if (lid[i] < s.u.size() && i % 3 == 0)
          s.u[lid[i]] = strain_x * X[i];
      for (double &v : s.v)
        v *= v_scale;
      solver->set_state(s);
      solver->update_strain_energy();
    }
  };

  std::vector<std::string>
  lines(const std::string &file)
  {
    std::ifstream            f(file);
    std::vector<std::string> out;
    for (std::string l; std::getline(f, l);)
      out.push_back(l);
    return out;
  }
} // namespace

TEST(RunObservers, EnergyBalance)
{
  Box                 box;
  const auto         &solver = *box.solver;
  const std::string   dir    = box.prm.output.directory;
  const fracture::CrackTracker tracker(*box.sim->lattice, box.prm.fracture);
  EnergyBalance energy(*box.sim->lattice, tracker, solver, 0.05, dir, MPI_COMM_WORLD);
  // a rigid translation at 0.5 m/s: K0 = rho V v^2 / 2, U0 = 0
  const double K0 = 0.5 * rho * L * W * W * 0.25;
  EXPECT_NEAR(solver.kinetic_energy(), K0, 1e-12 * K0);
  EXPECT_EQ(energy.observe({solver, false, true}), "") << "no row off series";
  EXPECT_EQ(energy.observe({solver, true, true}), "");
  // twice the speed: K = 4 K0, energy created: the run must stop
  box.set(0., 2.);
  const std::string why = energy.observe({solver, true, false});
  EXPECT_NE(why.find("'Time/Max energy growth'"), std::string::npos) << why;
  energy.write_files();
  const auto rows = lines(dir + "/energy.csv");
  ASSERT_EQ(rows.size(), 3u); // header and the two series rows
  EXPECT_EQ(rows[0], "time,kinetic,strain,external_work,residual,fracture");
  io::Json results;
  energy.finish(solver, results);
  EXPECT_NEAR(results["max_energy_residual_relative"].get<double>(), 3., 1e-9);

  // its checkpoint part brings it back
  CheckpointData d;
  energy.save(d);
  EnergyBalance again(*box.sim->lattice, tracker, solver, 0.05, dir, MPI_COMM_WORLD);
  again.restore(d, true);
  io::Json r2;
  again.finish(solver, r2);
  EXPECT_EQ(r2, results);
  ASSERT_EQ(d.series.size(), 3u);
  EXPECT_EQ(d.series[0].rows.size(), 2u);
  d.series[0].columns.pop_back();
  EXPECT_THROW(again.restore(d, true), CheckpointError);
}

TEST(RunObservers, ProbeSeries)
{
  Box               box;
  const std::string dir = box.prm.output.directory;
  ProbeSeries       probes(*box.sim->layout,
                     box.prm.output.probe_points,
                     dir,
                     MPI_COMM_WORLD);
  // u_x = 1e-4 x: at the probe (a vertex at x = 0.02 m) 2e-6 m, on any rank
  box.set(1e-4, 1.);
  EXPECT_EQ(probes.observe({*box.solver, false, true}), "");
  EXPECT_EQ(probes.observe({*box.solver, true, false}), "");
  probes.write_files();
  const auto rows = lines(dir + "/probes.csv");
  ASSERT_EQ(rows.size(), 2u);
  EXPECT_EQ(rows[0], "time,p0_ux,p0_uy,p0_uz");
  std::istringstream row(rows[1]);
  double             t, ux, uy, uz;
  char               c;
  row >> t >> c >> ux >> c >> uy >> c >> uz;
  EXPECT_NEAR(ux, 2e-6, 1e-18);
  EXPECT_EQ(uy, 0.);
  EXPECT_EQ(uz, 0.);
}

TEST(RunObservers, CrackObserver)
{
  Box               box;
  const std::string dir = box.prm.output.directory;
  CrackObserver     crack(*box.sim->lattice,
                      box.prm.fracture,
                      dir,
                      2000.,
                      MPI_COMM_WORLD);
  const auto       &solver = *box.solver;
  // t = 0, at rest: a row, no crack
  EXPECT_EQ(crack.observe({solver, true, true}), "");
  EXPECT_FALSE(crack.tracker().initiated());
  // 2 % stretch along x, past the cut-off 1.0114: every cell over-stretched;
  // at a crack check (step 0 here) off series the changed area adds a row
  box.set(0.02, 1.);
  EXPECT_EQ(crack.observe({solver, false, false}), "");
  EXPECT_TRUE(crack.tracker().initiated());
  EXPECT_GT(crack.tracker().area(), 0.);
  // a repeat observes nothing
  const double area = crack.tracker().area();
  EXPECT_EQ(crack.observe({solver, false, true, true}), "");
  EXPECT_EQ(crack.tracker().area(), area);
  crack.write_files();
  EXPECT_EQ(lines(dir + "/crack.csv").size(), 3u);
  io::Json results;
  crack.finish(solver, results);
  EXPECT_TRUE(results["crack_initiated"].get<bool>());
  EXPECT_EQ(results["final_crack_area"].get<double>(), area);
  EXPECT_TRUE(std::filesystem::exists(dir + "/roughness.csv"));

  CheckpointData d;
  crack.save(d);
  CrackObserver again(*box.sim->lattice, box.prm.fracture, dir, 2000., MPI_COMM_WORLD);
  again.restore(d, true);
  EXPECT_TRUE(again.tracker().initiated());
  EXPECT_EQ(again.tracker().area(), area);
}

TEST(RunObservers, FieldOutputDueAndProgress)
{
  Box box("subsection Output\n  set Write VTU = false\n  set VTU interval = 10\n"
          "  set Progress interval = 1e9\nend\n");
  const auto   &solver = *box.solver;
  CrackObserver crack(*box.sim->lattice,
                      box.prm.fracture,
                      box.prm.output.directory,
                      2000.,
                      MPI_COMM_WORLD);
  FieldOutputObserver field(*box.sim->lattice,
                            crack.tracker(),
                            box.prm.output,
                            MPI_COMM_WORLD);
  // no field output: only the last step is an output step
  EXPECT_FALSE(field.due(10, 1e-6, false));
  EXPECT_TRUE(field.due(11, 1e-6, true));
  EXPECT_EQ(field.observe({solver, true, true}), "");
  EXPECT_TRUE(field.wrote());
  EXPECT_EQ(field.observe({solver, true, false}), "");
  EXPECT_FALSE(field.wrote());

  // progress: never within the interval at series steps, always at the last
  // step, nothing outside the loop
  solvers::StabilityWatch watch(box.prm.time, 1e4, 0, box.log);
  ProgressReport progress(box.log, crack.tracker(), 1e9, 1280., 1e-6, watch, MPI_COMM_WORLD);
  progress.start(0, 0.);
  StepState s{solver, true, false};
  s.loop = true;
  progress.observe(s);
  EXPECT_FALSE(progress.printed());
  s.last = true;
  progress.observe(s);
  EXPECT_TRUE(progress.printed());
  s.loop = false;
  progress.observe(s);
  EXPECT_FALSE(progress.printed());
}

TEST(RunObservers, CheckpointObserver)
{
  Box box("subsection Checkpoint\n  set Every steps = 2\nend\n");
  const auto       &solver = *box.solver;
  const std::string dir    = box.prm.output.directory;
  DynamicCheckpoint checkpoint(*box.sim, *box.loads, "parameters");
  solvers::StabilityWatch watch(box.prm.time, 1e4, 0, box.log);
  box.solver->stable_time_step(); // the cell bounds the watch arms from
  watch.start(*box.solver, 1e-8);
  CrackObserver      crack(*box.sim->lattice, box.prm.fracture, dir, 2000., MPI_COMM_WORLD);
  EnergyBalance      energy(*box.sim->lattice, crack.tracker(), solver, 0.05, dir, MPI_COMM_WORLD);
  ProbeSeries        probes(*box.sim->layout, box.prm.output.probe_points, dir, MPI_COMM_WORLD);
  const unsigned int last_series_step = 0;
  // (the three series a checkpoint holds)
  std::vector<RunObserver *> others{&crack, &probes, &energy};
  CheckpointObserver checkpoints(checkpoint,
                                 box.prm.checkpoint,
                                 dir,
                                 0,
                                 box.log,
                                 watch,
                                 1e-7,
                                 last_series_step,
                                 others,
                                 MPI_COMM_WORLD);
  // step 0 of the loop is due ('Every steps' = 2), outside the loop nothing
  StepState s{solver, true, false};
  EXPECT_EQ(checkpoints.observe(s), "");
  s.loop = true;
  EXPECT_EQ(checkpoints.observe(s), "");
  EXPECT_FALSE(checkpoints.interrupted());
  io::Json results;
  checkpoints.finish(solver, results);
  EXPECT_EQ(results["checkpoints_written"].get<unsigned int>(), 1u);
  const std::string file = results["last_checkpoint"].get<std::string>();
  EXPECT_TRUE(std::filesystem::exists(file)) << file;
  // it holds the other observers' parts: read back, the energy's series
  bool same_partition = false;
  const CheckpointData d = checkpoint.read(file, same_partition);
  EXPECT_TRUE(same_partition);
  ASSERT_EQ(d.series.size(), 3u);
  EXPECT_EQ(d.series[0].columns,
            (std::vector<std::string>{"time", "kinetic", "strain", "external_work", "residual", "fracture"}));
}

TEST(RunObservers, FractureEnergyOfASplitBlock)
{
  // The block cut at x = 0.02125 (mid-way between two layers of nodes) and
  // its right part moved rigidly by 2.5 mm along x: every bond across the
  // cut is past its cut-off, every other bond and angle at rest. The energy
  // the cracks hold is then the lattice's whole strain energy and, in closed
  // form, the sum over the cells' bonds across the cut of a_c times the
  // energy a bond of its length takes to break (model::bond_break_energy,
  // 2 c1 G_f / (phi E' l0) per unit a in 'fracture energy' mode); the crack
  // facets tile the cross-section W x W (their corners are the cut bonds'
  // midpoints, all on the plane x = 0.02125).
  for (const std::string mode : {"paper", "fracture energy"})
    {
      Box box("subsection Material\n  set Fracture model = " + mode +
              "\n  set Fracture energy = 20\n  set Tensile strength = "
              "3.05e6\nend\n");
      const double cut = 0.02125, delta = 2.5e-3;
      auto         s   = box.solver->state();
      const auto  &lid = box.sim->layout->node_local_index();
      const auto  &X   = box.sim->layout->reference_positions();
      for (unsigned int i = 0; i < lid.size(); ++i)
        if (lid[i] < s.u.size() && i % 3 == 0)
          s.u[lid[i]] = X[i] > cut ? delta : 0.;
      for (double &v : s.v)
        v = 0.;
      box.solver->set_state(s);
      box.solver->update_strain_energy();

      const auto &lattice = *box.sim->lattice;
      const auto &A       = lattice.arrays();
      const auto &pot =
        std::get<std::vector<model::NonlinearSW>>(lattice.potentials())[0];
      EXPECT_EQ(pot.stretch().active(), mode != "paper");
      double expected = 0., volume_over_length = 0.;
      for (unsigned int c = 0; c < A.n_cells(); ++c)
        for (int e = 0; e < 6; ++e)
          {
            constexpr int ends[6][2] = {
              {0, 1}, {0, 2}, {0, 3}, {1, 2}, {1, 3}, {2, 3}};
            const double x0 = A.X[3 * A.cell_nodes[4 * c + ends[e][0]]];
            const double x1 = A.X[3 * A.cell_nodes[4 * c + ends[e][1]]];
            if ((x0 > cut) != (x1 > cut))
              volume_over_length += lattice.cell_volume()[c] *
                                    A.edge_inv_l0[A.cell_edges[6 * c + e]];
            if ((x0 > cut) != (x1 > cut))
              expected +=
                A.cell_a[c] *
                model::bond_break_energy(pot, A.edge_inv_l0[A.cell_edges[6 * c + e]]);
          }
      expected = Utilities::MPI::sum(expected, MPI_COMM_WORLD);
      volume_over_length =
        Utilities::MPI::sum(volume_over_length, MPI_COMM_WORLD);
      const double fracture = Utilities::MPI::sum(
        lattice.fracture_energy(box.solver->positions().data()), MPI_COMM_WORLD);
      EXPECT_NEAR(fracture, expected, 1e-9 * expected) << mode;
      EXPECT_NEAR(box.solver->strain_energy(), expected, 1e-9 * expected) << mode;

      CrackObserver crack(*box.sim->lattice, box.prm.fracture, box.prm.output.directory, 2000., MPI_COMM_WORLD);
      EnergyBalance energy(*box.sim->lattice,
                           crack.tracker(),
                           *box.solver,
                           0.,
                           box.prm.output.directory,
                           MPI_COMM_WORLD);
      EXPECT_EQ(crack.observe({*box.solver, true, true}), "");
      EXPECT_EQ(energy.observe({*box.solver, true, true}), "");
      EXPECT_NEAR(crack.tracker().area(), W * W, 1e-12 * W * W) << mode;
      io::Json results;
      energy.finish(*box.solver, results);
      const double G = results["fracture_energy_per_area"].get<double>();
      EXPECT_NEAR(G, expected / (W * W), 1e-9 * G);
      if (mode == "paper")
        // the paper's law: E' l (-P(1)) / (2 c1) for bonds of its lengths
        // (2.5 to 4.3 mm): 5 to 9 J/m^2, growing with the cell
        EXPECT_GT(G, 0.);
      else
        {
          // a_c = V_c E' / (6 c1) and 2 c1 G_f / (phi E' l0) per unit a: G =
          // G_f / (3 phi A) sum over the cut cell-bonds of V_c / l0, with no
          // potential in it. For an isotropic set of bonds that is G_f / phi
          // (doc/theory.md section 10); a plane through a layer of this
          // box's cells cuts bonds of a few directions only, sum |n.u| 2.55
          // per cell instead of 3: G = 0.851 G_f / phi, on any box of this
          // pattern (phi = 0.85 was fitted to it and to a Gmsh bar).
          const double closed_form = 20. / (3. * model::crack_path_factor * W * W) *
                                     volume_over_length;
          EXPECT_NEAR(G, closed_form, 1e-9 * G);
          std::cout << "  split block, fracture energy mode: G = " << G
                    << " J/m^2 for G_f = 20 (" << G / 20. << " G_f)"
                    << std::endl;
          EXPECT_NEAR(G, 20., 0.02 * 20.);
        }
      if (mode == "paper")
        std::cout << "  split block, paper mode: G = " << G << " J/m^2"
                  << std::endl;
    }
}

// The crack scan evaluates the law only on cells with 3 bonds flagged by
// Lattice::flag_crack_candidates: every bond past its threshold must be
// flagged (else a crack would be missed), and a flagged bond short of it
// lies within the bound's margin (else the filter would filter nothing).
// Random displacements spread the bonds' stretches across the thresholds of
// both modes.
namespace
{
  // displacements uniform in +-2e-5 m on every DoF: the box's bonds spread
  // across the crack thresholds
  void
  displace_randomly(Box &box, const unsigned int seed)
  {
    auto                                   s = box.solver->state();
    std::mt19937                           random(seed);
    std::uniform_real_distribution<double> d(-2e-5, 2e-5);
    for (unsigned int i = 0; i < s.u.size(); ++i)
      s.u[i] = d(random);
    box.solver->set_state(s);
  }
} // namespace

TEST(RunObservers, CrackCandidatesHoldEveryBondPastItsThreshold)
{
  for (const std::string mode : {"paper", "fracture energy"})
    {
      Box box("subsection Material\n  set Fracture model = " + mode +
              "\n  set Fracture energy = 20\n  set Tensile strength = "
              "3.05e6\nend\n");
      displace_randomly(box, 7);
      const auto         &lattice = *box.sim->lattice;
      const auto         &A       = lattice.arrays();
      const auto         &x       = box.solver->positions();
      std::vector<uint8_t> flags;
      lattice.flag_crack_candidates(x.data(), flags);
      ASSERT_EQ(flags.size(), A.n_edges());
      unsigned int n_past = 0, n_flagged_short = 0, n_bonds = 0;
      for (unsigned int c = 0; c < A.n_cells(); ++c)
        {
          double rt[6], thr[6];
          lattice.reduced_stretches(c, x.data(), rt);
          lattice.crack_thresholds(c, thr);
          unsigned int n_over = 0;
          for (int e = 0; e < 6; ++e)
            {
              const int  edge = A.cell_edges[6 * c + e];
              const bool past = rt[e] > thr[e];
              n_over += past;
              ++n_bonds;
              n_past += past;
              if (past)
                EXPECT_TRUE(flags[edge]) << mode << ": cell " << c;
              else if (flags[edge])
                {
                  ++n_flagged_short;
                  // the bound is 1e-6 under the threshold in L^2: within
                  // about 5e-7 in rt (times the law's stretch in rt')
                  const double rt_raw =
                    std::get<std::vector<model::NonlinearSW>>(
                      lattice.potentials())[A.cell_group[c]]
                      .unreduced(rt[e], A.edge_inv_l0[edge]);
                  const double rt_thr =
                    std::get<std::vector<model::NonlinearSW>>(
                      lattice.potentials())[A.cell_group[c]]
                      .unreduced(thr[e], A.edge_inv_l0[edge]);
                  EXPECT_GT(rt_raw, rt_thr * (1. - 1e-6)) << mode;
                }
            }
          EXPECT_GE(lattice.n_flagged_bonds(c, flags), n_over) << mode;
        }
      // not vacuous: a part of the bonds past, most short of it
      EXPECT_GT(n_past, n_bonds / 50) << mode;
      EXPECT_LT(n_past, n_bonds / 2) << mode;
      EXPECT_LE(n_flagged_short, n_bonds / 1000 + 1) << mode;
    }
}

TEST(RunObservers, EdgePassListsTheCrackCandidates)
{
  // the list the force evaluation's edge passes make equals the flag pass
  // of its own (unstaged and staged), and the candidate cells are those
  // with enough flagged bonds
  Box box("subsection Material\n  set Fracture model = fracture energy\n"
          "  set Fracture energy = 20\n  set Tensile strength = 3.05e6\nend\n");
  displace_randomly(box, 11);
  auto               &lattice = *box.sim->lattice;
  const auto         &A       = lattice.arrays();
  const auto         &x       = box.solver->positions();
  std::vector<uint8_t> flags;
  lattice.flag_crack_candidates(x.data(), flags);
  std::vector<unsigned int> expected_edges, expected_cells[2];
  for (unsigned int e = 0; e < A.n_edges(); ++e)
    if (flags[e])
      expected_edges.push_back(e);
  for (unsigned int c = 0; c < A.n_cells(); ++c)
    for (const unsigned int k : {0u, 1u})
      if (lattice.n_flagged_bonds(c, flags) >= (k == 0 ? 1u : 3u))
        expected_cells[k].push_back(c);
  ASSERT_GT(expected_cells[1].size(), 0u);
  ASSERT_LT(expected_edges.size(), A.n_edges() / 2);

  // positions() since the last evaluation: a pass of its own
  EXPECT_EQ(lattice.crack_candidate_edges(x.data()), expected_edges);
  std::vector<double> f(x.size(), 0.);
  // without the listing (the default), an evaluation leaves no list: the
  // candidates still come right (from a pass of their own)
  lattice.add_internal_forces(x.data(), f.data(), false);
  EXPECT_EQ(lattice.crack_candidate_edges(x.data()), expected_edges);
  lattice.list_crack_candidates(true);
  for (const bool staged : {false, true})
    {
      if (staged)
        for (const auto stage : {lattice::ForceStage::without_ghosts,
                                 lattice::ForceStage::with_ghosts,
                                 lattice::ForceStage::after_ghosts})
          lattice.add_internal_forces(x.data(), f.data(), false, stage);
      else
        lattice.add_internal_forces(x.data(), f.data(), false);
      EXPECT_EQ(lattice.crack_candidate_edges(x.data()), expected_edges)
        << "staged " << staged;
      EXPECT_EQ(lattice.crack_candidate_cells(x.data(), 1), expected_cells[0]);
      EXPECT_EQ(lattice.crack_candidate_cells(x.data(), 3), expected_cells[1]);
    }
  // other positions than the evaluation's: not its list
  std::vector<double> y = x;
  for (auto &v : y)
    v *= 1. + 1e-3;
  lattice.flag_crack_candidates(y.data(), flags);
  std::vector<unsigned int> stretched;
  for (unsigned int e = 0; e < A.n_edges(); ++e)
    if (flags[e])
      stretched.push_back(e);
  EXPECT_NE(stretched, expected_edges);
  EXPECT_EQ(lattice.crack_candidate_edges(y.data()), stretched);
}

// The input a checkpoint is matched by leaves out 'Potential/Reference
// cosine precision' at its default, so checkpoints written before the entry
// existed (which hold no such entry) still restart; set to single, it is in.
TEST(RunObservers, RestartInputLeavesOutTheNewEntryAtItsDefault)
{
  ParameterHandler handler;
  clbc::problems::Parameters::declare_parameters(handler);
  const std::string at_default = clbc::io::restart_relevant_parameters(handler);
  EXPECT_EQ(at_default.find("Reference cosine precision"), std::string::npos);
  EXPECT_NE(at_default.find("Cut-off"), std::string::npos); // the rest is in
  handler.enter_subsection("Potential");
  handler.set("Reference cosine precision", "single");
  handler.leave_subsection();
  EXPECT_NE(clbc::io::restart_relevant_parameters(handler).find(
              "\"Reference cosine precision\":\"single\""),
            std::string::npos);
}
