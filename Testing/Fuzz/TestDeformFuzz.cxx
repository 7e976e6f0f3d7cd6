// The fuzz layer: every filter against generated hostile inputs, each case in a process of
// its own (DeformFuzz.h). A case passes when it ends in a valid result or in an error with
// a message and an empty output: no crash, no hang, no non-finite output reported as a
// success, no lost points, no modified input. Cases whose input is well formed but at an
// extreme scale must give the unit-scale result scaled, or refuse.
//
// The corpus is generated from a fixed seed (DEFORM_FUZZ_SEED overrides it), not stored.
#include "DeformFuzz.h"

#include "vtkCageBuilder.h"
#include "vtkCageDeformation.h"
#include "vtkCallbackCommand.h"
#include "vtkCellArray.h"
#include "vtkCellData.h"
#include "vtkDeformationFilter.h"
#include "vtkDoubleArray.h"
#include "vtkGlobalDeformation.h"
#include "vtkImageData.h"
#include "vtkIntArray.h"
#include "vtkLatticeBuilder.h"
#include "vtkLatticeDeformation.h"
#include "vtkLatticeDirectManipulation.h"
#include "vtkMultiBlockDataSet.h"
#include "vtkNew.h"
#include "vtkPointData.h"
#include "vtkPoints.h"
#include "vtkPolyData.h"
#include "vtkRBFDeformation.h"
#include "vtkSkeletonPose.h"
#include "vtkSkinningDeformation.h"
#include "vtkSkinningWeights.h"
#include "vtkSphereSource.h"
#include "vtkStructuredGrid.h"
#include "vtkTable.h"
#include "vtkTransform.h"
#include "vtkTransformFilter.h"
#include "vtkWireDeformation.h"

#include <csignal>
#include <unistd.h>

#include <gtest/gtest.h>

#include <cmath>
#include <cstdlib>
#include <limits>
#include <random>

using deformfuzz::Case;
using deformfuzz::Expect;
using FuzzRun = deformfuzz::Run;
using Object = vtkSmartPointer<vtkDataObject>;

