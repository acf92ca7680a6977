// The hot loops alone, on flat arrays: (a) the internal-force loop over a
// ~100,000-cell tetrahedral lattice, (b) the per-cell exact stiffness, (c)
// the stability watch's bound over all cells (stable_time_step.h), cell by
// cell and batched (stiffness_bounds.h).
// Reported per cell: ns/cell = time per iteration / n_cells.
//
//   build/benchmarks/bench_kernels --benchmark_counters_tabular=true
#include <clbc/model/cell_kernel.h>
#include <clbc/model/force_loop.h>
#include <clbc/model/fracture_law.h>
#include <clbc/model/stable_time_step.h>
#include <clbc/model/stiffness_bounds.h>
#include <clbc/model/structured_lattice.h>

#include <benchmark/benchmark.h>

#include <random>

using namespace clbc::model;

namespace
{
  // the benchmark lattice: jitter 0.15, as distorted as a Gmsh mesh's cells
  struct Mesh : StructuredTetMesh
  {
    explicit Mesh(int n)
      : StructuredTetMesh(n, 0.15, 1)
    {}
  };

  template <class Pot>
  TetLattice
  make_lattice(const Pot &pot, const Mesh &m)
  {
    const unsigned int  nc = m.cells.size() / 4;
    std::vector<double> a(nc), b(nc);
    for (unsigned int c = 0; c < nc; ++c)
      {
        double Xc[12];
        for (int v = 0; v < 4; ++v)
          for (int k = 0; k < 3; ++k)
            Xc[3 * v + k] = m.X[3 * m.cells[4 * c + v] + k];
        pot.calibrate(
          50e9, 0.2, std::abs(tetrahedron_volume(Xc)), 4, a[c], b[c]);
      }
    return TetLattice::build(m.X.size() / 3, m.X, m.cells, a, b);
  }

  std::vector<double>
  strained(const std::vector<double> &X, double eps)
  {
    std::vector<double>                    x(X);
    std::mt19937                           rng(2);
    std::uniform_real_distribution<double> u(-1e-5, 1e-5);
    for (unsigned int i = 0; i < x.size(); ++i)
      x[i] = X[i] * (1. + (i % 3 == 2 ? eps : -0.2 * eps)) + u(rng);
    return x;
  }

  template <class Pot>
  void
  force_loop(benchmark::State &state, const Pot &pot)
  {
    const Mesh          m(state.range(0));
    const TetLattice    lat = make_lattice(pot, m);
    const auto          x   = strained(m.X, 1e-4);
    std::vector<double> f(x.size());
    EdgeScratch         scratch;
    for (auto _ : state)
      {
        std::fill(f.begin(), f.end(), 0.);
        add_internal_forces(pot, lat, x.data(), f.data(), scratch);
        benchmark::DoNotOptimize(f.data());
        benchmark::ClobberMemory();
      }
    state.counters["cells"]      = lat.n_cells();
    state.counters["edges/cell"] = double(lat.n_edges()) / lat.n_cells();
    state.counters["ns/cell"] =
      benchmark::Counter(double(lat.n_cells()) * state.iterations(),
                         benchmark::Counter::kIsRate |
                           benchmark::Counter::kInvert);
  }

  template <class Pot>
  void
  stiffness(benchmark::State &state, const Pot &pot)
  {
    const Mesh       m(state.range(0));
    const TetLattice lat = make_lattice(pot, m);
    const auto       x   = strained(m.X, 1e-4);
    double           g[12], H[144];
    for (auto _ : state)
      for (unsigned int c = 0; c < lat.n_cells(); ++c)
        {
          evaluate_tet(pot, lat, c, x.data(), g, H);
          benchmark::DoNotOptimize(H);
        }
    state.counters["cells"] = lat.n_cells();
    state.counters["ns/cell"] =
      benchmark::Counter(double(lat.n_cells()) * state.iterations(),
                         benchmark::Counter::kIsRate |
                           benchmark::Counter::kInvert);
  }

  // the full check of the stability watch: every cell's bound, as the solver
  // took it cell by cell (gathered, scalar) and batched
  template <class Pot>
  void
  bound_scalar(benchmark::State &state, const Pot &pot)
  {
    const Mesh          m(state.range(0));
    const TetLattice    lat = make_lattice(pot, m);
    const auto          x   = strained(m.X, 1e-4);
    std::vector<double> bound(lat.n_cells());
    for (auto _ : state)
      {
        for (unsigned int c = 0; c < lat.n_cells(); ++c)
          {
            double xc[12], il[6];
            lat.gather_cell(c, x.data(), xc, il);
            bound[c] = cell_stiffness_bound(pot,
                                            xc,
                                            il,
                                            &lat.cell_c0[12 * c],
                                            lat.cell_a[c],
                                            lat.cell_b[c]);
          }
        benchmark::DoNotOptimize(bound.data());
        benchmark::ClobberMemory();
      }
    state.counters["cells"] = lat.n_cells();
    state.counters["ns/cell"] =
      benchmark::Counter(double(lat.n_cells()) * state.iterations(),
                         benchmark::Counter::kIsRate |
                           benchmark::Counter::kInvert);
  }

  template <class Pot>
  void
  bound_batched(benchmark::State &state, const Pot &pot)
  {
    const Mesh            m(state.range(0));
    const TetLattice      lat = make_lattice(pot, m);
    const auto            x   = strained(m.X, 1e-4);
    std::vector<double>   bound(lat.n_cells());
    StiffnessBoundScratch scratch;
    for (auto _ : state)
      {
        cell_stiffness_bounds(
          &pot, lat, x.data(), nullptr, lat.n_cells(), bound.data(), scratch);
        benchmark::DoNotOptimize(bound.data());
        benchmark::ClobberMemory();
      }
    state.counters["cells"] = lat.n_cells();
    state.counters["ns/cell"] =
      benchmark::Counter(double(lat.n_cells()) * state.iterations(),
                         benchmark::Counter::kIsRate |
                           benchmark::Counter::kInvert);
  }

  const NonlinearSW nonlinear({12., 6., 1.0114, 0.8});
  // the same law in 'fracture energy' mode (s about 3 on these 0.15 m bonds)
  const NonlinearSW fracture_energy(
    {12., 6., 1.0114, 0.8},
    stretch_for_fracture_energy(nonlinear, 50e9, 0.2, 1000.));
  const LinearSW linear;
} // namespace

// 26^3 x 6 = 105,456 cells; 13^3 x 6 = 13,182 (in cache) and 44^3 x 6 = 511,104
BENCHMARK_CAPTURE(force_loop, nonlinear, nonlinear)
  ->Arg(13)
  ->Arg(26)
  ->Arg(44)
  ->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(force_loop, fracture_energy, fracture_energy)
  ->Arg(13)
  ->Arg(26)
  ->Arg(44)
  ->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(force_loop, linear, linear)
  ->Arg(26)
  ->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(stiffness, nonlinear, nonlinear)
  ->Arg(26)
  ->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(bound_scalar, nonlinear, nonlinear)
  ->Arg(26)
  ->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(bound_batched, nonlinear, nonlinear)
  ->Arg(13)
  ->Arg(26)
  ->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(bound_batched, fracture_energy, fracture_energy)
  ->Arg(26)
  ->Unit(benchmark::kMillisecond);
BENCHMARK_MAIN();
