// P1 stiffness and mass matrices on tetrahedra (see the header).
#include "TetrahedralFEM.h"

#include <Eigen/LU>

#include <algorithm>
#include <cmath>
#include <vector>

namespace deform
{
double TetrahedronStiffness(const Eigen::Vector3d& p0, const Eigen::Vector3d& p1,
  const Eigen::Vector3d& p2, const Eigen::Vector3d& p3, Eigen::Matrix4d& local,
  Eigen::Matrix3d* inverseJacobian)
{
  Eigen::Matrix3d jacobian;
  jacobian.col(0) = p1 - p0;
  jacobian.col(1) = p2 - p0;
  jacobian.col(2) = p3 - p0;
  const double maxEdge2 = std::max(
    { jacobian.col(0).squaredNorm(), jacobian.col(1).squaredNorm(), jacobian.col(2).squaredNorm(),
      (p2 - p1).squaredNorm(), (p3 - p1).squaredNorm(), (p3 - p2).squaredNorm() });
  const double det = jacobian.determinant();
  local.setZero();
  if (inverseJacobian)
  {
    inverseJacobian->setZero();
  }
  if (!(std::abs(det) > 1e-12 * std::pow(maxEdge2, 1.5)))
  {
    return 0.0;
  }
  const Eigen::Matrix3d inverse = jacobian.inverse();
  if (inverseJacobian)
  {
    *inverseJacobian = inverse;
  }
  // Row a: grad(l_a); l_1..3 = J^-1 (x - p0), l_0 = 1 - l_1 - l_2 - l_3.
  Eigen::Matrix<double, 4, 3> gradients;
  gradients.bottomRows<3>() = inverse;
  gradients.row(0) = -inverse.colwise().sum();
  local = (std::abs(det) / 6.0) * gradients * gradients.transpose();
  return det / 6.0;
}

Eigen::SparseMatrix<double> StiffnessMatrix(
  const Eigen::MatrixX3d& nodes, const Eigen::MatrixX4i& tets)
{
  std::vector<Eigen::Triplet<double>> entries;
  entries.reserve(16 * tets.rows());
  Eigen::Matrix4d local;
  for (Eigen::Index t = 0; t < tets.rows(); ++t)
  {
    if (TetrahedronStiffness(nodes.row(tets(t, 0)).transpose(), nodes.row(tets(t, 1)).transpose(),
          nodes.row(tets(t, 2)).transpose(), nodes.row(tets(t, 3)).transpose(), local) == 0.0)
    {
      continue;
    }
    for (int a = 0; a < 4; ++a)
    {
      for (int b = 0; b < 4; ++b)
      {
        entries.emplace_back(tets(t, a), tets(t, b), local(a, b));
      }
    }
  }
  Eigen::SparseMatrix<double> k(nodes.rows(), nodes.rows());
  k.setFromTriplets(entries.begin(), entries.end());
  return k;
}

namespace
{
double TetVolume(const Eigen::MatrixX3d& nodes, const Eigen::MatrixX4i& tets, Eigen::Index t)
{
  const Eigen::Vector3d p0 = nodes.row(tets(t, 0)).transpose();
  Eigen::Matrix3d j;
  for (int c = 1; c < 4; ++c)
  {
    j.col(c - 1) = nodes.row(tets(t, c)).transpose() - p0;
  }
  return std::abs(j.determinant()) / 6.0;
}
} // namespace

Eigen::VectorXd LumpedMass(const Eigen::MatrixX3d& nodes, const Eigen::MatrixX4i& tets)
{
  Eigen::VectorXd m = Eigen::VectorXd::Zero(nodes.rows());
  for (Eigen::Index t = 0; t < tets.rows(); ++t)
  {
    const double v = TetVolume(nodes, tets, t) / 4.0;
    for (int c = 0; c < 4; ++c)
    {
      m[tets(t, c)] += v;
    }
  }
  return m;
}

Eigen::SparseMatrix<double> MassMatrix(
  const Eigen::MatrixX3d& nodes, const Eigen::MatrixX4i& tets, bool lumped)
{
  std::vector<Eigen::Triplet<double>> entries;
  entries.reserve((lumped ? 4 : 16) * tets.rows());
  for (Eigen::Index t = 0; t < tets.rows(); ++t)
  {
    const double v = TetVolume(nodes, tets, t);
    for (int a = 0; a < 4; ++a)
    {
      if (lumped)
      {
        entries.emplace_back(tets(t, a), tets(t, a), v / 4.0);
        continue;
      }
      for (int b = 0; b < 4; ++b)
      {
        entries.emplace_back(tets(t, a), tets(t, b), v * (a == b ? 2.0 : 1.0) / 20.0);
      }
    }
  }
  Eigen::SparseMatrix<double> m(nodes.rows(), nodes.rows());
  m.setFromTriplets(entries.begin(), entries.end());
  return m;
}
} // namespace deform