namespace
{
const double NaN = std::numeric_limits<double>::quiet_NaN();
const double Inf = std::numeric_limits<double>::infinity();

unsigned Seed()
{
  const char* text = std::getenv("DEFORM_FUZZ_SEED");
  return text ? static_cast<unsigned>(std::strtoul(text, nullptr, 10)) : 20261218u;
}

// Seconds a case may take: generous, so that only real hangs fail (sanitizer builds are
// several times slower).
double Limit()
{
#if defined(__SANITIZE_ADDRESS__)
  return 300.0; // the slowest Cage Builder case takes about 110 s under ASan
#else
  return 60.0; // the slowest takes about 11 s alone, twice that beside other tests
#endif
}

void Check(const std::vector<Case>& cases)
{
  std::printf("%zu cases, seed %u\n", cases.size(), Seed());
  const std::vector<std::string> failures = deformfuzz::RunCases(cases, Limit());
  for (const std::string& f : failures)
  {
    ADD_FAILURE() << f;
  }
  EXPECT_FALSE(cases.empty());
}

// ---------------------------------------------------------------------------------------
// Well-formed inputs and controls at scale s (all coordinates times s).

vtkSmartPointer<vtkPolyData> Sphere(double s = 1.0)
{
  vtkNew<vtkSphereSource> source;
  source->SetRadius(0.5);
  source->SetThetaResolution(12);
  source->SetPhiResolution(8);
  source->SetOutputPointsPrecision(vtkAlgorithm::DOUBLE_PRECISION);
  source->Update();
  auto out = vtkSmartPointer<vtkPolyData>::New();
  out->DeepCopy(source->GetOutput());
  const vtkIdType n = out->GetNumberOfPoints();
  vtkNew<vtkDoubleArray> w;
  w->SetName("W"); // two bones along z, blended across z = 0
  w->SetNumberOfComponents(2);
  w->SetComponentName(0, "bone 0");
  w->SetComponentName(1, "bone 1");
  vtkNew<vtkDoubleArray> blend;
  blend->SetName("Blend");
  vtkNew<vtkIntArray> marks;
  marks->SetName("Marks");
  vtkNew<vtkDoubleArray> twist;
  twist->SetName("Twist");
  vtkNew<vtkDoubleArray> noise;
  noise->SetName("Unread");
  vtkNew<vtkDoubleArray> disp;
  disp->SetName("Disp"); // a solver's boundary displacements
  disp->SetNumberOfComponents(3);
  for (vtkIdType i = 0; i < n; ++i)
  {
    double x[3];
    out->GetPoint(i, x);
    const double w1 = 1.0 / (1.0 + std::exp(-x[2] / 0.1));
    w->InsertNextTuple2(1 - w1, w1);
    blend->InsertNextValue(0.5);
    marks->InsertNextValue(x[2] > 0.3 ? 2 : (x[2] < -0.3 ? 1 : 0));
    twist->InsertNextValue(10.0 * x[0]);
    noise->InsertNextValue(i % 7 == 0 ? NaN : 1.0);
    disp->InsertNextTuple3(0.1 * s * x[1], -0.1 * s * x[0], 0.05 * s);
    out->GetPoints()->SetPoint(i, s * x[0], s * x[1], s * x[2]);
  }
  for (vtkDataArray* a : std::vector<vtkDataArray*>{ w, blend, marks, twist, noise, disp })
  {
    out->GetPointData()->AddArray(a);
  }
  return out;
}

vtkSmartPointer<vtkPolyData> PolyData(const std::vector<std::array<double, 3>>& points,
  const std::vector<std::vector<vtkIdType>>& cells, int kind)
{
  auto out = vtkSmartPointer<vtkPolyData>::New();
  vtkNew<vtkPoints> p;
  p->SetDataTypeToDouble();
  for (const auto& x : points)
  {
    p->InsertNextPoint(x.data());
  }
  out->SetPoints(p);
  vtkNew<vtkCellArray> c;
  for (const auto& cell : cells)
  {
    c->InsertNextCell(static_cast<vtkIdType>(cell.size()), cell.data());
  }
  if (kind == 0)
  {
    out->SetVerts(c);
  }
  else if (kind == 1)
  {
    out->SetLines(c);
  }
  else
  {
    out->SetPolys(c);
  }
  return out;
}

// The cube [-1, 1]^3 in 12 outward triangles; t moves vertex 6 (the +++ corner) out.
vtkSmartPointer<vtkPolyData> Cage(double s = 1.0, double t = 0.0)
{
  std::vector<std::array<double, 3>> v;
  for (int k = 0; k < 8; ++k)
  {
    v.push_back({ (k & 1 ? 1.0 : -1.0) * s, (k & 2 ? 1.0 : -1.0) * s, (k & 4 ? 1.0 : -1.0) * s });
  }
  for (double& c : v[7])
  {
    c += 0.3 * t * s;
  }
  const std::vector<std::vector<vtkIdType>> f = { { 0, 2, 3 }, { 0, 3, 1 }, { 4, 5, 7 },
    { 4, 7, 6 }, { 0, 1, 5 }, { 0, 5, 4 }, { 2, 6, 7 }, { 2, 7, 3 }, { 0, 4, 6 }, { 0, 6, 2 },
    { 1, 3, 7 }, { 1, 7, 5 } };
  return PolyData(v, f, 2);
}

// A 3 x 3 x 3 lattice on [-0.6, 0.6]^3 (times s), its frame from its corners; t moves
// the centre control point.
vtkSmartPointer<vtkStructuredGrid> Lattice(double s = 1.0, double t = 0.0)
{
  auto out = vtkSmartPointer<vtkStructuredGrid>::New();
  out->SetDimensions(3, 3, 3);
  vtkNew<vtkPoints> p;
  p->SetDataTypeToDouble();
  for (int k = 0; k < 3; ++k)
  {
    for (int j = 0; j < 3; ++j)
    {
      for (int i = 0; i < 3; ++i)
      {
        p->InsertNextPoint((-0.6 + 0.6 * i) * s, (-0.6 + 0.6 * j) * s, (-0.6 + 0.6 * k) * s);
      }
    }
  }
  out->SetPoints(p);
  if (t != 0.0)
  {
    double x[3];
    out->GetPoint(13, x); // the centre
    out->GetPoints()->SetPoint(13, x[0] + 0.2 * t * s, x[1], x[2] + 0.1 * t * s);
  }
  return out;
}

vtkSmartPointer<vtkPolyData> Wire(double s = 1.0, double t = 0.0)
{
  std::vector<std::array<double, 3>> v;
  std::vector<vtkIdType> line;
  for (int i = 0; i <= 8; ++i)
  {
    const double x = -1.0 + 0.25 * i;
    v.push_back({ x * s, (0.05 + 0.2 * t * (1 - x * x)) * s, 0.1 * s });
    line.push_back(i);
  }
  return PolyData(v, { line }, 1);
}

vtkSmartPointer<vtkPolyData> Centres(double s = 1.0, double t = 0.0)
{
  std::vector<std::array<double, 3>> v;
  for (int k = 0; k < 8; ++k)
  {
    v.push_back({ (k & 1 ? 0.7 : -0.7) * s, (k & 2 ? 0.7 : -0.7) * s, (k & 4 ? 0.7 : -0.7) * s });
  }
  v.push_back({ 0.1 * t * s, 0.0, (0.45 + 0.15 * t) * s });
  return PolyData(v, {}, 0);
}

// Bones 0 and 1 along z through the sphere; t bends bone 1 about x at the middle joint.
vtkSmartPointer<vtkPolyData> Skeleton(double s = 1.0, double t = 0.0)
{
  const double a = t * 0.5;
  return PolyData(
    { { 0, 0, -0.4 * s }, { 0, 0, 0 }, { 0, -0.4 * s * std::sin(a), 0.4 * s * std::cos(a) } },
    { { 0, 1 }, { 1, 2 } }, 1);
}

vtkSmartPointer<vtkPolyData> PointHandles(double s = 1.0, int count = 3)
{
  std::vector<std::array<double, 3>> v;
  std::vector<std::vector<vtkIdType>> cells;
  for (int k = 0; k < count; ++k)
  {
    const double a = 2.0 * M_PI * k / count;
    v.push_back({ 0.25 * s * std::cos(a), 0.25 * s * std::sin(a), 0.1 * s * std::sin(3.0 * a) });
    cells.push_back({ k });
  }
  return PolyData(v, cells, 0);
}

// ---------------------------------------------------------------------------------------
// Hostile variants of a point set.

template <class T>
vtkSmartPointer<T> Copy(T* object)
{
  auto out = vtkSmartPointer<T>::New();
  out->DeepCopy(object);
  return out;
}

Object WithPoint(vtkDataObject* set, vtkIdType i, const std::array<double, 3>& x)
{
  auto out = vtk::TakeSmartPointer(set->NewInstance());
  out->DeepCopy(set);
  auto* points = vtkPointSet::SafeDownCast(out)->GetPoints();
  if (i < points->GetNumberOfPoints())
  {
    points->SetPoint(i, x.data());
  }
  return out;
}

Object Scaled(vtkDataObject* set, double s)
{
  auto out = vtk::TakeSmartPointer(set->NewInstance());
  out->DeepCopy(set);
  auto* points = vtkPointSet::SafeDownCast(out)->GetPoints();
  for (vtkIdType i = 0; points && i < points->GetNumberOfPoints(); ++i)
  {
    double x[3];
    points->GetPoint(i, x);
    points->SetPoint(i, s * x[0], s * x[1], s * x[2]);
  }
  return out;
}

Object AllAt(vtkDataObject* set, double x, double y, double z)
{
  auto out = vtk::TakeSmartPointer(set->NewInstance());
  out->DeepCopy(set);
  auto* points = vtkPointSet::SafeDownCast(out)->GetPoints();
  for (vtkIdType i = 0; points && i < points->GetNumberOfPoints(); ++i)
  {
    points->SetPoint(i, x, y, z);
  }
  return out;
}

Object Flat(vtkDataObject* set)
{
  auto out = vtk::TakeSmartPointer(set->NewInstance());
  out->DeepCopy(set);
  auto* points = vtkPointSet::SafeDownCast(out)->GetPoints();
  for (vtkIdType i = 0; points && i < points->GetNumberOfPoints(); ++i)
  {
    double x[3];
    points->GetPoint(i, x);
    points->SetPoint(i, x[0], x[1], 0.0);
  }
  return out;
}

Object Empty(vtkDataObject* like)
{
  auto out = vtk::TakeSmartPointer(like->NewInstance());
  if (auto* grid = vtkStructuredGrid::SafeDownCast(out))
  {
    vtkNew<vtkPoints> none;
    grid->SetPoints(none);
  }
  return out;
}

vtkSmartPointer<vtkPolyData> OnePoint(double s = 1.0)
{
  return PolyData({ { 0.1 * s, 0.0, 0.0 } }, { { 0 } }, 0);
}

vtkSmartPointer<vtkPolyData> Cloud(vtkPolyData* mesh)
{
  auto out = vtkSmartPointer<vtkPolyData>::New();
  out->SetPoints(mesh->GetPoints());
  out->GetPointData()->ShallowCopy(mesh->GetPointData());
  return out;
}

vtkSmartPointer<vtkPolyData> DroppedLastPoint(vtkPolyData* set)
{
  auto out = vtkSmartPointer<vtkPolyData>::New();
  vtkNew<vtkPoints> p;
  p->SetDataTypeToDouble();
  for (vtkIdType i = 0; i + 1 < set->GetNumberOfPoints(); ++i)
  {
    p->InsertNextPoint(set->GetPoint(i));
  }
  out->SetPoints(p);
  return out;
}

Object WithArrayValue(
  vtkDataObject* set, const std::string& name, vtkIdType i, double value, bool cells = false)
{
  auto out = vtk::TakeSmartPointer(set->NewInstance());
  out->DeepCopy(set);
  auto* data = cells ? vtkPointSet::SafeDownCast(out)->GetCellData()->GetArray(name.c_str())
                     : vtkPointSet::SafeDownCast(out)->GetPointData()->GetArray(name.c_str());
  if (data && i < data->GetNumberOfTuples())
  {
    for (int c = 0; c < data->GetNumberOfComponents(); ++c)
    {
      data->SetComponent(i, c, value);
    }
  }
  return out;
}

vtkSmartPointer<vtkMultiBlockDataSet> Blocks(vtkPolyData* mesh)
{
  auto out = vtkSmartPointer<vtkMultiBlockDataSet>::New();
  out->SetNumberOfBlocks(4);
  out->SetBlock(0, Copy(mesh));
  out->SetBlock(1, vtkSmartPointer<vtkPolyData>::New()); // empty
  out->SetBlock(2, nullptr);                             // missing
  out->SetBlock(3, Scaled(mesh, 0.5));
  return out;
}

vtkSmartPointer<vtkImageData> Image(double s = 1.0)
{
  auto out = vtkSmartPointer<vtkImageData>::New();
  out->SetDimensions(4, 4, 4);
  out->SetOrigin(-0.3 * s, -0.3 * s, -0.3 * s);
  out->SetSpacing(0.2 * s, 0.2 * s, 0.2 * s);
  return out;
}

// ---------------------------------------------------------------------------------------
// Deformation filters (vtkDeformationFilter): one description each, generic cases.

struct Deformer
{
  std::string Name;
  // The filter, its parameters for scale s (absolute lengths times s).
  std::function<vtkSmartPointer<vtkAlgorithm>(double s)> New;
  // The rest (t = 0) and deformed (t = 1) control at scale s; empty: no control ports.
  std::function<Object(double s, double t)> Control;
  // The input at scale s.
  std::function<vtkSmartPointer<vtkPolyData>(double s)> Input = [](double s) { return Sphere(s); };
  // Properties that take a number: name and setter.
  std::vector<std::pair<std::string, std::function<void(vtkAlgorithm*, double)>>> Numbers;
  // Input point arrays the filter reads, and how to make it read a missing one.
  std::vector<std::string> ReadArrays;
  std::function<void(vtkAlgorithm*)> ReadMissingArray;
  bool ScaleInvariant = true;
};

FuzzRun Deform(const Deformer& d, double s, Object input, Object rest, Object deformed, Expect e)
{
  FuzzRun run;
  run.Filter = d.New(s);
  run.Expectation = e;
  run.Filter->SetInputDataObject(0, input);
  run.Inputs.push_back(input);
  if (d.Control)
  {
    run.Filter->SetInputDataObject(1, rest);
    run.Filter->SetInputDataObject(2, deformed);
    for (const Object& o : { rest, deformed })
    {
      if (o)
      {
        run.Inputs.push_back(o);
      }
    }
  }
  return run;
}

FuzzRun Valid(const Deformer& d, double s, Expect e = Expect::ErrorOrValid)
{
  return Deform(d, s, d.Input(s), d.Control ? d.Control(s, 0) : nullptr,
    d.Control ? d.Control(s, 1) : nullptr, e);
}

std::string SameUpToScale(vtkDataObject* output, vtkDataObject* reference, double s)
{
  auto* out = vtkPointSet::SafeDownCast(output);
  auto* ref = vtkPointSet::SafeDownCast(reference);
  if (!out || !ref || out->GetNumberOfPoints() != ref->GetNumberOfPoints() ||
    ref->GetNumberOfPoints() == 0)
  {
    return "the unit-scale reference and the scaled output do not match in size";
  }
  double worst = 0;
  for (vtkIdType i = 0; i < ref->GetNumberOfPoints(); ++i)
  {
    double a[3], b[3];
    out->GetPoint(i, a);
    ref->GetPoint(i, b);
    for (int k = 0; k < 3; ++k)
    {
      worst = std::max(worst, std::abs(a[k] / s - b[k]));
    }
  }
  if (!(worst <= 1e-6))
  {
    return "at scale " + std::to_string(s) + " the output is not the unit result scaled (off by " +
      std::to_string(worst) + " of the unit size)";
  }
  return "";
}

std::vector<Case> DeformerCases(const Deformer& d)
{
  std::vector<Case> cases;
  std::mt19937 random(Seed() ^ static_cast<unsigned>(std::hash<std::string>()(d.Name)));
  auto add = [&](const std::string& name, std::function<FuzzRun()> make) {
    cases.push_back({ d.Name + ": " + name, std::move(make) });
  };
  auto rest = [d](double s = 1.0) { return d.Control ? d.Control(s, 0) : Object(); };
  auto moved = [d](double s = 1.0) { return d.Control ? d.Control(s, 1) : Object(); };
  // The parent makes no VTK data (a forked child must not inherit a thread pool): the
  // sphere's 74 points (12 x 8 resolution) are known.
  const vtkIdType n = 74;
  const vtkIdType bad = std::uniform_int_distribution<vtkIdType>(0, n - 1)(random);

  add("valid", [=]() { return Valid(d, 1.0, Expect::Success); });
  // The input.
  add("empty input",
    [=]()
    {
      return Deform(
        d, 1, vtkSmartPointer<vtkPolyData>::New(), rest(), moved(), Expect::ErrorOrValid);
    });
  add("one-point input",
    [=]() { return Deform(d, 1, OnePoint(), rest(), moved(), Expect::ErrorOrValid); });
  add("point cloud input",
    [=]() { return Deform(d, 1, Cloud(Sphere()), rest(), moved(), Expect::Success); });
  for (double v : { NaN, Inf, -Inf })
  {
    add("input point " + std::to_string(bad) + " = " + std::to_string(v),
      [=]()
      {
        return Deform(
          d, 1, WithPoint(Sphere(), bad, { 0.1, v, 0.0 }), rest(), moved(), Expect::Error);
      });
  }
  add("input spread to +-1e308",
    [=]()
    {
      auto in = Sphere();
      in->GetPoints()->SetPoint(0, 1e308, 1e308, 1e308);
      in->GetPoints()->SetPoint(1, -1e308, -1e308, -1e308);
      return Deform(d, 1, in, rest(), moved(), Expect::ErrorOrValid);
    });
  add("NaN in an array the filter does not read", [=]() { return Valid(d, 1.0, Expect::Success); });
  add("multiblock with empty and missing blocks",
    [=]() { return Deform(d, 1, Blocks(Sphere()), rest(), moved(), Expect::Success); });
  add("image data input",
    [=]() { return Deform(d, 1, Image(), rest(), moved(), Expect::ErrorOrValid); });
  add("table input",
    [=]()
    {
      FuzzRun r = Deform(d, 1, vtkSmartPointer<vtkTable>::New(), rest(), moved(), Expect::Error);
      r.KeepsPoints = false;
      return r;
    });
  // Scales: the unit result scaled, or an error.
  for (double s : { 1e-200, 1e-100, 1e-12, 1e-6, 1e6, 1e12, 1e100, 1e200 })
  {
    std::ostringstream label;
    label << "everything scaled by " << s;
    add(label.str(),
      [=]()
      {
        FuzzRun r = Valid(d, s);
        if (d.ScaleInvariant)
        {
          r.Check = [d, s](vtkDataObject* out)
          {
            FuzzRun unit = Valid(d, 1.0);
            unit.Filter->Update();
            return SameUpToScale(out, unit.Filter->GetOutputDataObject(0), s);
          };
        }
        return r;
      });
  }
  // The control objects.
  if (d.Control)
  {
    // Every control has at least 8 points (cube cage, lattice, wire, centres) but the
    // skeleton (3).
    const vtkIdType badControl = std::uniform_int_distribution<vtkIdType>(0, 2)(random);
    add("empty rest control",
      [=]() { return Deform(d, 1, Sphere(), Empty(rest()), moved(), Expect::Error); });
    add("empty deformed control",
      [=]() { return Deform(d, 1, Sphere(), rest(), Empty(rest()), Expect::Error); });
    for (double v : { NaN, Inf })
    {
      add("rest control point " + std::to_string(badControl) + " = " + std::to_string(v),
        [=]()
        {
          return Deform(
            d, 1, Sphere(), WithPoint(rest(), badControl, { v, 0, 0 }), moved(), Expect::Error);
        });
      add("deformed control point " + std::to_string(badControl) + " = " + std::to_string(v),
        [=]()
        {
          return Deform(d, 1, Sphere(), rest(),
            WithPoint(vtkPointSet::SafeDownCast(moved()), badControl, { 0, v, 0 }), Expect::Error);
        });
    }
    add("all rest control points coincide",
      [=]()
      { return Deform(d, 1, Sphere(), AllAt(rest(), 0.1, 0.2, 0.3), moved(), Expect::Error); });
    add("flat rest control",
      [=]() { return Deform(d, 1, Sphere(), Flat(rest()), moved(), Expect::ErrorOrValid); });
    add("rest control at 1e300",
      [=]()
      { return Deform(d, 1, Sphere(), Scaled(rest(), 1e300), moved(), Expect::ErrorOrValid); });
    add("table as the rest control",
      [=]()
      { return Deform(d, 1, Sphere(), vtkSmartPointer<vtkTable>::New(), moved(), Expect::Error); });
    if (auto* poly = vtkPolyData::SafeDownCast(rest()))
    {
      (void)poly;
      add("deformed control with a point less",
        [=]()
        {
          return Deform(d, 1, Sphere(), rest(),
            DroppedLastPoint(vtkPolyData::SafeDownCast(moved())), Expect::Error);
        });
    }
  }
  // Numeric properties (the base class's finite-difference step for every method).
  std::vector<std::pair<std::string, std::function<void(vtkAlgorithm*, double)>>> numbers =
    d.Numbers;
  numbers.push_back({ "FiniteDifferenceStep", [](vtkAlgorithm* f, double v) {
                       vtkDeformationFilter::SafeDownCast(f)->SetFiniteDifferenceStep(v);
                     } });
  for (const auto& property : numbers)
  {
    for (double v : { NaN, Inf, -Inf, 0.0, -1.0, 1e300, 1e-300 })
    {
      std::ostringstream label;
      label << property.first << " = " << v;
      const auto set = property.second;
      add(label.str(),
        [=]()
        {
          FuzzRun r = Valid(d, 1.0);
          set(r.Filter, v);
          return r;
        });
    }
  }
  // Arrays it reads.
  for (const std::string& name : d.ReadArrays)
  {
    for (double v : { NaN, Inf, -1e300 })
    {
      std::ostringstream label;
      label << "input array " << name << "[" << bad << "] = " << v;
      add(label.str(),
        [=]()
        {
          return Deform(
            d, 1, WithArrayValue(Sphere(), name, bad, v), rest(), moved(), Expect::ErrorOrValid);
        });
    }
  }
  if (d.ReadMissingArray)
  {
    add("a named array that does not exist",
      [=]()
      {
        FuzzRun r = Valid(d, 1.0, Expect::Error);
        d.ReadMissingArray(r.Filter);
        return r;
      });
  }
  return cases;
}

template <class F>
F* As(vtkAlgorithm* a)
{
  return F::SafeDownCast(a);
}

Deformer Barr()
{
  Deformer d;
  d.Name = "Twist Bend Taper";
  d.ScaleInvariant = false; // Rate is per unit length
  d.New = [](double s)
  {
    auto f = vtkSmartPointer<vtkGlobalDeformation>::New();
    f->SetModeToBend();
    f->SetRate(40.0 / s);
    return f;
  };
  d.Numbers = { { "Rate",
                  [](vtkAlgorithm* f, double v) { As<vtkGlobalDeformation>(f)->SetRate(v); } },
    { "Origin",
      [](vtkAlgorithm* f, double v) { As<vtkGlobalDeformation>(f)->SetOrigin(v, 0, 0); } },
    { "Axis", [](vtkAlgorithm* f, double v) { As<vtkGlobalDeformation>(f)->SetAxis(0, v, 1); } },
    { "BendDirection",
      [](vtkAlgorithm* f, double v) { As<vtkGlobalDeformation>(f)->SetBendDirection(v, 0, 0); } },
    { "Range",
      [](vtkAlgorithm* f, double v)
      {
        As<vtkGlobalDeformation>(f)->LimitRangeOn();
        As<vtkGlobalDeformation>(f)->SetRange(-v, v);
      } } };
  return d;
}

Deformer Cages(int coordinates, const std::string& name)
{
  Deformer d;
  d.Name = name;
  d.New = [coordinates](double)
  {
    auto f = vtkSmartPointer<vtkCageDeformation>::New();
    f->SetCoordinates(coordinates);
    f->SetHarmonicEdgeLength(0.2);
    return f;
  };
  d.Control = [](double s, double t) -> Object { return Cage(s, t); };
  d.Numbers = { { "MemoryBudget",
    [](vtkAlgorithm* f, double v) { As<vtkCageDeformation>(f)->SetMemoryBudget(v); } } };
  if (coordinates == vtkCageDeformation::HARMONIC)
  {
    d.Numbers.push_back({ "HarmonicEdgeLength",
      [](vtkAlgorithm* f, double v) { As<vtkCageDeformation>(f)->SetHarmonicEdgeLength(v); } });
  }
  return d;
}

Deformer Lattices()
{
  Deformer d;
  d.Name = "Lattice Deformation";
  d.New = [](double) { return vtkSmartPointer<vtkLatticeDeformation>::New(); };
  d.Control = [](double s, double t) -> Object { return Lattice(s, t); };
  d.Numbers = { { "Degree",
                  [](vtkAlgorithm* f, double v)
                  {
                    As<vtkLatticeDeformation>(f)->SetAllDegrees(
                      static_cast<int>(std::max(-1e9, std::min(1e9, std::isfinite(v) ? v : 0.0))));
                  } },
    { "Basis",
      [](vtkAlgorithm* f, double v)
      {
        As<vtkLatticeDeformation>(f)->SetAllBases(
          static_cast<int>(std::max(-1e9, std::min(1e9, std::isfinite(v) ? v : 0.0))));
      } } };
  return d;
}

Deformer Wires()
{
  Deformer d;
  d.Name = "Wire Deformation";
  d.New = [](double s)
  {
    auto f = vtkSmartPointer<vtkWireDeformation>::New();
    f->SetDropoffRadius(0.5 * s);
    return f;
  };
  d.Control = [](double s, double t) -> Object { return Wire(s, t); };
  d.Numbers = { { "DropoffRadius",
                  [](vtkAlgorithm* f, double v)
                  { As<vtkWireDeformation>(f)->SetDropoffRadius(v); } },
    { "Scale", [](vtkAlgorithm* f, double v) { As<vtkWireDeformation>(f)->SetScale(v); } },
    { "RotationAmount",
      [](vtkAlgorithm* f, double v) { As<vtkWireDeformation>(f)->SetRotationAmount(v); } },
    { "Localization",
      [](vtkAlgorithm* f, double v) { As<vtkWireDeformation>(f)->SetLocalization(v); } } };
  d.ReadMissingArray = [](vtkAlgorithm* f)
  { As<vtkWireDeformation>(f)->SetTwistArrayName("NoSuchArray"); };
  return d;
}

Deformer RBF()
{
  Deformer d;
  d.Name = "RBF Handle Deformation";
  d.New = [](double) { return vtkSmartPointer<vtkRBFDeformation>::New(); };
  d.Control = [](double s, double t) -> Object { return Centres(s, t); };
  d.Numbers = { { "Smoothing",
                  [](vtkAlgorithm* f, double v) { As<vtkRBFDeformation>(f)->SetSmoothing(v); } },
    { "ShapeParameter",
      [](vtkAlgorithm* f, double v)
      {
        As<vtkRBFDeformation>(f)->SetKernelToGaussian();
        As<vtkRBFDeformation>(f)->SetShapeParameter(v);
      } },
    { "SupportRadius",
      [](vtkAlgorithm* f, double v)
      {
        As<vtkRBFDeformation>(f)->SetKernelToWendland();
        As<vtkRBFDeformation>(f)->SetSupportRadius(v);
      } },
    { "TargetOverride index",
      [](vtkAlgorithm* f, double v)
      { As<vtkRBFDeformation>(f)->AddTargetOverrideRow(v, 0.1, 0.1, 0.1); } },
    { "TargetOverride position",
      [](vtkAlgorithm* f, double v)
      { As<vtkRBFDeformation>(f)->AddTargetOverrideRow(1, v, 0.1, 0.1); } },
    { "HandleTarget",
      [](vtkAlgorithm* f, double v)
      {
        As<vtkRBFDeformation>(f)->SetHandleIndex(0);
        As<vtkRBFDeformation>(f)->SetHandleTarget(v, 0, 0);
      } },
    { "MaximumNumberOfCentres",
      [](vtkAlgorithm* f, double v)
      {
        As<vtkRBFDeformation>(f)->SetMaximumNumberOfCentres(
          static_cast<int>(std::max(-1e9, std::min(1e9, std::isfinite(v) ? v : 0.0))));
      } } };
  return d;
}

Deformer RBFConstraints()
{
  Deformer d;
  d.Name = "RBF Constraint Array";
  d.New = [](double s)
  {
    auto f = vtkSmartPointer<vtkRBFDeformation>::New();
    f->SetConstraintArray("Marks");
    f->SetHandleTranslation(0.05 * s, 0.1 * s, 0.2 * s);
    return f;
  };
  d.Numbers = { { "HandleTranslation",
                  [](vtkAlgorithm* f, double v)
                  { As<vtkRBFDeformation>(f)->SetHandleTranslation(v, 0, 0); } },
    { "HandleRotationAngle",
      [](vtkAlgorithm* f, double v) { As<vtkRBFDeformation>(f)->SetHandleRotationAngle(v); } },
    { "HandleRotationAxis",
      [](vtkAlgorithm* f, double v)
      {
        As<vtkRBFDeformation>(f)->SetHandleRotationAngle(30);
        As<vtkRBFDeformation>(f)->SetHandleRotationAxis(v, 0, 0);
      } },
    { "HandleRotationCentre",
      [](vtkAlgorithm* f, double v)
      {
        As<vtkRBFDeformation>(f)->SetHandleRotationAngle(30);
        As<vtkRBFDeformation>(f)->SetHandleRotationCentre(v, 0, 0);
      } },
    { "HandleTransform entry",
      [](vtkAlgorithm* f, double v)
      {
        const double m[16] = { 1, 0, 0, v, 0, 1, 0, 0, 0, 0, 1, 0, 0, 0, 0, 1 };
        As<vtkRBFDeformation>(f)->SetHandleTransform(m);
      } },
    { "HandleTransform w",
      [](vtkAlgorithm* f, double v)
      {
        const double m[16] = { 1, 0, 0, 0, 0, 1, 0, 0, 0, 0, 1, 0, 0, 0, 0, v };
        As<vtkRBFDeformation>(f)->SetHandleTransform(m);
      } },
    { "InverseDistanceOpeningRatio (IDW)",
      [](vtkAlgorithm* f, double v)
      {
        As<vtkRBFDeformation>(f)->SetMethodToInverseDistance();
        As<vtkRBFDeformation>(f)->SetInverseDistanceOpeningRatio(v);
      } },
    { "InverseDistanceExponents (IDW)",
      [](vtkAlgorithm* f, double v)
      {
        As<vtkRBFDeformation>(f)->SetMethodToInverseDistance();
        As<vtkRBFDeformation>(f)->SetInverseDistanceExponents(v, 5.0);
      } },
    { "HandleRotationAngle (IDW)",
      [](vtkAlgorithm* f, double v)
      {
        As<vtkRBFDeformation>(f)->SetMethodToInverseDistance();
        As<vtkRBFDeformation>(f)->BlendRotationsOn();
        As<vtkRBFDeformation>(f)->SetHandleRotationAngle(v);
      } },
    { "BoundaryTolerance (greedy)",
      [](vtkAlgorithm* f, double v)
      {
        As<vtkRBFDeformation>(f)->SetMethodToGreedy();
        As<vtkRBFDeformation>(f)->SetBoundaryTolerance(v);
      } },
    { "MaximumNumberOfCentres (greedy)",
      [](vtkAlgorithm* f, double v)
      {
        As<vtkRBFDeformation>(f)->SetMethodToGreedy();
        As<vtkRBFDeformation>(f)->SetMaximumNumberOfCentres(
          static_cast<int>(std::max(-1e9, std::min(1e9, std::isfinite(v) ? v : 0.0))));
      } } };
  d.ReadArrays = { "Marks" };
  d.ReadMissingArray = [](vtkAlgorithm* f)
  { As<vtkRBFDeformation>(f)->SetConstraintArray("NoSuchArray"); };
  return d;
}

// Mesh morphing driven by a solver's displacement array, with the cell-quality guard.
Deformer RBFDisplacements()
{
  Deformer d;
  d.Name = "RBF Constraint Displacement Array";
  d.New = [](double)
  {
    auto f = vtkSmartPointer<vtkRBFDeformation>::New();
    f->SetConstraintArray("Marks");
    f->SetConstraintDisplacementArray("Disp");
    f->ComputeCellQualityOn();
    return f;
  };
  d.Numbers = { { "BoundaryTolerance",
    [](vtkAlgorithm* f, double v) { As<vtkRBFDeformation>(f)->SetBoundaryTolerance(v); } } };
  d.ReadArrays = { "Marks", "Disp" };
  d.ReadMissingArray = [](vtkAlgorithm* f)
  { As<vtkRBFDeformation>(f)->SetConstraintDisplacementArray("NoSuchArray"); };
  return d;
}

Deformer Skinning(int method, const std::string& name)
{
  Deformer d;
  d.Name = name;
  d.New = [method](double)
  {
    auto f = vtkSmartPointer<vtkSkinningDeformation>::New();
    f->SetMethod(method);
    f->SetWeightsArrayName("W");
    if (method == vtkSkinningDeformation::BLENDED)
    {
      f->SetBlendArrayName("Blend");
    }
    return f;
  };
  d.Control = [](double s, double t) -> Object { return Skeleton(s, t); };
  d.Numbers = { { "WeightThreshold",
                  [](vtkAlgorithm* f, double v)
                  { As<vtkSkinningDeformation>(f)->SetWeightThreshold(v); } },
    { "BlendFactor",
      [](vtkAlgorithm* f, double v)
      {
        As<vtkSkinningDeformation>(f)->SetBlendArrayName("");
        As<vtkSkinningDeformation>(f)->SetBlendFactor(v);
      } } };
  d.ReadArrays = { "W" };
  if (method == vtkSkinningDeformation::BLENDED)
  {
    d.ReadArrays.push_back("Blend");
  }
  d.ReadMissingArray = [](vtkAlgorithm* f)
  { As<vtkSkinningDeformation>(f)->SetWeightsArrayName("NoSuchArray"); };
  return d;
}

// ---------------------------------------------------------------------------------------
// The filters that make control objects.

FuzzRun Make(vtkSmartPointer<vtkAlgorithm> f, std::vector<Object> inputs, Expect e)
{
  FuzzRun r;
  r.Filter = f;
  r.KeepsPoints = false;
  r.Expectation = e;
  for (std::size_t k = 0; k < inputs.size(); ++k)
  {
    f->SetInputDataObject(static_cast<int>(k), inputs[k]);
    if (inputs[k])
    {
      r.Inputs.push_back(inputs[k]);
    }
  }
  return r;
}

std::vector<Case> CommonInputCases(const std::string& name,
  std::function<vtkSmartPointer<vtkAlgorithm>()> make,
  std::function<std::vector<Object>(Object)> inputs, bool pointCloudOk = true)
{
  std::vector<Case> cases;
  auto add = [&](const std::string& label, Object input, Expect e) {
    cases.push_back({ name + ": " + label, [=]() { return Make(make(), inputs(input), e); } });
  };
  cases.push_back(
    { name + ": valid", [=]() { return Make(make(), inputs(Sphere()), Expect::Success); } });
  cases.push_back({ name + ": empty input",
    [=]() { return Make(make(), inputs(vtkSmartPointer<vtkPolyData>::New()), Expect::Error); } });
  cases.push_back({ name + ": one point",
    [=]() { return Make(make(), inputs(OnePoint()), Expect::ErrorOrValid); } });
  cases.push_back({ name + ": point cloud",
    [=]()
    {
      return Make(
        make(), inputs(Cloud(Sphere())), pointCloudOk ? Expect::Success : Expect::ErrorOrValid);
    } });
  cases.push_back({ name + ": all points coincide",
    [=]() { return Make(make(), inputs(AllAt(Sphere(), 0.1, 0.1, 0.1)), Expect::Error); } });
  cases.push_back({ name + ": flat input",
    [=]() { return Make(make(), inputs(Flat(Sphere())), Expect::ErrorOrValid); } });
  for (double v : { NaN, Inf, -Inf })
  {
    std::ostringstream label;
    label << "input point 5 = " << v;
    cases.push_back(
      { name + ": " + label.str(), [=]() {
         return Make(make(), inputs(WithPoint(Sphere(), 5, { v, 0, 0 })), Expect::Error);
       } });
  }
  for (double s : { 1e-200, 1e-12, 1e12, 1e100, 1e200 })
  {
    std::ostringstream label;
    label << "input scaled by " << s;
    cases.push_back({ name + ": " + label.str(),
      [=]() { return Make(make(), inputs(Scaled(Sphere(), s)), Expect::ErrorOrValid); } });
  }
  cases.push_back({ name + ": input spread to +-1e308",
    [=]()
    {
      auto in = Sphere();
      in->GetPoints()->SetPoint(0, 1e308, 1e308, 1e308);
      in->GetPoints()->SetPoint(1, -1e308, -1e308, -1e308);
      return Make(make(), inputs(in), Expect::ErrorOrValid);
    } });
  cases.push_back({ name + ": multiblock with empty and missing blocks",
    [=]() { return Make(make(), inputs(Blocks(Sphere())), Expect::ErrorOrValid); } });
  cases.push_back({ name + ": table input",
    [=]() { return Make(make(), inputs(vtkSmartPointer<vtkTable>::New()), Expect::Error); } });
  (void)add;
  return cases;
}

std::vector<Case> NumberCases(const std::string& name, std::function<FuzzRun()> valid,
  const std::vector<std::pair<std::string, std::function<void(vtkAlgorithm*, double)>>>& numbers,
  const std::vector<double>& values = { NaN, Inf, -Inf, 0.0, -1.0, 1e300, 1e-300 })
{
  std::vector<Case> cases;
  for (const auto& property : numbers)
  {
    for (double v : values)
    {
      std::ostringstream label;
      label << name << ": " << property.first << " = " << v;
      const auto set = property.second;
      cases.push_back({ label.str(),
        [=]()
        {
          FuzzRun r = valid();
          set(r.Filter, v);
          return r;
        } });
    }
  }
  return cases;
}

void Append(std::vector<Case>& to, const std::vector<Case>& more)
{
  to.insert(to.end(), more.begin(), more.end());
}

int Clip(double v)
{
  return static_cast<int>(std::max(-1e9, std::min(1e9, std::isfinite(v) ? v : 0.0)));
}
} // namespace

