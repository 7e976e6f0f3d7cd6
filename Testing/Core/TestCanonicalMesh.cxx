// deform::Canonicalize: the same canonical mesh for every numbering and every cut into
// pieces (shared points duplicated, cells repeated), with each cell's orientation kept.
#include "CanonicalMesh.h"

#include <gtest/gtest.h>

#include <Eigen/Dense>

#include <algorithm>
#include <numeric>
#include <random>

namespace
{
// A 4 x 4 x 4 grid of points, each cube cut into 6 positively oriented tetrahedra.
void Grid(Eigen::MatrixX3d& points, Eigen::MatrixXi& tets)
{
  const int n = 4;
  points.resize(n * n * n, 3);
  auto id = [n](int i, int j, int k) { return i + n * (j + n * k); };
  for (int k = 0; k < n; ++k)
    for (int j = 0; j < n; ++j)
      for (int i = 0; i < n; ++i)
        points.row(id(i, j, k)) << i, j + 0.1 * i, k - 0.05 * j;
  std::vector<std::array<int, 4>> t;
  for (int k = 0; k + 1 < n; ++k)
    for (int j = 0; j + 1 < n; ++j)
      for (int i = 0; i + 1 < n; ++i)
      {
        const int v[8] = { id(i, j, k), id(i + 1, j, k), id(i + 1, j + 1, k), id(i, j + 1, k),
          id(i, j, k + 1), id(i + 1, j, k + 1), id(i + 1, j + 1, k + 1), id(i, j + 1, k + 1) };
        const int cube[6][4] = { { 0, 1, 2, 6 }, { 0, 2, 3, 6 }, { 0, 3, 7, 6 }, { 0, 7, 4, 6 },
          { 0, 4, 5, 6 }, { 0, 5, 1, 6 } };
        for (const auto& c : cube)
          t.push_back({ v[c[0]], v[c[1]], v[c[2]], v[c[3]] });
      }
  tets.resize(static_cast<Eigen::Index>(t.size()), 4);
  for (std::size_t c = 0; c < t.size(); ++c)
    tets.row(static_cast<Eigen::Index>(c)) << t[c][0], t[c][1], t[c][2], t[c][3];
}

double Volume(const Eigen::MatrixX3d& p, const Eigen::MatrixXi& t, Eigen::Index c)
{
  const Eigen::Vector3d a = p.row(t(c, 1)) - p.row(t(c, 0));
  const Eigen::Vector3d b = p.row(t(c, 2)) - p.row(t(c, 0));
  const Eigen::Vector3d d = p.row(t(c, 3)) - p.row(t(c, 0));
  return a.cross(b).dot(d) / 6.0;
}
} // namespace

