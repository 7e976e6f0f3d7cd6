// vtkDeformationFilter: the map of the points, and of the vectors and normals carried
// through it (by the Jacobian J and by cof(J)), with finite-difference Jacobians for the
// methods that have no analytic one.
#include "vtkDeformationFilter.h"
#include "vtkDeformationFilterInternals.h"

#include "vtkArrayDispatch.h"
#include "vtkCellData.h"
#include "vtkDataArrayRange.h"
#include "vtkDoubleArray.h"
#include "vtkFloatArray.h"
#include "vtkIdList.h"
#include "vtkPointData.h"
#include "vtkPointSet.h"
#include "vtkPoints.h"
#include "vtkSMPTools.h"

#include <algorithm>
#include <atomic>
#include <cmath>

namespace
{
// Points are mapped in blocks through small stack buffers, so that subclasses see plain
// double arrays whatever the input's precision, at no extra memory.
constexpr vtkIdType BlockSize = 256;
// Work is split into this many sequential chunks, between which progress is reported.
constexpr int ProgressChunks = 10;

inline double Det3(const double* J)
{
  return J[0] * (J[4] * J[8] - J[5] * J[7]) - J[1] * (J[3] * J[8] - J[5] * J[6]) +
    J[2] * (J[3] * J[7] - J[4] * J[6]);
}

// n' = cof(J) n = det(J) J^-T n, normalised: J^-T n where J keeps orientation, and the
// deformed faces' own winding where J inverts it (det J < 0). Rows r0, r1, r2 of J give
// cof(J) = [r1 x r2; r2 x r0; r0 x r1]. A degenerate J (zero result) keeps the normal.
inline void TransformNormal(const double* J, const double n[3], double out[3])
{
  const double* r0 = J;
  const double* r1 = J + 3;
  const double* r2 = J + 6;
  double c[3][3];
  c[0][0] = r1[1] * r2[2] - r1[2] * r2[1];
  c[0][1] = r1[2] * r2[0] - r1[0] * r2[2];
  c[0][2] = r1[0] * r2[1] - r1[1] * r2[0];
  c[1][0] = r2[1] * r0[2] - r2[2] * r0[1];
  c[1][1] = r2[2] * r0[0] - r2[0] * r0[2];
  c[1][2] = r2[0] * r0[1] - r2[1] * r0[0];
  c[2][0] = r0[1] * r1[2] - r0[2] * r1[1];
  c[2][1] = r0[2] * r1[0] - r0[0] * r1[2];
  c[2][2] = r0[0] * r1[1] - r0[1] * r1[0];
  double len2 = 0;
  for (int k = 0; k < 3; ++k)
  {
    out[k] = c[k][0] * n[0] + c[k][1] * n[1] + c[k][2] * n[2];
    len2 += out[k] * out[k];
  }
  if (len2 > 0 && std::isfinite(len2))
  {
    const double inv = 1.0 / std::sqrt(len2);
    out[0] *= inv;
    out[1] *= inv;
    out[2] *= inv;
  }
  else
  {
    out[0] = n[0];
    out[1] = n[1];
    out[2] = n[2];
  }
}

inline void TransformVector(const double* J, const double v[3], double out[3])
{
  for (int r = 0; r < 3; ++r)
  {
    out[r] = J[3 * r] * v[0] + J[3 * r + 1] * v[1] + J[3 * r + 2] * v[2];
  }
}
} // namespace

// A 3-component array carried through the map: vectors by J, normals by J^-T.
struct vtkDeformationFilter::GeometricArray
{
  vtkDataArray* In;
  vtkSmartPointer<vtkDataArray> Out;
  bool IsNormal;
  int Attribute; // vtkDataSetAttributes::NORMALS or VECTORS if active, else -1
};