// ---------------------------------------------------------------------------------------

// The harness itself: each kind of failure it must catch, caught; a good case passes.
TEST(FuzzHarness, CatchesCrashesHangsNonFiniteOutputsAndModifiedInputs)
{
  auto transformed = [](double entry, Expect e)
  {
    FuzzRun r;
    vtkNew<vtkTransform> t;
    t->Translate(entry, 0, 0);
    auto f = vtkSmartPointer<vtkTransformFilter>::New();
    f->SetTransform(t);
    Object in = Sphere();
    f->SetInputDataObject(in);
    r.Filter = f;
    r.Inputs = { in };
    r.Expectation = e;
    return r;
  };
  std::vector<Case> cases;
  cases.push_back({ "good", [=]() { return transformed(1.0, Expect::Success); } });
  cases.push_back({ "crash",
    [=]() -> FuzzRun
    {
      std::raise(SIGSEGV);
      return transformed(1.0, Expect::Success);
    } });
  cases.push_back({ "hang",
    [=]()
    {
      sleep(60);
      return transformed(1.0, Expect::Success);
    } });
  cases.push_back({ "non-finite", [=]() { return transformed(NaN, Expect::ErrorOrValid); } });
  cases.push_back({ "accepted", [=]() { return transformed(1.0, Expect::Error); } });
  cases.push_back({ "modifies its input",
    [=]()
    {
      FuzzRun r = transformed(1.0, Expect::Success);
      vtkNew<vtkCallbackCommand> change;
      change->SetClientData(r.Inputs[0].GetPointer());
      change->SetCallback([](vtkObject*, unsigned long, void* data, void*)
        { static_cast<vtkPolyData*>(data)->GetPoints()->SetPoint(0, 9, 9, 9); });
      r.Filter->AddObserver(vtkCommand::StartEvent, change);
      return r;
    } });
  const std::vector<std::string> failures = deformfuzz::RunCases(cases, 3.0);
  auto failed = [&](const std::string& name, const std::string& what)
  {
    for (const std::string& f : failures)
    {
      if (f.rfind(name + ": ", 0) == 0)
      {
        return f.find(what) != std::string::npos;
      }
    }
    return false;
  };
  EXPECT_EQ(failures.size(), 5u);
  EXPECT_FALSE(failed("good", ""));
  EXPECT_TRUE(failed("crash", "a crash"));
  EXPECT_TRUE(failed("hang", "a hang"));
  EXPECT_TRUE(failed("non-finite", "non-finite output points"));
  EXPECT_TRUE(failed("accepted", "must be refused"));
  EXPECT_TRUE(failed("modifies its input", "was modified"));
}

