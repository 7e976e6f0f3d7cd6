// A conforming tetrahedral grid for the core tests (skinning weights, sparse Cholesky).
#ifndef deform_KuhnGrid_h
#define deform_KuhnGrid_h

#include <Eigen/Core>

namespace deform_test
{
// A grid of nx x ny x nz unit cubes, each split into 6 tetrahedra along its main diagonal
// (Kuhn/Freudenthal): conforming, and symmetric under permutations of the axes and under
// the central inversion.
struct Grid
{
  int Nx, Ny, Nz;
  Eigen::MatrixX3d Nodes;
  Eigen::MatrixX4i Tets;
  int Id(int i, int j, int k) const { return (k * (this->Ny + 1) + j) * (this->Nx + 1) + i; }
};

inline Grid MakeGrid(int nx, int ny, int nz, double h = 1.0)
{
  Grid g{ nx, ny, nz, {}, {} };
  g.Nodes.resize((nx + 1) * (ny + 1) * (nz + 1), 3);
  for (int k = 0; k <= nz; ++k)
    for (int j = 0; j <= ny; ++j)
      for (int i = 0; i <= nx; ++i)
        g.Nodes.row(g.Id(i, j, k)) << h * i, h * j, h * k;
  const int perms[6][3] = { { 0, 1, 2 }, { 0, 2, 1 }, { 1, 0, 2 }, { 1, 2, 0 }, { 2, 0, 1 },
    { 2, 1, 0 } };
  g.Tets.resize(6 * nx * ny * nz, 4);
  int t = 0;
  for (int k = 0; k < nz; ++k)
    for (int j = 0; j < ny; ++j)
      for (int i = 0; i < nx; ++i)
        for (const auto& p : perms)
        {
          int c[3] = { i, j, k };
          g.Tets(t, 0) = g.Id(c[0], c[1], c[2]);
          for (int s = 0; s < 3; ++s)
          {
            ++c[p[s]];
            g.Tets(t, s + 1) = g.Id(c[0], c[1], c[2]);
          }
          ++t;
        }
  return g;
}
} // namespace deform_test

#endif