namespace
{
using GeometricArray = vtkDeformationFilter::GeometricArray;

template <typename T>
void TransformTuples(const T* in, T* out, vtkIdType n, const double* J, bool normal)
{
  for (vtkIdType i = 0; i < n; ++i)
  {
    const double v[3] = { static_cast<double>(in[3 * i]), static_cast<double>(in[3 * i + 1]),
      static_cast<double>(in[3 * i + 2]) };
    double w[3];
    if (normal)
    {
      TransformNormal(J + 9 * i, v, w);
    }
    else
    {
      TransformVector(J + 9 * i, v, w);
    }
    out[3 * i] = static_cast<T>(w[0]);
    out[3 * i + 1] = static_cast<T>(w[1]);
    out[3 * i + 2] = static_cast<T>(w[2]);
  }
}

// Transforms tuples first .. first + n - 1 of each array with their Jacobians `J`.
void TransformBlock(
  const std::vector<GeometricArray>& arrays, vtkIdType first, vtkIdType n, const double* J)
{
  for (const auto& a : arrays)
  {
    auto* inF = vtkArrayDownCast<vtkFloatArray>(a.In);
    auto* outF = vtkArrayDownCast<vtkFloatArray>(a.Out);
    auto* inD = vtkArrayDownCast<vtkDoubleArray>(a.In);
    auto* outD = vtkArrayDownCast<vtkDoubleArray>(a.Out);
    if (inF && outF)
    {
      TransformTuples(inF->GetPointer(3 * first), outF->GetPointer(3 * first), n, J, a.IsNormal);
    }
    else if (inD && outD)
    {
      TransformTuples(inD->GetPointer(3 * first), outD->GetPointer(3 * first), n, J, a.IsNormal);
    }
    else
    {
      for (vtkIdType i = 0; i < n; ++i)
      {
        double v[3];
        double w[3];
        a.In->GetTuple(first + i, v);
        if (a.IsNormal)
        {
          TransformNormal(J + 9 * i, v, w);
        }
        else
        {
          TransformVector(J + 9 * i, v, w);
        }
        a.Out->SetTuple(first + i, w);
      }
    }
  }
}

// Writes n 3-vectors (or scalars) of doubles into a float or double array at `first`.
void WriteTuples(vtkDataArray* array, vtkIdType first, vtkIdType n, const double* values)
{
  const int c = array->GetNumberOfComponents();
  if (auto* f = vtkArrayDownCast<vtkFloatArray>(array))
  {
    float* out = f->GetPointer(c * first);
    for (vtkIdType i = 0; i < c * n; ++i)
    {
      out[i] = static_cast<float>(values[i]);
    }
  }
  else
  {
    std::copy(
      values, values + c * n, vtkArrayDownCast<vtkDoubleArray>(array)->GetPointer(c * first));
  }
}

// Converts a range of points, in blocks, from the input's array type to doubles, hands
// each block to `process` (which maps it), and writes the mapped block to the output's
// array type. Flags non-finite input coordinates on the way.
template <typename Process>
struct MapPointsWorker
{
  Process& Run;
  vtkIdType Begin;
  vtkIdType End;
  std::atomic<bool> NonFinite{ false };       // an input point is not finite
  std::atomic<bool> NonFiniteOutput{ false }; // a mapped point is not finite

  MapPointsWorker(Process& run, vtkIdType begin, vtkIdType end)
    : Run(run)
    , Begin(begin)
    , End(end)
  {
  }

  template <typename InArray, typename OutArray>
  void operator()(InArray* inArray, OutArray* outArray)
  {
    vtkSMPTools::For(this->Begin, this->End, 4 * BlockSize,
      [&](vtkIdType b, vtkIdType e)
      {
        const auto in = vtk::DataArrayTupleRange<3>(inArray, b, e);
        auto out = vtk::DataArrayTupleRange<3>(outArray, b, e);
        double bufIn[3 * BlockSize];
        double bufOut[3 * BlockSize];
        bool finite = true;
        bool finiteOut = true;
        for (vtkIdType s = b; s < e; s += BlockSize)
        {
          const vtkIdType n = std::min(BlockSize, e - s);
          for (vtkIdType i = 0; i < n; ++i)
          {
            const auto p = in[s - b + i];
            bufIn[3 * i] = static_cast<double>(p[0]);
            bufIn[3 * i + 1] = static_cast<double>(p[1]);
            bufIn[3 * i + 2] = static_cast<double>(p[2]);
            finite &= std::isfinite(bufIn[3 * i]) && std::isfinite(bufIn[3 * i + 1]) &&
              std::isfinite(bufIn[3 * i + 2]);
          }
          this->Run(s, n, bufIn, bufOut);
          using OutValue = vtk::GetAPIType<OutArray>;
          for (vtkIdType i = 0; i < n; ++i)
          {
            auto q = out[s - b + i];
            q[0] = static_cast<OutValue>(bufOut[3 * i]);
            q[1] = static_cast<OutValue>(bufOut[3 * i + 1]);
            q[2] = static_cast<OutValue>(bufOut[3 * i + 2]);
            finiteOut &= std::isfinite(static_cast<double>(q[0])) &&
              std::isfinite(static_cast<double>(q[1])) && std::isfinite(static_cast<double>(q[2]));
          }
        }
        if (!finite)
        {
          this->NonFinite = true;
        }
        if (!finiteOut)
        {
          this->NonFiniteOutput = true;
        }
      });
  }
};

// The identity: the input's points, with the displacement 0 and det J 1 where asked for.
void PassPointsUnchanged(
  vtkPoints* points, vtkDataArray* displacement, vtkDataArray* determinant, vtkPointSet* output)
{
  output->SetPoints(points);
  if (displacement)
  {
    displacement->Fill(0.0);
    output->GetPointData()->AddArray(displacement);
  }
  if (determinant)
  {
    determinant->Fill(1.0);
    output->GetPointData()->AddArray(determinant);
  }
}

} // namespace