TEST(Fuzz, TwistBendTaper)
{
  Check(DeformerCases(Barr()));
}

TEST(Fuzz, CageDeformationMeanValue)
{
  Deformer d = Cages(vtkCageDeformation::MEAN_VALUE, "Cage Deformation (Mean Value)");
  std::vector<Case> cases = DeformerCases(d);
  Append(cases, {});
  Check(cases);
}

TEST(Fuzz, CageDeformationGreen)
{
  Check(DeformerCases(Cages(vtkCageDeformation::GREEN, "Cage Deformation (Green)")));
}

TEST(Fuzz, CageDeformationHarmonic)
{
  if (!vtkCageDeformation::HasHarmonicCoordinates())
  {
    GTEST_SKIP() << "built without TetGen";
  }
  Check(DeformerCases(Cages(vtkCageDeformation::HARMONIC, "Cage Deformation (Harmonic)")));
}

TEST(Fuzz, CageShapes)
{
  // Cages that make the coordinates meaningless, for every coordinate type.
  std::vector<Case> cases;
  for (int type :
    { vtkCageDeformation::MEAN_VALUE, vtkCageDeformation::GREEN, vtkCageDeformation::HARMONIC })
  {
    if (type == vtkCageDeformation::HARMONIC && !vtkCageDeformation::HasHarmonicCoordinates())
    {
      continue;
    }
    const std::string name = std::string("Cage Deformation (") +
      (type == 0 ? "Mean Value" : (type == 1 ? "Green" : "Harmonic")) + "): ";
    auto run = [type](Object rest, Object deformed, Expect e)
    {
      auto f = vtkSmartPointer<vtkCageDeformation>::New();
      f->SetCoordinates(type);
      f->SetHarmonicEdgeLength(0.2);
      return Make(f, { Sphere(), rest, deformed }, e);
    };
    auto keep = [](FuzzRun r)
    {
      r.KeepsPoints = true;
      return r;
    };
    cases.push_back({ name + "self-intersecting cage",
      [=]()
      {
        // The --- corner pulled up through the top face.
        Object rest = WithPoint(Cage(), 0, { 0.5, 0.5, 2.0 });
        return keep(run(rest, WithPoint(Cage(1, 1), 0, { 0.5, 0.5, 2.0 }), Expect::Error));
      } });
    cases.push_back({ name + "two cage vertices coincide",
      [=]()
      {
        Object rest = WithPoint(Cage(), 1, { -1, -1, -1 });
        return keep(run(rest, WithPoint(Cage(1, 1), 1, { -1, -1, -1 }), Expect::Error));
      } });
    cases.push_back({ name + "inside-out cage",
      [=]()
      {
        auto flip = [](vtkPolyData* c)
        {
          auto out = Copy(c);
          out->ReverseCell(0);
          for (vtkIdType k = 0; k < out->GetNumberOfCells(); ++k)
          {
            out->ReverseCell(k);
          }
          out->ReverseCell(0);
          return out;
        };
        return keep(run(flip(Cage()), flip(Cage(1, 1)), Expect::ErrorOrValid));
      } });
    cases.push_back({ name + "open cage (a face missing)",
      [=]()
      {
        auto open = [](vtkPolyData* c)
        {
          auto out = vtkSmartPointer<vtkPolyData>::New();
          out->SetPoints(c->GetPoints());
          vtkNew<vtkCellArray> polys;
          vtkNew<vtkIdList> ids;
          for (vtkIdType k = 1; k < c->GetNumberOfCells(); ++k)
          {
            c->GetCellPoints(k, ids);
            polys->InsertNextCell(ids);
          }
          out->SetPolys(polys);
          return out;
        };
        return keep(run(open(Cage()), open(Cage(1, 1)), Expect::ErrorOrValid));
      } });
    cases.push_back({ name + "cage with duplicated faces",
      [=]()
      {
        auto twice = [](vtkPolyData* c)
        {
          auto out = Copy(c);
          vtkNew<vtkIdList> ids;
          for (vtkIdType k = 0; k < c->GetNumberOfCells(); ++k)
          {
            c->GetCellPoints(k, ids);
            out->GetPolys()->InsertNextCell(ids);
          }
          return out;
        };
        return keep(run(twice(Cage()), twice(Cage(1, 1)), Expect::ErrorOrValid));
      } });
    cases.push_back({ name + "a cage of points only",
      [=]() { return keep(run(Cloud(Cage()), Cloud(Cage(1, 1)), Expect::Error)); } });
    cases.push_back({ name + "a cage of 1e-12 across",
      [=]() { return keep(run(Cage(1e-12), Cage(1e-12, 1), Expect::ErrorOrValid)); } });
    cases.push_back({ name + "a cage of 1e-160 across, the input 1e160 cage sizes away",
      [=]() { return keep(run(Cage(1e-160), Cage(1e-160, 1), Expect::ErrorOrValid)); } });
  }
  Check(cases);
}

