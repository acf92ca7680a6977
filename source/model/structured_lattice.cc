#include <clbc/model/cell_kernel.h>
#include <clbc/model/structured_lattice.h>

#include <random>

namespace clbc::model
{
  StructuredTetMesh::StructuredTetMesh(const int          n,
                                       const double       jitter,
                                       const unsigned int seed)
  {
    std::mt19937                           rng(seed);
    std::uniform_real_distribution<double> shift(-jitter, jitter);
    auto                                   id = [n](int i, int j, int k) {
      return i + (n + 1) * (j + (n + 1) * k);
    };
    for (int k = 0; k <= n; ++k)
      for (int j = 0; j <= n; ++j)
        for (int i = 0; i <= n; ++i)
          for (int c : {i, j, k})
            X.push_back(c + shift(rng));
    // the 6 monotone paths from (0,0,0) to (1,1,1) through the cube
    const int paths[6][3] = {
      {0, 1, 2}, {0, 2, 1}, {1, 0, 2}, {1, 2, 0}, {2, 0, 1}, {2, 1, 0}};
    for (int k = 0; k < n; ++k)
      for (int j = 0; j < n; ++j)
        for (int i = 0; i < n; ++i)
          for (const auto &p : paths)
            {
              int v[3] = {i, j, k};
              int t[4];
              t[0] = id(i, j, k);
              for (int s = 0; s < 3; ++s)
                {
                  ++v[p[s]];
                  t[s + 1] = id(v[0], v[1], v[2]);
                }
              double Xc[12];
              for (int a = 0; a < 4; ++a)
                for (int c = 0; c < 3; ++c)
                  Xc[3 * a + c] = X[3 * t[a] + c];
              if (tetrahedron_volume(Xc) < 0.)
                std::swap(t[2], t[3]);
              cells.insert(cells.end(), t, t + 4);
            }
  }
} // namespace clbc::model