//------------------------------------------------------------------------------
std::vector<GeometricArray> vtkDeformationFilter::CollectGeometricArrays(
  vtkDataSetAttributes* attributes, vtkIdType expectedTuples)
{
  std::vector<GeometricArray> arrays;
  auto add = [&](vtkDataArray* array, bool isNormal)
  {
    if (!array)
    {
      return;
    }
    for (const auto& a : arrays)
    {
      if (a.In == array)
      {
        return;
      }
    }
    if (array->GetNumberOfComponents() != 3)
    {
      vtkWarningMacro(<< "Array '" << (array->GetName() ? array->GetName() : "") << "' has "
                      << array->GetNumberOfComponents()
                      << " components, not 3; it is passed through untransformed.");
      return;
    }
    if (array->GetNumberOfTuples() != expectedTuples)
    {
      vtkWarningMacro(<< "Array '" << (array->GetName() ? array->GetName() : "") << "' has "
                      << array->GetNumberOfTuples() << " tuples for " << expectedTuples
                      << " points or cells; it is passed through untransformed.");
      return;
    }
    GeometricArray a;
    a.In = array;
    a.Out = vtkSmartPointer<vtkDataArray>::Take(array->NewInstance());
    a.Out->SetName(array->GetName());
    a.Out->SetNumberOfComponents(3);
    a.Out->SetNumberOfTuples(array->GetNumberOfTuples());
    a.IsNormal = isNormal;
    a.Attribute = array == attributes->GetNormals() ? vtkDataSetAttributes::NORMALS
      : array == attributes->GetVectors()           ? vtkDataSetAttributes::VECTORS
                                                    : -1;
    arrays.push_back(a);
  };
  if (this->TransformNormals)
  {
    add(attributes->GetNormals(), true);
  }
  if (this->TransformVectors)
  {
    add(attributes->GetVectors(), false);
  }
  for (const auto& name : this->GeometricNormalArrays)
  {
    add(attributes->GetArray(name.c_str()), true);
  }
  for (const auto& name : this->GeometricVectorArrays)
  {
    add(attributes->GetArray(name.c_str()), false);
  }
  return arrays;
}

//------------------------------------------------------------------------------
bool vtkDeformationFilter::PointJacobiansNeeded(vtkPointSet* input) const
{
  if (this->ComputeJacobianDeterminant)
  {
    return true;
  }
  vtkPointData* attributes = input->GetPointData();
  const vtkIdType n = input->GetNumberOfPoints();
  // The arrays CollectGeometricArrays would carry.
  auto carried = [&](vtkDataArray* a)
  { return a && a->GetNumberOfComponents() == 3 && a->GetNumberOfTuples() == n; };
  if ((this->TransformNormals && carried(attributes->GetNormals())) ||
    (this->TransformVectors && carried(attributes->GetVectors())))
  {
    return true;
  }
  for (const auto* names : { &this->GeometricNormalArrays, &this->GeometricVectorArrays })
  {
    for (const auto& name : *names)
    {
      if (carried(attributes->GetArray(name.c_str())))
      {
        return true;
      }
    }
  }
  return false;
}

//------------------------------------------------------------------------------
void vtkDeformationFilter::InstallGeometricArrays(
  const std::vector<GeometricArray>& arrays, vtkDataSetAttributes* output)
{
  for (const auto& a : arrays)
  {
    if (a.Attribute >= 0)
    {
      output->SetAttribute(a.Out, a.Attribute);
    }
    else
    {
      output->AddArray(a.Out);
    }
  }
}