TEST(Fuzz, LatticeDeformation)
{
  std::vector<Case> cases = DeformerCases(Lattices());
  cases.push_back({ "Lattice Deformation: irregular rest lattice",
    []()
    {
      FuzzRun r = Deform(Lattices(), 1, Sphere(), WithPoint(Lattice(), 13, { 0.5, 0.5, 0.5 }),
        Lattice(1, 1), Expect::Error);
      return r;
    } });
  Check(cases);
}

TEST(Fuzz, WireDeformation)
{
  std::vector<Case> cases = DeformerCases(Wires());
  cases.push_back({ "Wire Deformation: zero-length segments",
    []()
    {
      auto rest = Wire();
      auto moved = Wire(1, 1);
      rest->GetPoints()->SetPoint(4, rest->GetPoint(3));
      moved->GetPoints()->SetPoint(4, moved->GetPoint(3));
      return Deform(Wires(), 1, Sphere(), rest, moved, Expect::ErrorOrValid);
    } });
  for (double v : { NaN, Inf })
  {
    cases.push_back({ "Wire Deformation: twist array of the deformed wire = " + std::to_string(v),
      [v]()
      {
        auto moved = Wire(1, 1);
        vtkNew<vtkDoubleArray> twist;
        twist->SetName("Twist");
        for (vtkIdType i = 0; i < moved->GetNumberOfPoints(); ++i)
        {
          twist->InsertNextValue(i == 4 ? v : 10.0);
        }
        moved->GetPointData()->AddArray(twist);
        FuzzRun r = Deform(Wires(), 1, Sphere(), Wire(), moved, Expect::ErrorOrValid);
        As<vtkWireDeformation>(r.Filter)->SetTwistArrayName("Twist");
        return r;
      } });
  }
  cases.push_back({ "Wire Deformation: a wire of one point",
    []()
    {
      return Deform(Wires(), 1, Sphere(), PolyData({ { 0, 0, 0 } }, { { 0 } }, 1),
        PolyData({ { 0, 0.1, 0 } }, { { 0 } }, 1), Expect::ErrorOrValid);
    } });
  Check(cases);
}

