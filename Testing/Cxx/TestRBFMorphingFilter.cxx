// vtkRBFDeformation as a mesh morpher: many boundary constraints on the input itself
// (Constraint Array), the dense and greedy methods, rigid handle motions and a solver's
// displacement array. Expected positions are the rigid motions written out here; the
// boundary error the filter reports is recomputed from its output.
#include "DeformTestUtilities.h"
#include "vtkRBFDeformation.h"

#include "vtkCallbackCommand.h"
#include "vtkCommand.h"
#include "vtkDoubleArray.h"
#include "vtkFieldData.h"
#include "vtkIdTypeArray.h"
#include "vtkIntArray.h"
#include "vtkPointData.h"
#include "vtkPolyData.h"

#include <Eigen/Geometry>
#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <random>

using deformtest::MessageObserver;

namespace
{
// A CFD-like point set: `body` points on an ellipsoid (marked 2), `far` points on the
// faces of the box [-10, 10]^3 (marked 1), `free` points in between (0). Rows in that order.
struct MorphCase
{
  vtkSmartPointer<vtkPolyData> Mesh;
  int Body, Far, Free;
};

MorphCase MakeCase(int body, int far, int free, unsigned seed = 5)
{
  std::mt19937 rng(seed);
  std::normal_distribution<double> g;
  std::uniform_real_distribution<double> u(-10.0, 10.0);
  vtkNew<vtkPoints> points;
  points->SetDataTypeToDouble();
  vtkNew<vtkIntArray> marks;
  marks->SetName("boundary");
  for (int i = 0; i < body; ++i)
  {
    Eigen::Vector3d v(g(rng), g(rng), g(rng));
    v = v.normalized().cwiseProduct(Eigen::Vector3d(2.0, 0.6, 0.3));
    points->InsertNextPoint(v.data());
    marks->InsertNextValue(2);
  }
  for (int i = 0; i < far; ++i)
  {
    double v[3] = { u(rng), u(rng), u(rng) };
    v[i % 3] = (i / 3) % 2 ? 10.0 : -10.0;
    points->InsertNextPoint(v);
    marks->InsertNextValue(1);
  }
  for (int i = 0; i < free; ++i)
  {
    double v[3];
    do
    {
      v[0] = u(rng);
      v[1] = u(rng);
      v[2] = u(rng);
    } while (std::abs(v[0]) < 2.5 && std::abs(v[1]) < 1 && std::abs(v[2]) < 1);
    points->InsertNextPoint(v);
    marks->InsertNextValue(0);
  }
  MorphCase c{ vtkSmartPointer<vtkPolyData>::New(), body, far, free };
  c.Mesh->SetPoints(points);
  c.Mesh->GetPointData()->AddArray(marks);
  return c;
}

Eigen::Affine3d Pitch(double degrees)
{
  return Eigen::Translation3d(0.5, 0, 0) *
    Eigen::AngleAxisd(degrees * M_PI / 180.0, Eigen::Vector3d(0, 0, 1)) *
    Eigen::Translation3d(-0.5, 0, 0);
}

Eigen::Vector3d Point(vtkPointSet* p, vtkIdType i)
{
  double x[3];
  p->GetPoint(i, x);
  return Eigen::Vector3d(x[0], x[1], x[2]);
}

double FieldValue(vtkDataObject* d, const char* name)
{
  vtkDataArray* a = d->GetFieldData()->GetArray(name);
  return a ? a->GetTuple1(0) : std::numeric_limits<double>::quiet_NaN();
}

// The largest distance between a constraint's target and its output position.
double MeasuredBoundaryError(const MorphCase& c, vtkPointSet* out, const Eigen::Affine3d& body)
{
  if (out->GetNumberOfPoints() != c.Mesh->GetNumberOfPoints())
  {
    return std::numeric_limits<double>::infinity();
  }
  double worst = 0;
  for (vtkIdType i = 0; i < c.Body + c.Far; ++i)
  {
    const Eigen::Vector3d x = Point(c.Mesh, i);
    const Eigen::Vector3d target = i < c.Body ? Eigen::Vector3d(body * x) : x;
    worst = std::max(worst, (Point(out, i) - target).norm());
  }
  return worst;
}

// A solver's displacement array "fsi" on the mesh: the body's points moved by `motion`,
// every other point by `other` (pinned and free points' values are not read).
void AddBodyDisplacements(MorphCase& c, const Eigen::Affine3d& motion, const Eigen::Vector3d& other)
{
  vtkNew<vtkDoubleArray> d;
  d->SetName("fsi");
  d->SetNumberOfComponents(3);
  d->SetNumberOfTuples(c.Mesh->GetNumberOfPoints());
  for (vtkIdType i = 0; i < c.Mesh->GetNumberOfPoints(); ++i)
  {
    const Eigen::Vector3d x = Point(c.Mesh, i);
    const Eigen::Vector3d v = i < c.Body ? Eigen::Vector3d(motion * x - x) : other;
    d->SetTuple(i, v.data());
  }
  c.Mesh->GetPointData()->AddArray(d);
}

vtkSmartPointer<vtkRBFDeformation> Morph(const MorphCase& c, int method, double degrees)
{
  auto f = vtkSmartPointer<vtkRBFDeformation>::New();
  f->SetInputData(c.Mesh);
  f->SetConstraintArray("boundary");
  f->SetMethod(method);
  f->SetHandleRotationAngle(degrees);
  f->SetHandleRotationCentre(0.5, 0, 0);
  return f;
}

TEST(RBFMorphing, GreedyMeetsTheToleranceAtEveryConstraintWithFewerCentres)
{
  const MorphCase c = MakeCase(4000, 2000, 2000);
  auto f = Morph(c, vtkRBFDeformation::AUTOMATIC, 10.0); // 6000 > 5000: greedy
  vtkNew<MessageObserver> messages;
  messages->Watch(f);
  f->Update();
  auto* out = vtkPointSet::SafeDownCast(f->GetOutput());
  EXPECT_TRUE(messages->Errors.empty() && messages->Warnings.empty());
  const double measured = MeasuredBoundaryError(c, out, Pitch(10.0));
  // The tolerance: 1e-4 of the moving constraints' size (the ellipsoid's bounding box).
  double bounds[6];
  vtkNew<vtkPoints> moving;
  moving->SetDataTypeToDouble();
  for (int i = 0; i < c.Body; ++i)
  {
    moving->InsertNextPoint(c.Mesh->GetPoint(i));
  }
  moving->GetBounds(bounds);
  const double tolerance =
    1e-4 * std::hypot(bounds[1] - bounds[0], bounds[3] - bounds[2], bounds[5] - bounds[4]);
  EXPECT_LE(measured, tolerance);
  EXPECT_NEAR(FieldValue(out, "RBFBoundaryTolerance"), tolerance, 1e-12);
  EXPECT_NEAR(FieldValue(out, "RBFBoundaryError"), measured, 1e-9);
  EXPECT_EQ(f->GetBoundaryError(), FieldValue(out, "RBFBoundaryError"));
  const double centres = FieldValue(out, "RBFNumberOfCentres");
  EXPECT_GT(centres, 64);
  EXPECT_LT(centres, 6000);
  // Between the constraints, the free points follow the exact (dense) interpolant of all
  // constraints to a few percent of the motion (both interpolate the boundary; in the
  // volume they are different smooth fields: 2% here).
  auto exact = Morph(c, vtkRBFDeformation::DENSE, 10.0);
  exact->Update();
  auto* dense = vtkPointSet::SafeDownCast(exact->GetOutput());
  ASSERT_EQ(dense->GetNumberOfPoints(), out->GetNumberOfPoints());
  double apart = 0, moved = 0;
  for (vtkIdType i = c.Body + c.Far; i < out->GetNumberOfPoints(); ++i)
  {
    apart = std::max(apart, (Point(out, i) - Point(dense, i)).norm());
    moved = std::max(moved, (Point(dense, i) - Point(c.Mesh, i)).norm());
  }
  EXPECT_GT(moved, 0.1);
  EXPECT_LT(apart, 0.05 * moved) << apart << " of " << moved;
}

TEST(RBFMorphing, DenseIsExactAndFixedNodesStay)
{
  const MorphCase c = MakeCase(1200, 600, 500);
  auto f = Morph(c, vtkRBFDeformation::AUTOMATIC, 10.0); // 1800: dense
  f->Update();
  auto* out = vtkPointSet::SafeDownCast(f->GetOutput());
  EXPECT_LT(MeasuredBoundaryError(c, out, Pitch(10.0)), 1e-9);
  EXPECT_EQ(FieldValue(out, "RBFNumberOfCentres"), 1800);
  EXPECT_LT(FieldValue(out, "RBFBoundaryError"), 1e-9);
  double fixed = 0;
  for (vtkIdType i = c.Body; i < c.Body + c.Far; ++i)
  {
    fixed = std::max(fixed, (Point(out, i) - Point(c.Mesh, i)).norm());
  }
  EXPECT_LT(fixed, 1e-10);
}

TEST(RBFMorphing, ARigidMotionOfTheWholeBoundaryMovesEverythingRigidly)
{
  for (int method :
    { vtkRBFDeformation::DENSE, vtkRBFDeformation::GREEDY, vtkRBFDeformation::INVERSE_DISTANCE })
  {
    MorphCase c = MakeCase(1500, 800, 700);
    auto* marks = vtkIntArray::SafeDownCast(c.Mesh->GetPointData()->GetArray("boundary"));
    for (int i = 0; i < c.Body + c.Far; ++i)
    {
      marks->SetValue(i, 2); // every boundary node moves with the body
    }
    const Eigen::Affine3d motion = Eigen::Translation3d(1.0, -2.0, 0.5) *
      Eigen::AngleAxisd(0.7, Eigen::Vector3d(1, 2, 3).normalized());
    auto f = Morph(c, method, 0.0);
    f->BlendRotationsOn(); // (IDW: the constraints propose the motion, not a displacement)
    Eigen::Matrix<double, 4, 4, Eigen::RowMajor> m = motion.matrix();
    f->SetHandleTransform(m.data());
    f->Update();
    auto* out = vtkPointSet::SafeDownCast(f->GetOutput());
    ASSERT_EQ(out->GetNumberOfPoints(), c.Mesh->GetNumberOfPoints());
    double worst = 0;
    for (vtkIdType i = 0; i < out->GetNumberOfPoints(); ++i)
    {
      worst = std::max(worst, (Point(out, i) - motion * Point(c.Mesh, i)).norm());
    }
    EXPECT_LT(worst, 1e-9) << f->GetMethodAsString();
    // An affine map needs no more than the first centres.
    if (method == vtkRBFDeformation::GREEDY)
    {
      EXPECT_EQ(f->GetNumberOfCentresUsed(), 64);
    }
  }
}

TEST(RBFMorphing, InverseDistanceIsExactAtTheConstraintsAndCarriesCellsNearTheBodyRigidly)
{
  const MorphCase c = MakeCase(3000, 1500, 2000);
  const Eigen::Affine3d motion = Pitch(60.0); // a large rotation
  auto f = Morph(c, vtkRBFDeformation::INVERSE_DISTANCE, 60.0);
  f->BlendRotationsOn();
  f->Update();
  auto* out = vtkPointSet::SafeDownCast(f->GetOutput());
  ASSERT_EQ(out->GetNumberOfPoints(), c.Mesh->GetNumberOfPoints());
  EXPECT_LT(MeasuredBoundaryError(c, out, motion), 1e-12);
  EXPECT_LT(FieldValue(out, "RBFBoundaryError"), 1e-12);
  EXPECT_EQ(FieldValue(out, "RBFNumberOfCentres"), 4500);
  for (vtkIdType i = c.Body; i < c.Body + c.Far; ++i)
  {
    ASSERT_EQ(Point(out, i), Point(c.Mesh, i)) << i; // pinned: exactly
  }
  // The free points near the body (within 0.3 of the ellipsoid's bounding box) follow its
  // rotation: every constraint near them proposes that same rigid motion.
  double worstNear = 0, moved = 0;
  for (vtkIdType i = c.Body + c.Far; i < out->GetNumberOfPoints(); ++i)
  {
    const Eigen::Vector3d x = Point(c.Mesh, i);
    if (std::abs(x[0]) < 2.8 && std::abs(x[1]) < 1.3 && std::abs(x[2]) < 1.3)
    {
      worstNear = std::max(worstNear, (Point(out, i) - motion * x).norm());
      moved = std::max(moved, (motion * x - x).norm());
    }
  }
  ASSERT_GT(moved, 1.0);
  EXPECT_LT(worstNear, 1e-3 * moved) << worstNear << " of " << moved; // measured 2e-5-1.6e-4
  // The tree's sum against the exact one (opening ratio 0): within what the core measured.
  auto exact = Morph(c, vtkRBFDeformation::INVERSE_DISTANCE, 60.0);
  exact->BlendRotationsOn();
  exact->SetInverseDistanceOpeningRatio(0.0);
  exact->Update();
  auto* reference = vtkPointSet::SafeDownCast(exact->GetOutput());
  ASSERT_EQ(reference->GetNumberOfPoints(), out->GetNumberOfPoints());
  double apart = 0, largest = 0;
  for (vtkIdType i = 0; i < out->GetNumberOfPoints(); ++i)
  {
    apart = std::max(apart, (Point(out, i) - Point(reference, i)).norm());
    largest = std::max(largest, (Point(reference, i) - Point(c.Mesh, i)).norm());
  }
  EXPECT_GT(apart, 0.0); // (the tree does shorten the sum)
  // Measured 7e-4 to 8e-4 (the core's 8e-4 with displacements alone); 2.5x that.
  EXPECT_LT(apart, 2e-3 * largest) << apart << " of " << largest;
}

TEST(RBFMorphing, InverseDistanceFollowsASolversDisplacementArrayAndTargetsOnPortOne)
{
  MorphCase c = MakeCase(900, 400, 300);
  AddBodyDisplacements(c, Pitch(8.0), Eigen::Vector3d(5, 5, 5));
  auto f = Morph(c, vtkRBFDeformation::INVERSE_DISTANCE, 45.0);
  f->SetConstraintDisplacementArray("fsi");
  f->SetInverseDistanceOpeningRatio(0.0); // (exact sums: comparable whatever the tree)
  f->Update();
  EXPECT_LT(MeasuredBoundaryError(c, vtkPointSet::SafeDownCast(f->GetOutput()), Pitch(8.0)), 1e-12);

  // Centres on port 1, moved by port 2.
  vtkNew<vtkPolyData> centres, moved;
  vtkNew<vtkPoints> rest, target;
  rest->SetDataTypeToDouble();
  target->SetDataTypeToDouble();
  for (vtkIdType i = 0; i < c.Body + c.Far; ++i)
  {
    const Eigen::Vector3d x = Point(c.Mesh, i);
    rest->InsertNextPoint(x.data());
    const Eigen::Vector3d y = i < c.Body ? Eigen::Vector3d(Pitch(8.0) * x) : x;
    target->InsertNextPoint(y.data());
  }
  centres->SetPoints(rest);
  moved->SetPoints(target);
  vtkNew<vtkRBFDeformation> g;
  g->SetInputData(0, c.Mesh);
  g->SetInputData(1, centres);
  g->SetInputData(2, moved);
  g->SetMethodToInverseDistance();
  g->SetInverseDistanceOpeningRatio(0.0);
  g->Update();
  auto* out = vtkPointSet::SafeDownCast(g->GetOutput());
  EXPECT_LT(MeasuredBoundaryError(c, out, Pitch(8.0)), 1e-12);
  // The same proposals (displacements only) as the array's: the same morph.
  EXPECT_LT(deformtest::MaxPointDistance(out, f->GetOutput()), 1e-12);
  ASSERT_EQ(out->GetNumberOfPoints(), f->GetOutput()->GetNumberOfPoints());

  // Two centres at one position: one error that names them, and an empty output.
  rest->SetPoint(7, rest->GetPoint(3));
  rest->Modified();
  vtkNew<MessageObserver> messages;
  messages->Watch(g);
  g->Update();
  ASSERT_EQ(messages->Errors.size(), 1u);
  EXPECT_NE(messages->Errors[0].find("nodes 3 and 7 are at the same position"), std::string::npos)
    << messages->Errors[0];
  EXPECT_EQ(g->GetOutput()->GetNumberOfPoints(), 0);
}

TEST(RBFMorphing, InverseDistanceEstimatesTheRotationOfASolversTurningBody)
{
  // A solver's displacements of a body turned by 60 degrees: with the rotations estimated
  // from them, the morph is the one of the same turn given as the handle's rotation.
  MorphCase c = MakeCase(1500, 800, 1000);
  const Eigen::Affine3d motion = Pitch(60.0);
  AddBodyDisplacements(c, motion, Eigen::Vector3d::Zero());
  auto fromArray = Morph(c, vtkRBFDeformation::INVERSE_DISTANCE, 0.0);
  fromArray->SetConstraintDisplacementArray("fsi");
  fromArray->BlendRotationsOn();
  fromArray->Update();
  auto byRotation = Morph(c, vtkRBFDeformation::INVERSE_DISTANCE, 60.0);
  byRotation->BlendRotationsOn();
  byRotation->Update();
  auto* a = vtkPointSet::SafeDownCast(fromArray->GetOutput());
  auto* b = vtkPointSet::SafeDownCast(byRotation->GetOutput());
  ASSERT_EQ(a->GetNumberOfPoints(), c.Mesh->GetNumberOfPoints());
  ASSERT_EQ(b->GetNumberOfPoints(), c.Mesh->GetNumberOfPoints());
  EXPECT_LT(deformtest::MaxPointDistance(a, b), 1e-9);
  // Without the estimate the free points near the body shear away from its turn.
  fromArray->BlendRotationsOff();
  fromArray->Update();
  EXPECT_GT(deformtest::MaxPointDistance(fromArray->GetOutput(), b), 0.1);
  EXPECT_LT(
    MeasuredBoundaryError(c, vtkPointSet::SafeDownCast(fromArray->GetOutput()), motion), 1e-12);
}

TEST(RBFMorphing, TheRotationAboutAPointEqualsItsMatrixAndComposesWithTheTranslation)
{
  const MorphCase c = MakeCase(800, 400, 300);
  auto byAngle = Morph(c, vtkRBFDeformation::DENSE, 12.0);
  byAngle->SetHandleRotationAxis(0, 0, 2); // (normalised)
  byAngle->SetHandleTranslation(0.1, 0.2, 0.0);
  byAngle->Update();
  auto byMatrix = Morph(c, vtkRBFDeformation::DENSE, 0.0);
  const Eigen::Affine3d motion = Eigen::Translation3d(0.1, 0.2, 0.0) * Pitch(12.0);
  Eigen::Matrix<double, 4, 4, Eigen::RowMajor> m = motion.matrix();
  byMatrix->SetHandleTransform(m.data());
  byMatrix->Update();
  EXPECT_LT(deformtest::MaxPointDistance(byAngle->GetOutput(), byMatrix->GetOutput()), 1e-9);
  EXPECT_LT(
    MeasuredBoundaryError(c, vtkPointSet::SafeDownCast(byAngle->GetOutput()), motion), 1e-9);
}

TEST(RBFMorphing, ASolversDisplacementArrayDrivesTheHandlesAndPinnedPointsIgnoreIt)
{
  MorphCase c = MakeCase(900, 400, 300);
  const Eigen::Affine3d motion = Pitch(8.0);
  AddBodyDisplacements(c, motion, Eigen::Vector3d(5, 5, 5)); // (garbage where not read)
  auto f = Morph(c, vtkRBFDeformation::DENSE, 45.0);         // the rotation is not used then
  f->SetConstraintDisplacementArray("fsi");
  f->Update();
  EXPECT_LT(MeasuredBoundaryError(c, vtkPointSet::SafeDownCast(f->GetOutput()), motion), 1e-9);
  // Changing the displacements re-solves without binding again.
  const vtkIdType binds = f->GetBindCount();
  vtkDataArray* d = c.Mesh->GetPointData()->GetArray("fsi");
  for (vtkIdType i = 0; i < c.Body; ++i)
  {
    const Eigen::Vector3d x = Point(c.Mesh, i);
    const Eigen::Vector3d v = Pitch(4.0) * x - x;
    d->SetTuple(i, v.data());
  }
  d->Modified();
  c.Mesh->Modified();
  f->Update();
  EXPECT_EQ(f->GetBindCount(), binds);
  EXPECT_LT(MeasuredBoundaryError(c, vtkPointSet::SafeDownCast(f->GetOutput()), Pitch(4.0)), 1e-9);
}

TEST(RBFMorphing, TooFewCentresForTheToleranceWarnAndReportTheError)
{
  const MorphCase c = MakeCase(3000, 1000, 0);
  auto f = Morph(c, vtkRBFDeformation::GREEDY, 10.0);
  f->SetMaximumNumberOfCentres(100);
  vtkNew<MessageObserver> messages;
  messages->Watch(f);
  f->Update();
  auto* out = vtkPointSet::SafeDownCast(f->GetOutput());
  ASSERT_EQ(messages->Warnings.size(), 1u);
  EXPECT_NE(messages->Warnings[0].find("stopped at 100 centres"), std::string::npos);
  EXPECT_TRUE(messages->Errors.empty());
  EXPECT_EQ(FieldValue(out, "RBFNumberOfCentres"), 100);
  EXPECT_GT(FieldValue(out, "RBFBoundaryError"), FieldValue(out, "RBFBoundaryTolerance"));
  EXPECT_NEAR(
    FieldValue(out, "RBFBoundaryError"), MeasuredBoundaryError(c, out, Pitch(10.0)), 1e-9);
  // Dense with fewer centres than constraints: a sample, and the error says how far off.
  auto dense = Morph(c, vtkRBFDeformation::DENSE, 10.0);
  dense->SetMaximumNumberOfCentres(200);
  dense->Update();
  auto* approx = vtkPointSet::SafeDownCast(dense->GetOutput());
  EXPECT_EQ(FieldValue(approx, "RBFNumberOfCentres"), 200);
  EXPECT_NEAR(
    FieldValue(approx, "RBFBoundaryError"), MeasuredBoundaryError(c, approx, Pitch(10.0)), 1e-9);
  EXPECT_GT(FieldValue(approx, "RBFBoundaryError"), 1e-6);
}

TEST(RBFMorphing, AbortBetweenGreedyRoundsEmptiesTheOutputWithoutAnErrorAndTheNextUpdateFinishes)
{
  const MorphCase c = MakeCase(3000, 1500, 500);
  auto f = Morph(c, vtkRBFDeformation::GREEDY, 10.0);
  f->SetBoundaryTolerance(1e-7); // (several rounds)
  // Abort at the first progress of the fit's rounds, as the GUI's abort button would.
  struct State
  {
    vtkRBFDeformation* Filter;
    int Rounds = 0;
    bool Abort = true;
  } state{ f };
  vtkNew<vtkCallbackCommand> onProgress;
  onProgress->SetClientData(&state);
  onProgress->SetCallback(
    [](vtkObject*, unsigned long, void* data, void*)
    {
      auto* s = static_cast<State*>(data);
      const char* text = s->Filter->GetProgressText();
      if (text && std::string(text) == "Fitting the constraints")
      {
        ++s->Rounds;
        if (s->Abort)
        {
          s->Filter->SetAbortExecute(1);
        }
      }
    });
  f->AddObserver(vtkCommand::ProgressEvent, onProgress);
  vtkNew<MessageObserver> messages;
  messages->Watch(f);
  f->Update();
  EXPECT_EQ(f->GetOutput()->GetNumberOfPoints(), 0);
  EXPECT_TRUE(messages->Errors.empty());
  EXPECT_TRUE(messages->Warnings.empty()); // (no "stopped at ... centres")
  // Stopped before the second round: at most the abort's progress and the pipeline's last.
  EXPECT_LE(state.Rounds, 2);
  state.Rounds = 0;
  // Without the abort the next update goes on from the centres selected and meets the
  // tolerance.
  state.Abort = false;
  f->SetAbortExecute(0);
  f->Modified();
  f->Update();
  auto* out = vtkPointSet::SafeDownCast(f->GetOutput());
  ASSERT_EQ(out->GetNumberOfPoints(), c.Mesh->GetNumberOfPoints());
  EXPECT_LE(MeasuredBoundaryError(c, out, Pitch(10.0)), f->GetBoundaryToleranceUsed() * (1 + 1e-9));
  EXPECT_GT(state.Rounds, 3); // (the rounds the abort cut short)
  EXPECT_TRUE(messages->Errors.empty());
}

TEST(RBFMorphing, BadInputGetsOneErrorAndAnEmptyOutput)
{
  struct Case
  {
    const char* Name;
    const char* Substring;
    std::function<void(MorphCase&, vtkRBFDeformation*)> Setup;
  };
  const double NaN = std::numeric_limits<double>::quiet_NaN();
  const std::vector<Case> cases = {
    { "three constraints", "3 centres",
      [](MorphCase& c, vtkRBFDeformation*)
      {
        auto* marks = vtkIntArray::SafeDownCast(c.Mesh->GetPointData()->GetArray("boundary"));
        for (vtkIdType i = 3; i < marks->GetNumberOfTuples(); ++i)
        {
          marks->SetValue(i, 0);
        }
      } },
    { "near-duplicate constraints", "coincide",
      [](MorphCase& c, vtkRBFDeformation*)
      {
        double x[3];
        c.Mesh->GetPoint(0, x);
        x[0] += 1e-12;
        c.Mesh->GetPoints()->SetPoint(1, x);
      } },
    { "missing displacement array", "Constraint Displacement Array",
      [](MorphCase&, vtkRBFDeformation* f) { f->SetConstraintDisplacementArray("nope"); } },
    { "short displacement array", "Constraint Displacement Array",
      [](MorphCase& c, vtkRBFDeformation* f)
      {
        vtkNew<vtkDoubleArray> d;
        d->SetName("short");
        d->SetNumberOfComponents(3);
        d->SetNumberOfTuples(10);
        d->Fill(0.0);
        c.Mesh->GetPointData()->AddArray(d);
        f->SetConstraintDisplacementArray("short");
      } },
    { "NaN displacement", "non-finite (NaN or infinite) displacements",
      [NaN](MorphCase& c, vtkRBFDeformation* f)
      {
        vtkNew<vtkDoubleArray> d;
        d->SetName("bad");
        d->SetNumberOfComponents(3);
        d->SetNumberOfTuples(c.Mesh->GetNumberOfPoints());
        d->Fill(0.0);
        d->SetComponent(3, 1, NaN); // a handle point
        c.Mesh->GetPointData()->AddArray(d);
        f->SetConstraintDisplacementArray("bad");
      } },
    { "NaN matrix", "HandleTransform",
      [NaN](MorphCase&, vtkRBFDeformation* f)
      {
        const double m[16] = { 1, 0, 0, NaN, 0, 1, 0, 0, 0, 0, 1, 0, 0, 0, 0, 1 };
        f->SetHandleTransform(m);
      } },
    { "zero rotation axis", "non-zero axis",
      [](MorphCase&, vtkRBFDeformation* f) { f->SetHandleRotationAxis(0, 0, 0); } },
    { "projective matrix", "infinity",
      [](MorphCase&, vtkRBFDeformation* f)
      {
        const double m[16] = { 1, 0, 0, 0, 0, 1, 0, 0, 0, 0, 1, 0, 0, 0, 0, 0 };
        f->SetHandleTransform(m);
      } },
    { "negative tolerance", "Boundary Tolerance",
      [](MorphCase&, vtkRBFDeformation* f) { f->SetBoundaryTolerance(-1); } },
    { "IDW exponents", "Inverse Distance Exponents",
      [](MorphCase&, vtkRBFDeformation* f)
      {
        f->SetMethodToInverseDistance();
        f->SetInverseDistanceExponents(5, 3);
      } },
    { "IDW NaN displacement", "non-finite (NaN or infinite) displacements",
      [NaN](MorphCase& c, vtkRBFDeformation* f)
      {
        f->SetMethodToInverseDistance();
        vtkNew<vtkDoubleArray> d;
        d->SetName("bad");
        d->SetNumberOfComponents(3);
        d->SetNumberOfTuples(c.Mesh->GetNumberOfPoints());
        d->Fill(0.0);
        d->SetComponent(3, 1, NaN);
        c.Mesh->GetPointData()->AddArray(d);
        f->SetConstraintDisplacementArray("bad");
      } },
    { "IDW without constraints", "no point of the input is marked",
      [](MorphCase& c, vtkRBFDeformation* f)
      {
        f->SetMethodToInverseDistance();
        auto* marks = vtkIntArray::SafeDownCast(c.Mesh->GetPointData()->GetArray("boundary"));
        marks->Fill(0);
      } },
  };
  for (const Case& k : cases)
  {
    MorphCase c = MakeCase(200, 100, 50);
    auto f = Morph(c, vtkRBFDeformation::AUTOMATIC, 10.0);
    k.Setup(c, f);
    vtkNew<MessageObserver> messages;
    messages->Watch(f);
    f->Update();
    ASSERT_EQ(messages->Errors.size(), 1u) << k.Name;
    EXPECT_NE(messages->Errors[0].find(k.Substring), std::string::npos)
      << k.Name << ": " << messages->Errors[0];
    EXPECT_EQ(f->GetOutput()->GetNumberOfPoints(), 0) << k.Name;
  }
}

TEST(RBFMorphing, PositionsSharedByPiecesCountOnceAndAHandleMarkWins)
{
  // The same position marked 1 and 2 (two pieces' shared boundary point): one constraint,
  // a handle.
  MorphCase c = MakeCase(300, 200, 0);
  auto* marks = vtkIntArray::SafeDownCast(c.Mesh->GetPointData()->GetArray("boundary"));
  const vtkIdType copy = c.Mesh->GetPoints()->InsertNextPoint(c.Mesh->GetPoint(0));
  marks->InsertNextValue(1);
  auto f = Morph(c, vtkRBFDeformation::DENSE, 10.0);
  f->Update();
  auto* out = vtkPointSet::SafeDownCast(f->GetOutput());
  ASSERT_EQ(out->GetNumberOfPoints(), copy + 1);
  EXPECT_EQ(f->GetNumberOfCentresUsed(), 500);
  EXPECT_LT((Point(out, copy) - Pitch(10.0) * Point(c.Mesh, 0)).norm(), 1e-9);
}
} // namespace