//------------------------------------------------------------------------------
void vtkDeformationFilter::JacobiansOfPositions(
  vtkIdType n, const double* positions, double* jacobians, double step) const
{
  double mapped[3 * BlockSize];
  for (vtkIdType s = 0; s < n; s += BlockSize)
  {
    const vtkIdType m = std::min(BlockSize, n - s);
    if (this->HasAnalyticJacobian())
    {
      this->EvaluatePositions(m, positions + 3 * s, mapped, jacobians + 9 * s);
      continue;
    }
    // Central differences: J(r, c) = (f(x + h e_c) - f(x - h e_c))_r / 2h.
    double probe[18 * BlockSize];
    double probed[18 * BlockSize];
    for (vtkIdType i = 0; i < m; ++i)
    {
      for (int c = 0; c < 3; ++c)
      {
        for (int sign = 0; sign < 2; ++sign)
        {
          double* q = probe + 3 * (6 * i + 2 * c + sign);
          std::copy(positions + 3 * (s + i), positions + 3 * (s + i) + 3, q);
          q[c] += sign ? -step : step;
        }
      }
    }
    this->EvaluatePositions(6 * m, probe, probed, nullptr);
    for (vtkIdType i = 0; i < m; ++i)
    {
      double* J = jacobians + 9 * (s + i);
      for (int c = 0; c < 3; ++c)
      {
        const double* plus = probed + 3 * (6 * i + 2 * c);
        const double* minus = plus + 3;
        for (int r = 0; r < 3; ++r)
        {
          J[3 * r + c] = (plus[r] - minus[r]) / (2 * step);
        }
      }
    }
  }
}