TEST(Fuzz, RBFDeformation)
{
  std::vector<Case> cases = DeformerCases(RBF());
  Append(cases, DeformerCases(RBFConstraints()));
  Append(cases, DeformerCases(RBFDisplacements()));
  cases.push_back({ "RBF Handle Deformation: two centres coincide",
    []()
    {
      Object rest = WithPoint(Centres(), 1, { -0.7, -0.7, -0.7 });
      Object moved = WithPoint(Centres(1, 1), 1, { -0.7, -0.7, -0.7 });
      return Deform(RBF(), 1, Sphere(), rest, moved, Expect::ErrorOrValid);
    } });
  cases.push_back({ "RBF Handle Deformation: two centres coincide with different targets",
    []()
    {
      Object rest = WithPoint(Centres(), 1, { -0.7, -0.7, -0.7 });
      Object moved = WithPoint(Centres(1, 1), 1, { -0.5, -0.7, -0.7 });
      return Deform(RBF(), 1, Sphere(), rest, moved, Expect::Error);
    } });
  for (double v : { NaN, Inf })
  {
    cases.push_back({ "RBF Handle Deformation: a displacement array with " + std::to_string(v),
      [v]()
      {
        auto rest = Centres();
        vtkNew<vtkDoubleArray> d;
        d->SetName("D");
        d->SetNumberOfComponents(3);
        for (vtkIdType i = 0; i < rest->GetNumberOfPoints(); ++i)
        {
          d->InsertNextTuple3(i == 3 ? v : 0.0, 0.05, 0.0);
        }
        rest->GetPointData()->AddArray(d);
        FuzzRun r = Deform(RBF(), 1, Sphere(), rest, nullptr, Expect::ErrorOrValid);
        As<vtkRBFDeformation>(r.Filter)->SetDisplacementArray("D");
        return r;
      } });
  }
  cases.push_back({ "RBF Handle Deformation: 1000 centres",
    []()
    {
      vtkNew<vtkSphereSource> s;
      s->SetThetaResolution(40);
      s->SetPhiResolution(27);
      s->SetRadius(0.7);
      s->Update();
      Object rest = Cloud(s->GetOutput());
      Object moved = Scaled(vtkPointSet::SafeDownCast(rest), 1.1);
      return Deform(RBF(), 1, Sphere(), rest, moved, Expect::Success);
    } });
  Check(cases);
}

TEST(Fuzz, SkinningDeformation)
{
  std::vector<Case> cases;
  Append(cases, DeformerCases(Skinning(vtkSkinningDeformation::LINEAR, "Skinning (Linear)")));
  Append(cases,
    DeformerCases(Skinning(vtkSkinningDeformation::DUAL_QUATERNION, "Skinning (Dual Quaternion)")));
  Append(cases, DeformerCases(Skinning(vtkSkinningDeformation::BLENDED, "Skinning (Blended)")));
  for (int method : { vtkSkinningDeformation::LINEAR, vtkSkinningDeformation::DUAL_QUATERNION })
  {
    const std::string name = method == 0 ? "Skinning (Linear): " : "Skinning (Dual Quaternion): ";
    cases.push_back({ name + "a point without weight stays at rest",
      [method]()
      {
        Deformer d = Skinning(method, "");
        Object in = WithArrayValue(Sphere(), "W", 7, 0.0);
        FuzzRun r = Deform(d, 1, in, Skeleton(), Skeleton(1, 1), Expect::Success);
        r.Check = [in](vtkDataObject* out) -> std::string
        {
          double a[3], b[3];
          vtkPointSet::SafeDownCast(out)->GetPoint(7, a);
          vtkPointSet::SafeDownCast(in)->GetPoint(7, b);
          const double d2 = (a[0] - b[0]) * (a[0] - b[0]) + (a[1] - b[1]) * (a[1] - b[1]) +
            (a[2] - b[2]) * (a[2] - b[2]);
          return d2 == 0 ? "" : "a point without weight moved by " + std::to_string(std::sqrt(d2));
        };
        return r;
      } });
    cases.push_back({ name + "a posed bone of zero length",
      [method]()
      {
        Deformer d = Skinning(method, "");
        Object posed = WithPoint(Skeleton(1, 1), 2, { 0, 0, 0 });
        return Deform(d, 1, Sphere(), Skeleton(), posed, Expect::ErrorOrValid);
      } });
    cases.push_back({ name + "a rest bone of zero length",
      [method]()
      {
        Deformer d = Skinning(method, "");
        return Deform(
          d, 1, Sphere(), WithPoint(Skeleton(), 2, { 0, 0, 0 }), Skeleton(1, 1), Expect::Error);
      } });
    for (const char* array : { "BoneMatrix", "BoneRoll" })
    {
      for (double v : { NaN, Inf })
      {
        std::ostringstream label;
        label << name << array << " = " << v;
        const std::string arrayName = array;
        cases.push_back({ label.str(),
          [method, arrayName, v]()
          {
            Deformer d = Skinning(method, "");
            auto posed = Skeleton(1, 1);
            vtkNew<vtkDoubleArray> a;
            a->SetName(arrayName.c_str());
            a->SetNumberOfComponents(arrayName == "BoneMatrix" ? 16 : 1);
            a->SetNumberOfTuples(2);
            for (int c = 0; c < a->GetNumberOfComponents(); ++c)
            {
              a->SetComponent(0, c, c % 5 == 0 ? 1.0 : 0.0);
              a->SetComponent(1, c, c % 5 == 0 ? 1.0 : 0.0);
            }
            a->SetComponent(1, 0, v);
            posed->GetCellData()->AddArray(a);
            return Deform(d, 1, Sphere(), Skeleton(), posed, Expect::ErrorOrValid);
          } });
      }
    }
  }
  Check(cases);
}

