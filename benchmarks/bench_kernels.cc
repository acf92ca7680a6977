// The hot loops alone, on flat arrays: (a) the internal-force loop over a
// ~100,000-cell tetrahedral lattice, (b) the per-cell exact stiffness.
// Reported per cell: ns/cell = time per iteration / n_cells.
//
//   build/benchmarks/bench_kernels --benchmark_counters_tabular=true
#include <clbc/model/cell_kernel.h>
#include <clbc/model/force_loop.h>

#include <benchmark/benchmark.h>

#include <random>

using namespace clbc::model;

namespace
{
  // n^3 jittered cubes, 6 tetrahedra each (Freudenthal), nodes in
  // lexicographic order: 1.17 edges per cell, like an unstructured tet mesh.
  struct Mesh
  {
    std::vector<double> X;
    std::vector<int>    cells;
    explicit Mesh(int n)
    {
      std::mt19937                           rng(1);
      std::uniform_real_distribution<double> jitter(-0.15, 0.15);
      auto                                   id = [n](int i, int j, int k) {
        return i + (n + 1) * (j + (n + 1) * k);
      };
      for (int k = 0; k <= n; ++k)
        for (int j = 0; j <= n; ++j)
          for (int i = 0; i <= n; ++i)
            for (int c : {i, j, k})
              X.push_back(c + jitter(rng));
      const int perms[6][3] = {
        {0, 1, 2}, {0, 2, 1}, {1, 0, 2}, {1, 2, 0}, {2, 0, 1}, {2, 1, 0}};
      for (int k = 0; k < n; ++k)
        for (int j = 0; j < n; ++j)
          for (int i = 0; i < n; ++i)
            for (const auto &p : perms)
              {
                int v[3] = {i, j, k}, t[4];
                t[0]     = id(i, j, k);
                for (int s = 0; s < 3; ++s)
                  {
                    ++v[p[s]];
                    t[s + 1] = id(v[0], v[1], v[2]);
                  }
                cells.insert(cells.end(), t, t + 4);
              }
    }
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
    const Mesh          m(state.range(0));
    const TetLattice    lat = make_lattice(pot, m);
    const auto          x   = strained(m.X, 1e-4);
    const CellTopology &tet = CellTopology::tetrahedron();
    double              xc[12], il[6], g[12], H[144];
    for (auto _ : state)
      for (unsigned int c = 0; c < lat.n_cells(); ++c)
        {
          for (int v = 0; v < 4; ++v)
            for (int k = 0; k < 3; ++k)
              xc[3 * v + k] = x[3 * lat.cell_nodes[4 * c + v] + k];
          for (int e = 0; e < 6; ++e)
            il[e] = lat.edge_inv_l0[lat.cell_edges[6 * c + e]];
          evaluate_cell(pot,
                        tet,
                        xc,
                        il,
                        &lat.cell_c0[12 * c],
                        lat.cell_a[c],
                        lat.cell_b[c],
                        g,
                        H);
          benchmark::DoNotOptimize(H);
        }
    state.counters["cells"] = lat.n_cells();
    state.counters["ns/cell"] =
      benchmark::Counter(double(lat.n_cells()) * state.iterations(),
                         benchmark::Counter::kIsRate |
                           benchmark::Counter::kInvert);
  }

  const NonlinearSW nonlinear({12., 6., 1.0114, 0.8});
  const LinearSW    linear;
} // namespace

// 26^3 x 6 = 105,456 cells; 13^3 x 6 = 13,182 (in cache) and 44^3 x 6 = 511,104
BENCHMARK_CAPTURE(force_loop, nonlinear, nonlinear)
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
BENCHMARK_MAIN();