//------------------------------------------------------------------------------
bool vtkDeformationFilter::MapPoints(vtkPointSet* input, vtkPointSet* output, bool identity)
{
  vtkPoints* inPoints = input->GetPoints();
  const vtkIdType n = input->GetNumberOfPoints();
  this->NumberOfInvertedPoints = 0;
  if (!inPoints || n == 0)
  {
    return true;
  }

  // What each block produces besides its points.
  const std::vector<GeometricArray> arrays = identity
    ? std::vector<GeometricArray>()
    : this->CollectGeometricArrays(input->GetPointData(), n);
  const int type = inPoints->GetDataType();
  const int outType = type == VTK_FLOAT || type == VTK_DOUBLE ? type : VTK_DOUBLE;
  auto newArray = [&](const char* name, int components)
  {
    auto a = vtkSmartPointer<vtkDataArray>::Take(vtkDataArray::CreateDataArray(outType));
    a->SetName(name);
    a->SetNumberOfComponents(components);
    a->SetNumberOfTuples(n);
    return a;
  };
  vtkSmartPointer<vtkDataArray> displacement =
    this->ComputeDisplacement ? newArray("Displacement", 3) : nullptr;
  vtkSmartPointer<vtkDataArray> determinant =
    this->ComputeJacobianDeterminant ? newArray("JacobianDeterminant", 1) : nullptr;

  if (identity)
  {
    PassPointsUnchanged(inPoints, displacement, determinant, output);
    return true;
  }

  vtkNew<vtkPoints> outPoints;
  outPoints->SetDataType(outType);
  outPoints->SetNumberOfPoints(n);

  const bool needJacobian = determinant || !arrays.empty();
  const bool analytic = this->HasBoundPointJacobian();
  const double step = this->FiniteDifferenceStep * this->FiniteDifferenceLength;
  std::atomic<vtkIdType> inverted{ 0 };
  auto process = [&](vtkIdType first, vtkIdType m, const double* in, double* out)
  {
    double J[9 * BlockSize];
    this->EvaluateBoundPoints(first, m, in, out, needJacobian && analytic ? J : nullptr);
    if (displacement)
    {
      double d[3 * BlockSize];
      for (vtkIdType i = 0; i < 3 * m; ++i)
      {
        d[i] = out[i] - in[i];
      }
      WriteTuples(displacement, first, m, d);
    }
    if (!needJacobian)
    {
      return;
    }
    if (!analytic)
    {
      this->JacobiansOfPositions(m, in, J, step);
    }
    TransformBlock(arrays, first, m, J);
    double det[BlockSize];
    vtkIdType folded = 0;
    for (vtkIdType i = 0; i < m; ++i)
    {
      det[i] = Det3(J + 9 * i);
      folded += det[i] <= 0 ? 1 : 0;
    }
    if (folded)
    {
      inverted += folded;
    }
    if (determinant)
    {
      WriteTuples(determinant, first, m, det);
    }
  };

  const vtkIdType chunk =
    std::max<vtkIdType>(64 * BlockSize, (n + ProgressChunks - 1) / ProgressChunks);
  bool nonFinite = false;
  bool nonFiniteOutput = false;
  for (vtkIdType begin = 0; begin < n && !nonFinite && !nonFiniteOutput; begin += chunk)
  {
    const vtkIdType end = std::min(n, begin + chunk);
    MapPointsWorker<decltype(process)> worker(process, begin, end);
    using Dispatcher =
      vtkArrayDispatch::Dispatch2ByValueType<vtkArrayDispatch::AllTypes, vtkArrayDispatch::Reals>;
    if (!Dispatcher::Execute(inPoints->GetData(), outPoints->GetData(), worker))
    {
      worker(inPoints->GetData(), outPoints->GetData());
    }
    nonFinite = worker.NonFinite;
    nonFiniteOutput = worker.NonFiniteOutput;
    this->UpdateProgress(this->ProgressBase +
      this->ProgressSpan *
        (this->ProgressOffset + (1.0 - this->ProgressOffset) * static_cast<double>(end) / n));
    if (this->CheckAbort())
    {
      output->Initialize();
      return false;
    }
  }
  if (nonFinite)
  {
    this->Fail(output,
      "The input has non-finite (NaN or infinite) point coordinates; remove "
      "or fix those points before deforming.");
    return false;
  }
  if (nonFiniteOutput)
  {
    // A safety net: no method should get here, but a non-finite result is never passed on.
    this->Fail(output,
      "The deformation came out non-finite (NaN or infinite) at some "
      "points: the input's coordinates or the control's values are too "
      "large for this method (or for the output's float points, beyond "
      "3.4e38); rescale the data and the control.");
    return false;
  }

  output->SetPoints(outPoints);
  this->InstallGeometricArrays(arrays, output->GetPointData());
  if (displacement)
  {
    output->GetPointData()->AddArray(displacement);
  }
  if (determinant)
  {
    output->GetPointData()->AddArray(determinant);
  }
  if (needJacobian)
  {
    this->NumberOfInvertedPoints = inverted;
    if (this->NumberOfInvertedPoints > 0)
    {
      vtkWarningMacro(<< this->NumberOfInvertedPoints << " of " << n
                      << " points are inverted (det J <= 0): the deformation folds space "
                         "there, and cells around them are turned inside out.");
    }
  }
  return true;
}

//------------------------------------------------------------------------------
void vtkDeformationFilter::MapCellArrays(vtkPointSet* input, vtkPointSet* output)
{
  const std::vector<GeometricArray> arrays =
    this->CollectGeometricArrays(input->GetCellData(), input->GetNumberOfCells());
  const vtkIdType nc = input->GetNumberOfCells();
  if (arrays.empty() || nc == 0)
  {
    return;
  }
  // J at each cell's centre (the mean of its points).
  std::vector<double> centres(3 * nc, 0.0);
  vtkNew<vtkIdList> ids;
  for (vtkIdType c = 0; c < nc; ++c)
  {
    input->GetCellPoints(c, ids);
    const vtkIdType m = ids->GetNumberOfIds();
    for (vtkIdType k = 0; k < m; ++k)
    {
      double x[3];
      input->GetPoint(ids->GetId(k), x);
      for (int d = 0; d < 3; ++d)
      {
        centres[3 * c + d] += x[d] / m;
      }
    }
  }
  const double step = this->FiniteDifferenceStep * this->FiniteDifferenceLength;
  vtkSMPTools::For(0, nc, BlockSize,
    [&](vtkIdType b, vtkIdType e)
    {
      double J[9 * BlockSize];
      for (vtkIdType s = b; s < e; s += BlockSize)
      {
        const vtkIdType m = std::min(BlockSize, e - s);
        this->JacobiansOfPositions(m, centres.data() + 3 * s, J, step);
        TransformBlock(arrays, s, m, J);
      }
    });
  this->InstallGeometricArrays(arrays, output->GetCellData());
}