TEST(Fuzz, SkeletonPose)
{
  auto pose = [](std::vector<std::array<double, 5>> rotations, Object skeleton, Expect e)
  {
    auto f = vtkSmartPointer<vtkSkeletonPose>::New();
    for (const auto& r : rotations)
    {
      f->AddBoneRotation(r[0], r[1], r[2], r[3], r[4]);
    }
    FuzzRun run = Make(f, { skeleton }, e);
    return run;
  };
  std::vector<Case> cases;
  cases.push_back({ "Skeleton Pose: valid", [=]() {
                     return pose({ { 1, 1, 0, 0, 30 } }, Skeleton(), Expect::Success);
                   } });
  cases.push_back({ "Skeleton Pose: zero rotation axis", [=]() {
                     return pose({ { 1, 0, 0, 0, 30 } }, Skeleton(), Expect::Error);
                   } });
  for (double v : { NaN, Inf, -Inf, 1e300 })
  {
    std::ostringstream label;
    label << v;
    cases.push_back({ "Skeleton Pose: angle = " + label.str(), [=]() {
                       return pose({ { 1, 1, 0, 0, v } }, Skeleton(), Expect::ErrorOrValid);
                     } });
    cases.push_back({ "Skeleton Pose: axis = " + label.str(), [=]() {
                       return pose({ { 1, v, 0, 0, 30 } }, Skeleton(), Expect::ErrorOrValid);
                     } });
    cases.push_back({ "Skeleton Pose: bone index = " + label.str(), [=]() {
                       return pose({ { v, 1, 0, 0, 30 } }, Skeleton(), Expect::Error);
                     } });
  }
  for (double v : { -1.0, 2.0, 1e9, 0.5 })
  {
    std::ostringstream label;
    label << v;
    cases.push_back({ "Skeleton Pose: bone index = " + label.str(), [=]() {
                       return pose({ { v, 1, 0, 0, 30 } }, Skeleton(), Expect::Error);
                     } });
  }
  cases.push_back(
    { "Skeleton Pose: a joint at NaN", [=]() {
       return pose({ { 1, 1, 0, 0, 30 } }, WithPoint(Skeleton(), 1, { NaN, 0, 0 }), Expect::Error);
     } });
  cases.push_back({ "Skeleton Pose: a cycle of bones",
    [=]()
    {
      return pose({ { 1, 1, 0, 0, 30 } },
        PolyData({ { 0, 0, 0 }, { 1, 0, 0 }, { 0, 1, 0 } }, { { 0, 1 }, { 1, 2 }, { 2, 0 } }, 1),
        Expect::Error);
    } });
  cases.push_back({ "Skeleton Pose: no bones",
    [=]() { return pose({}, PointHandles(), Expect::ErrorOrValid); } });
  cases.push_back({ "Skeleton Pose: empty skeleton",
    [=]() { return pose({}, vtkSmartPointer<vtkPolyData>::New(), Expect::Error); } });
  for (vtkIdType root : { -1, 1000 })
  {
    cases.push_back({ "Skeleton Pose: root joint " + std::to_string(root),
      [=]()
      {
        FuzzRun r = pose({ { 1, 1, 0, 0, 30 } }, Skeleton(), Expect::Error);
        As<vtkSkeletonPose>(r.Filter)->SetRootJoint(root);
        return r;
      } });
  }
  for (double v : { NaN, Inf })
  {
    std::ostringstream label;
    label << v;
    cases.push_back({ "Skeleton Pose: table angle = " + label.str(),
      [=]()
      {
        FuzzRun r = pose({}, Skeleton(), Expect::ErrorOrValid);
        vtkNew<vtkTable> table;
        const char* names[] = { "bone", "x", "y", "z", "angle" };
        const double row[] = { 1, 1, 0, 0, v };
        for (int c = 0; c < 5; ++c)
        {
          vtkNew<vtkDoubleArray> column;
          column->SetName(names[c]);
          column->InsertNextValue(row[c]);
          table->AddColumn(column);
        }
        r.Filter->SetInputDataObject(1, table);
        r.Inputs.push_back(table.GetPointer());
        return r;
      } });
    cases.push_back({ "Skeleton Pose: rotation cell array = " + label.str(),
      [=]()
      {
        auto skeleton = Skeleton();
        vtkNew<vtkDoubleArray> rotation;
        rotation->SetName("Rotation");
        rotation->SetNumberOfComponents(4);
        rotation->InsertNextTuple4(1, 0, 0, 0);
        rotation->InsertNextTuple4(1, 0, 0, v);
        skeleton->GetCellData()->AddArray(rotation);
        FuzzRun r = pose({}, skeleton, Expect::ErrorOrValid);
        As<vtkSkeletonPose>(r.Filter)->SetRotationArrayName("Rotation");
        return r;
      } });
  }
  Check(cases);
}

TEST(Fuzz, CageBuilder)
{
  if (!vtkCageBuilder::HasCGAL())
  {
    GTEST_SKIP() << "built without CGAL";
  }
  auto make = []()
  {
    auto f = vtkSmartPointer<vtkCageBuilder>::New();
    f->SetTargetNumberOfVertices(40);
    return vtkSmartPointer<vtkAlgorithm>(f);
  };
  auto inputs = [](Object in) { return std::vector<Object>{ in }; };
  std::vector<Case> cases = CommonInputCases("Cage Builder", make, inputs);
  auto valid = [=]() { return Make(make(), { Sphere() }, Expect::ErrorOrValid); };
  Append(cases,
    NumberCases("Cage Builder", valid,
      { { "Alpha", [](vtkAlgorithm* f, double v) { As<vtkCageBuilder>(f)->SetAlpha(v); } },
        { "Offset", [](vtkAlgorithm* f, double v) { As<vtkCageBuilder>(f)->SetOffset(v); } },
        { "ClearanceFraction",
          [](vtkAlgorithm* f, double v) { As<vtkCageBuilder>(f)->SetClearanceFraction(v); } },
        { "ReductionRatio",
          [](vtkAlgorithm* f, double v)
          {
            As<vtkCageBuilder>(f)->SetTargetModeToReductionRatio();
            As<vtkCageBuilder>(f)->SetReductionRatio(v);
          } },
        { "TargetNumberOfVertices",
          [](vtkAlgorithm* f, double v)
          { As<vtkCageBuilder>(f)->SetTargetNumberOfVertices(Clip(v)); } } },
      // (Fewer values: every wrap takes seconds, and 0, -inf and 1e-300 clamp as -1 does.)
      { NaN, Inf, -1.0, 1e300 }));
  for (double alpha : { 1e-3, 1e-4, 1e-6 })
  {
    std::ostringstream label;
    label << "Cage Builder: Alpha " << alpha;
    cases.push_back({ label.str(),
      [=]()
      {
        FuzzRun r = valid();
        As<vtkCageBuilder>(r.Filter)->SetAlpha(alpha);
        return r;
      } });
  }
  Check(cases);
}