TEST(CanonicalMesh, EveryNumberingAndEveryCutGiveOneMesh)
{
  Eigen::MatrixX3d points;
  Eigen::MatrixXi tets;
  Grid(points, tets);
  for (Eigen::Index c = 0; c < tets.rows(); ++c)
  {
    ASSERT_GT(Volume(points, tets, c), 0);
  }
  const deform::CanonicalMesh reference = deform::Canonicalize(points, tets);
  ASSERT_EQ(reference.Points.rows(), points.rows());
  ASSERT_EQ(reference.Cells.rows(), tets.rows());
  for (Eigen::Index c = 0; c < reference.Cells.rows(); ++c)
  {
    EXPECT_GT(Volume(reference.Points, reference.Cells, c), 0) << "orientation kept";
    EXPECT_EQ(reference.Cells(c, 0), reference.Cells.row(c).minCoeff()) << "starts at its smallest";
  }
  for (Eigen::Index i = 0; i < points.rows(); ++i)
  {
    EXPECT_EQ(reference.Points.row(reference.PointMap[i]), points.row(i));
  }

  // Two pieces: cells split by a plane, each piece with its own numbering of the points it
  // uses (shared points duplicated), some cells in both (ghost cells), turned and shuffled.
  std::mt19937 random(5);
  Eigen::MatrixX3d cutPoints(0, 3);
  std::vector<std::array<int, 4>> cutCells;
  for (int piece = 0; piece < 2; ++piece)
  {
    std::vector<int> local(static_cast<std::size_t>(points.rows()), -1);
    std::vector<Eigen::Index> used;
    for (Eigen::Index c = 0; c < tets.rows(); ++c)
    {
      const double x = (points(tets(c, 0), 0) + points(tets(c, 1), 0) + points(tets(c, 2), 0) +
                         points(tets(c, 3), 0)) /
        4;
      const bool mine = piece == 0 ? x < 1.7 : x > 1.3; // an overlap: repeated cells
      if (!mine)
        continue;
      std::array<int, 4> cell{};
      for (int k = 0; k < 4; ++k)
      {
        const Eigen::Index v = tets(c, k);
        if (local[v] < 0)
        {
          local[v] = static_cast<int>(used.size());
          used.push_back(v);
        }
        cell[k] = local[v];
      }
      // An even permutation keeps the orientation: (1 2 3) -> (2 3 1).
      if (random() % 2)
        cell = { cell[0], cell[2], cell[3], cell[1] };
      for (int& v : cell)
        v += static_cast<int>(cutPoints.rows());
      cutCells.push_back(cell);
    }
    const Eigen::Index offset = cutPoints.rows();
    cutPoints.conservativeResize(offset + static_cast<Eigen::Index>(used.size()), 3);
    for (std::size_t u = 0; u < used.size(); ++u)
      cutPoints.row(offset + static_cast<Eigen::Index>(u)) = points.row(used[u]);
  }
  std::shuffle(cutCells.begin(), cutCells.end(), random);
  Eigen::MatrixXi cut(static_cast<Eigen::Index>(cutCells.size()), 4);
  for (std::size_t c = 0; c < cutCells.size(); ++c)
    cut.row(static_cast<Eigen::Index>(c)) << cutCells[c][0], cutCells[c][1], cutCells[c][2],
      cutCells[c][3];
  ASSERT_GT(cutPoints.rows(), points.rows()) << "shared points are duplicated";
  ASSERT_GT(cut.rows(), tets.rows()) << "some cells are repeated";

  const deform::CanonicalMesh again = deform::Canonicalize(cutPoints, cut);
  EXPECT_EQ(again.Points, reference.Points);
  EXPECT_EQ(again.Cells, reference.Cells);
  for (Eigen::Index i = 0; i < cutPoints.rows(); ++i)
  {
    EXPECT_EQ(again.Points.row(again.PointMap[i]), cutPoints.row(i));
  }
  // Each input cell maps to the canonical cell with its points.
  ASSERT_EQ(again.CellMap.size(), static_cast<std::size_t>(cut.rows()));
  for (Eigen::Index c = 0; c < cut.rows(); ++c)
  {
    std::vector<Eigen::Index> a, b;
    for (int k = 0; k < 4; ++k)
    {
      a.push_back(again.PointMap[cut(c, k)]);
      b.push_back(again.Cells(again.CellMap[c], k));
    }
    std::sort(a.begin(), a.end());
    std::sort(b.begin(), b.end());
    EXPECT_EQ(a, b);
  }
}

TEST(CanonicalMesh, TrianglesKeepTheirWindingAndPointsAloneAreSorted)
{
  Eigen::MatrixX3d points(4, 3);
  points << 1, 0, 0, 0, 0, 0, 0, 1, 0, 1, 0, 0; // point 3 repeats point 0
  Eigen::MatrixXi triangles(3, 3);
  triangles << 0, 1, 2, // counter-clockwise seen from +z
    2, 3, 1,            // the same triangle, turned, through the duplicate
    1, 0, 2;            // the same points, the other winding
  const deform::CanonicalMesh mesh = deform::Canonicalize(points, triangles);
  ASSERT_EQ(mesh.Points.rows(), 3);
  EXPECT_EQ(mesh.PointMap[0], mesh.PointMap[3]);
  ASSERT_EQ(mesh.Cells.rows(), 1) << "one triangle, whatever its winding";
  const Eigen::Vector3d a = mesh.Points.row(mesh.Cells(0, 1)) - mesh.Points.row(mesh.Cells(0, 0));
  const Eigen::Vector3d b = mesh.Points.row(mesh.Cells(0, 2)) - mesh.Points.row(mesh.Cells(0, 0));
  // The first two have the smaller turned order, and their winding (normal -z) is kept.
  EXPECT_LT(a.cross(b)[2], 0.0);

  // No cells: the sorted distinct points.
  const deform::CanonicalMesh cloud = deform::Canonicalize(points, Eigen::MatrixXi(0, 0));
  ASSERT_EQ(cloud.Points.rows(), 3);
  EXPECT_EQ(cloud.Cells.rows(), 0);
  for (Eigen::Index i = 1; i < cloud.Points.rows(); ++i)
  {
    const Eigen::RowVector3d p = cloud.Points.row(i - 1), q = cloud.Points.row(i);
    EXPECT_TRUE(std::lexicographical_compare(p.data(), p.data() + 3, q.data(), q.data() + 3));
  }
}