TEST(Fuzz, LatticeBuilder)
{
  auto make = []()
  { return vtkSmartPointer<vtkAlgorithm>(vtkSmartPointer<vtkLatticeBuilder>::New()); };
  auto inputs = [](Object in) { return std::vector<Object>{ in }; };
  std::vector<Case> cases = CommonInputCases("Lattice Builder", make, inputs);
  auto valid = [=]() { return Make(make(), { Sphere() }, Expect::ErrorOrValid); };
  Append(cases,
    NumberCases("Lattice Builder", valid,
      { { "Resolution",
          [](vtkAlgorithm* f, double v)
          { As<vtkLatticeBuilder>(f)->SetResolution(Clip(v), 3, 3); } },
        { "Padding", [](vtkAlgorithm* f, double v) { As<vtkLatticeBuilder>(f)->SetPadding(v); } },
        { "BoxScale",
          [](vtkAlgorithm* f, double v)
          {
            As<vtkLatticeBuilder>(f)->UseBoxOn();
            As<vtkLatticeBuilder>(f)->SetBoxScale(v, 1, 1);
          } },
        { "BoxRotation",
          [](vtkAlgorithm* f, double v)
          {
            As<vtkLatticeBuilder>(f)->UseBoxOn();
            As<vtkLatticeBuilder>(f)->SetBoxRotation(v, 0, 0);
          } },
        { "BoxPosition",
          [](vtkAlgorithm* f, double v)
          {
            As<vtkLatticeBuilder>(f)->UseBoxOn();
            As<vtkLatticeBuilder>(f)->SetBoxPosition(v, 0, 0);
          } } }));
  for (auto res : std::vector<std::array<int, 3>>{
         { 10000, 10000, 10000 }, { 2, 2, 100000000 }, { 1, 1, 1 }, { 0, 3, 3 } })
  {
    cases.push_back({ "Lattice Builder: resolution " + std::to_string(res[0]) + "x" +
        std::to_string(res[1]) + "x" + std::to_string(res[2]),
      [=]()
      {
        FuzzRun r = valid();
        As<vtkLatticeBuilder>(r.Filter)->SetResolution(res[0], res[1], res[2]);
        return r;
      } });
  }
  cases.push_back({ "Lattice Builder: oriented frame of a flat input",
    [=]()
    {
      FuzzRun r = Make(make(), { Flat(Sphere()) }, Expect::ErrorOrValid);
      As<vtkLatticeBuilder>(r.Filter)->SetFrameToOriented();
      return r;
    } });
  Check(cases);
}

TEST(Fuzz, LatticeDirectManipulation)
{
  auto constraints = [](double t) {
    return PolyData({ { 0, 0, 0.5 + 0.1 * t }, { 0.5 + 0.05 * t, 0, 0 }, { 0, -0.5, 0 } }, {}, 0);
  };
  auto run = [](Object lattice, Object c, Object t, Expect e) {
    return Make(vtkSmartPointer<vtkLatticeDirectManipulation>::New(), { lattice, c, t }, e);
  };
  std::vector<Case> cases;
  cases.push_back({ "Lattice Direct Manipulation: valid",
    [=]() { return run(Lattice(), constraints(0), constraints(1), Expect::Success); } });
  cases.push_back({ "Lattice Direct Manipulation: no constraints",
    [=]()
    {
      return run(Lattice(), vtkSmartPointer<vtkPolyData>::New(),
        vtkSmartPointer<vtkPolyData>::New(), Expect::Error);
    } });
  cases.push_back({ "Lattice Direct Manipulation: a target less",
    [=]()
    { return run(Lattice(), constraints(0), DroppedLastPoint(constraints(1)), Expect::Error); } });
  for (double v : { NaN, Inf })
  {
    std::ostringstream label;
    label << v;
    cases.push_back({ "Lattice Direct Manipulation: constraint at " + label.str(),
      [=]()
      {
        return run(
          Lattice(), WithPoint(constraints(0), 1, { v, 0, 0 }), constraints(1), Expect::Error);
      } });
    cases.push_back({ "Lattice Direct Manipulation: target at " + label.str(),
      [=]()
      {
        return run(
          Lattice(), constraints(0), WithPoint(constraints(1), 1, { 0, v, 0 }), Expect::Error);
      } });
    cases.push_back({ "Lattice Direct Manipulation: lattice point at " + label.str(),
      [=]()
      {
        return run(
          WithPoint(Lattice(), 3, { v, 0, 0 }), constraints(0), constraints(1), Expect::Error);
      } });
  }
  cases.push_back({ "Lattice Direct Manipulation: constraints outside, policy unchanged",
    [=]() { return run(Lattice(), Scaled(constraints(0), 10), constraints(1), Expect::Error); } });
  cases.push_back({ "Lattice Direct Manipulation: irregular lattice",
    [=]()
    {
      return run(
        WithPoint(Lattice(), 13, { 0.5, 0.5, 0.5 }), constraints(0), constraints(1), Expect::Error);
    } });
  cases.push_back({ "Lattice Direct Manipulation: empty lattice",
    [=]() { return run(Empty(Lattice()), constraints(0), constraints(1), Expect::Error); } });
  for (double s : { 1e-200, 1e-12, 1e100, 1e200 })
  {
    std::ostringstream label;
    label << s;
    cases.push_back({ "Lattice Direct Manipulation: scaled by " + label.str(),
      [=]()
      {
        return run(
          Lattice(s), Scaled(constraints(0), s), Scaled(constraints(1), s), Expect::ErrorOrValid);
      } });
  }
  auto valid = [=]()
  { return run(Lattice(), constraints(0), constraints(1), Expect::ErrorOrValid); };
  Append(cases,
    NumberCases("Lattice Direct Manipulation", valid,
      { { "Degree",
          [](vtkAlgorithm* f, double v)
          { As<vtkLatticeDirectManipulation>(f)->SetAllDegrees(Clip(v)); } },
        { "Basis", [](vtkAlgorithm* f, double v) {
           As<vtkLatticeDirectManipulation>(f)->SetAllBases(Clip(v));
         } } }));
  Check(cases);
}

TEST(Fuzz, SkinningWeights)
{
  if (!vtkSkinningWeights::HasTetGen())
  {
    GTEST_SKIP() << "built without TetGen";
  }
  auto make = []()
  {
    auto f = vtkSmartPointer<vtkSkinningWeights>::New();
    f->SetEdgeLength(0.2);
    return vtkSmartPointer<vtkAlgorithm>(f);
  };
  auto withHandles = [](Object in) { return std::vector<Object>{ in, Skeleton() }; };
  std::vector<Case> cases = CommonInputCases("Skinning Weights", make, withHandles);
  auto valid = [=]() { return Make(make(), { Sphere(), Skeleton() }, Expect::ErrorOrValid); };
  Append(cases,
    NumberCases("Skinning Weights", valid,
      { { "EdgeLength",
          [](vtkAlgorithm* f, double v) { As<vtkSkinningWeights>(f)->SetEdgeLength(v); } },
        { "RadiusEdgeRatio",
          [](vtkAlgorithm* f, double v) { As<vtkSkinningWeights>(f)->SetRadiusEdgeRatio(v); } },
        { "Tolerance",
          [](vtkAlgorithm* f, double v) { As<vtkSkinningWeights>(f)->SetTolerance(v); } },
        { "MaximumIterations",
          [](vtkAlgorithm* f, double v)
          { As<vtkSkinningWeights>(f)->SetMaximumIterations(Clip(v)); } },
        { "MaximumInfluences", [](vtkAlgorithm* f, double v) {
           As<vtkSkinningWeights>(f)->SetMaximumInfluences(Clip(v));
         } } }));
  cases.push_back(
    { "Skinning Weights: no handles", [=]() {
       return Make(make(), { Sphere(), vtkSmartPointer<vtkPolyData>::New() }, Expect::Error);
     } });
  cases.push_back({ "Skinning Weights: a handle at NaN",
    [=]()
    {
      return Make(make(), { Sphere(), WithPoint(PointHandles(), 1, { NaN, 0, 0 }) }, Expect::Error);
    } });
  cases.push_back({ "Skinning Weights: two point handles coincide",
    [=]()
    {
      FuzzRun r =
        Make(make(), { Sphere(), WithPoint(PointHandles(), 1, { 0.25, 0, 0 }) }, Expect::Error);
      return r;
    } });
  cases.push_back({ "Skinning Weights: handles outside the shape", [=]() {
                     return Make(make(), { Sphere(), PointHandles(10.0) }, Expect::ErrorOrValid);
                   } });
  cases.push_back({ "Skinning Weights: 1000 point handles on a 17-point mesh",
    [=]()
    {
      vtkNew<vtkSphereSource> s;
      s->SetThetaResolution(5);
      s->SetPhiResolution(5);
      s->Update();
      return Make(make(), { Copy(s->GetOutput()), PointHandles(0.5, 1000) }, Expect::ErrorOrValid);
    } });
  cases.push_back({ "Skinning Weights: handles scaled with the shape by 1e100",
    [=]()
    {
      return Make(
        make(), { Scaled(Sphere(), 1e100), Scaled(Skeleton(), 1e100) }, Expect::ErrorOrValid);
    } });
  cases.push_back({ "Skinning Weights: a region array with NaN",
    [=]()
    {
      auto in = Sphere();
      vtkNew<vtkDoubleArray> region;
      region->SetName("Region");
      for (vtkIdType i = 0; i < in->GetNumberOfPoints(); ++i)
      {
        region->InsertNextValue(i == 3 ? NaN : (in->GetPoint(i)[2] > 0 ? 1 : 0));
      }
      in->GetPointData()->AddArray(region);
      FuzzRun r =
        Make(make(), { in, PolyData({ { 0, 0, 0.2 }, { 0, 0, -0.2 } }, { { 0 }, { 1 } }, 0) },
          Expect::ErrorOrValid);
      As<vtkSkinningWeights>(r.Filter)->SetRegionArrayName("Region");
      return r;
    } });
  cases.push_back({ "Skinning Weights: a region array that does not exist",
    [=]()
    {
      FuzzRun r = valid();
      r.Expectation = Expect::Error;
      As<vtkSkinningWeights>(r.Filter)->SetRegionArrayName("NoSuchArray");
      return r;
    } });
  Check(cases);
}
