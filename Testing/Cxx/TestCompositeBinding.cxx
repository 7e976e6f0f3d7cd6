// vtkDeformationFilter on composite inputs: one binding per block, so that an animated
// control re-evaluates every block without binding again; blocks that change, appear or
// vanish bind alone; methods whose bind ignores the input share one binding; the memory
// budget covers the sum; empty leaves pass through; errors name their block. Every
// composite result is compared with the same filter run on each block alone.
#include "DeformTestUtilities.h"
#include "SkinningTestUtilities.h"
#include "vtkTestControlTranslation.h"

#include "vtkAppendPolyData.h"
#include "vtkCageBuilder.h"
#include "vtkCageDeformation.h"
#include "vtkCellArray.h"
#include "vtkCompositeDataIterator.h"
#include "vtkCompositeDataSet.h"
#include "vtkDataAssembly.h"
#include "vtkDoubleArray.h"
#include "vtkFieldData.h"
#include "vtkIdList.h"
#include "vtkInformation.h"
#include "vtkIntArray.h"
#include "vtkLatticeBuilder.h"
#include "vtkLatticeDeformation.h"
#include "vtkMultiBlockDataSet.h"
#include "vtkPartitionedDataSet.h"
#include "vtkPartitionedDataSetCollection.h"
#include "vtkPointData.h"
#include "vtkRBFDeformation.h"
#include "vtkSelectEnclosedPoints.h"
#include "vtkSkinningDeformation.h"
#include "vtkSkinningWeights.h"
#include "vtkSphereSource.h"
#include "vtkStructuredGrid.h"
#include "vtkWireDeformation.h"

#include <gtest/gtest.h>

#include <functional>
#include <random>

namespace
{
using deformtest::MaxPointDistance;
using deformtest::MessageObserver;

// A small sphere of `resolution`^2 points around `centre` with a point and a cell array.
vtkSmartPointer<vtkPolyData> Ball(const double centre[3], double radius, int resolution = 12)
{
  vtkNew<vtkSphereSource> sphere;
  sphere->SetCenter(centre[0], centre[1], centre[2]);
  sphere->SetRadius(radius);
  sphere->SetThetaResolution(resolution);
  sphere->SetPhiResolution(resolution);
  sphere->SetOutputPointsPrecision(vtkAlgorithm::DOUBLE_PRECISION);
  sphere->Update();
  auto ball = vtkSmartPointer<vtkPolyData>::New();
  ball->DeepCopy(sphere->GetOutput());
  vtkNew<vtkDoubleArray> tag;
  tag->SetName("Tag");
  tag->SetNumberOfTuples(ball->GetNumberOfPoints());
  tag->Fill(centre[0]);
  ball->GetPointData()->AddArray(tag);
  vtkNew<vtkIntArray> cells;
  cells->SetName("CellTag");
  cells->SetNumberOfTuples(ball->GetNumberOfCells());
  cells->Fill(7);
  ball->GetCellData()->AddArray(cells);
  return ball;
}

// `count` balls inside [-0.8, 0.8]^3, one per block.
vtkSmartPointer<vtkMultiBlockDataSet> Balls(int count, int resolution = 12)
{
  auto blocks = vtkSmartPointer<vtkMultiBlockDataSet>::New();
  blocks->SetNumberOfBlocks(count);
  for (int b = 0; b < count; ++b)
  {
    const double centre[3] = { -0.6 + 1.2 * b / std::max(1, count - 1), 0.1 * (b % 3), -0.1 };
    blocks->SetBlock(b, Ball(centre, 0.15, resolution));
    blocks->GetMetaData(b)->Set(vtkCompositeDataSet::NAME(), ("ball " + std::to_string(b)).c_str());
  }
  return blocks;
}

vtkSmartPointer<vtkPolyData> MovedCage(vtkPolyData* cage, double t)
{
  auto moved = vtkSmartPointer<vtkPolyData>::New();
  moved->DeepCopy(cage);
  for (vtkIdType i = 0; i < moved->GetNumberOfPoints(); ++i)
  {
    double p[3];
    moved->GetPoint(i, p);
    // A smooth non-affine motion of the cage vertices.
    moved->GetPoints()->SetPoint(
      i, p[0] + 0.2 * t * p[1] * p[1], p[1] + 0.1 * t * p[0], p[2] * (1 + 0.3 * t) + 0.05 * t);
  }
  return moved;
}

vtkPointSet* LeafOf(vtkDataObject* composite, int block)
{
  return vtkPointSet::SafeDownCast(vtkMultiBlockDataSet::SafeDownCast(composite)->GetBlock(block));
}

// The filter made by `make`, run on `block` alone with the given controls.
vtkSmartPointer<vtkPointSet> Alone(
  const std::function<vtkSmartPointer<vtkDeformationFilter>()>& make, vtkDataObject* block,
  vtkDataObject* rest, vtkDataObject* deformed)
{
  auto filter = make();
  filter->SetInputData(0, block);
  if (rest)
  {
    filter->SetInputData(1, rest);
  }
  if (deformed)
  {
    filter->SetInputData(2, deformed);
  }
  filter->Update();
  auto out = vtkSmartPointer<vtkPointSet>::Take(
    vtkPointSet::SafeDownCast(filter->GetOutputDataObject(0)->NewInstance()));
  out->DeepCopy(filter->GetOutputDataObject(0));
  return out;
}

// Every leaf of `out` equals the same filter run on that block of `in` alone.
void ExpectEqualsBlockByBlock(const std::function<vtkSmartPointer<vtkDeformationFilter>()>& make,
  vtkMultiBlockDataSet* in, vtkDataObject* out, vtkDataObject* rest, vtkDataObject* deformed,
  double tolerance = 0.0)
{
  auto* blocks = vtkMultiBlockDataSet::SafeDownCast(out);
  ASSERT_NE(blocks, nullptr);
  ASSERT_EQ(blocks->GetNumberOfBlocks(), in->GetNumberOfBlocks());
  for (unsigned int b = 0; b < in->GetNumberOfBlocks(); ++b)
  {
    auto* leaf = vtkPointSet::SafeDownCast(blocks->GetBlock(b));
    ASSERT_NE(leaf, nullptr) << "block " << b;
    auto alone = Alone(make, in->GetBlock(b), rest, deformed);
    ASSERT_GT(alone->GetNumberOfPoints(), 0);
    EXPECT_LE(MaxPointDistance(leaf, alone), tolerance) << "block " << b;
  }
}

vtkSmartPointer<vtkDeformationFilter> MeanValueCage()
{
  return vtkSmartPointer<vtkCageDeformation>::New();
}
} // namespace

TEST(CompositeBinding, AnAnimatedCageBindsEachBlockOnce)
{
  auto input = Balls(10);
  auto cage = deformtest::CubeCage();
  vtkNew<vtkCageDeformation> filter;
  filter->SetInputData(0, input);
  filter->SetInputData(1, cage);
  for (int frame = 1; frame <= 5; ++frame)
  {
    auto moved = MovedCage(cage, 0.2 * frame);
    filter->SetInputData(2, moved);
    filter->Update();
    EXPECT_EQ(filter->GetBindCount(), 10) << "frame " << frame;
    ExpectEqualsBlockByBlock(MeanValueCage, input, filter->GetOutputDataObject(0), cage, moved);
  }
  EXPECT_EQ(filter->GetNumberOfBindings(), 10);
  // Every block really moved, and kept its arrays and name.
  auto* out = vtkMultiBlockDataSet::SafeDownCast(filter->GetOutputDataObject(0));
  for (int b = 0; b < 10; ++b)
  {
    EXPECT_GT(MaxPointDistance(LeafOf(out, b), LeafOf(input, b)), 0.01);
    EXPECT_NE(LeafOf(out, b)->GetPointData()->GetArray("Tag"), nullptr);
    EXPECT_NE(LeafOf(out, b)->GetCellData()->GetArray("CellTag"), nullptr);
    EXPECT_STREQ(
      out->GetMetaData(b)->Get(vtkCompositeDataSet::NAME()), ("ball " + std::to_string(b)).c_str());
  }
}

TEST(CompositeBinding, BlocksThatChangeAppearOrVanishBindAlone)
{
  auto input = Balls(6);
  auto cage = deformtest::CubeCage();
  auto moved = MovedCage(cage, 0.5);
  vtkNew<vtkCageDeformation> filter;
  filter->SetInputData(0, input);
  filter->SetInputData(1, cage);
  filter->SetInputData(2, moved);
  filter->Update();
  ASSERT_EQ(filter->GetBindCount(), 6);

  // One block changes shape: it alone binds again.
  const double centre[3] = { 0.3, -0.3, 0.2 };
  input->SetBlock(2, Ball(centre, 0.2, 9));
  filter->Update();
  EXPECT_EQ(filter->GetBindCount(), 7);
  ExpectEqualsBlockByBlock(MeanValueCage, input, filter->GetOutputDataObject(0), cage, moved);

  // A new object with the same content (what a reader makes at each time step) does not.
  auto copy = vtkSmartPointer<vtkPolyData>::New();
  copy->DeepCopy(input->GetBlock(4));
  input->SetBlock(4, copy);
  filter->Update();
  EXPECT_EQ(filter->GetBindCount(), 7);
  ExpectEqualsBlockByBlock(MeanValueCage, input, filter->GetOutputDataObject(0), cage, moved);

  // A block vanishes: nothing binds, its binding is dropped.
  input->SetNumberOfBlocks(5);
  filter->Update();
  EXPECT_EQ(filter->GetBindCount(), 7);
  EXPECT_EQ(filter->GetNumberOfBindings(), 5);
  ExpectEqualsBlockByBlock(MeanValueCage, input, filter->GetOutputDataObject(0), cage, moved);

  // Two blocks appear: they bind, the others do not.
  input->SetNumberOfBlocks(7);
  const double a[3] = { -0.5, 0.5, 0.5 };
  const double b[3] = { 0.5, 0.5, -0.5 };
  input->SetBlock(5, Ball(a, 0.1));
  input->SetBlock(6, Ball(b, 0.1));
  filter->Update();
  EXPECT_EQ(filter->GetBindCount(), 9);
  ExpectEqualsBlockByBlock(MeanValueCage, input, filter->GetOutputDataObject(0), cage, moved);

  // A moved rest cage binds every block again.
  auto rest2 = MovedCage(cage, 0.01);
  filter->SetInputData(1, rest2);
  filter->Update();
  EXPECT_EQ(filter->GetBindCount(), 16);
  ExpectEqualsBlockByBlock(MeanValueCage, input, filter->GetOutputDataObject(0), rest2, moved);
}

TEST(CompositeBinding, EveryCoordinateTypeAndMethodMatchesItsBlocks)
{
  auto input = Balls(4, 10);
  auto cage = deformtest::CubeCage();
  auto moved = MovedCage(cage, 0.7);
  std::vector<int> types = { vtkCageDeformation::MEAN_VALUE, vtkCageDeformation::GREEN };
  if (vtkCageDeformation::HasHarmonicCoordinates())
  {
    types.push_back(vtkCageDeformation::HARMONIC);
  }
  for (int type : types)
  {
    auto make = [type]()
    {
      auto f = vtkSmartPointer<vtkCageDeformation>::New();
      f->SetCoordinates(type);
      f->SetHarmonicEdgeLength(0.2);
      f->ComputeDiagnosticsOn();
      return vtkSmartPointer<vtkDeformationFilter>(f);
    };
    auto filter = make();
    filter->SetInputData(0, input);
    filter->SetInputData(1, cage);
    filter->SetInputData(2, moved);
    filter->Update();
    filter->Update();
    EXPECT_EQ(filter->GetBindCount(), 4) << "coordinates " << type;
    ExpectEqualsBlockByBlock(make, input, filter->GetOutputDataObject(0), cage, moved);
    // The diagnostics are each block's own.
    auto* out = vtkMultiBlockDataSet::SafeDownCast(filter->GetOutputDataObject(0));
    for (int b = 0; b < 4; ++b)
    {
      ASSERT_NE(LeafOf(out, b)->GetPointData()->GetArray("CageWeightSum"), nullptr);
      EXPECT_EQ(LeafOf(out, b)->GetPointData()->GetArray("CageWeightSum")->GetNumberOfTuples(),
        LeafOf(input, b)->GetNumberOfPoints());
    }
  }

  // Wires: a straight wire through the balls, moved up.
  auto wire = vtkSmartPointer<vtkPolyData>::New();
  {
    vtkNew<vtkPoints> points;
    vtkNew<vtkCellArray> lines;
    lines->InsertNextCell(9);
    for (int i = 0; i <= 8; ++i)
    {
      lines->InsertCellPoint(points->InsertNextPoint(-1.0 + 0.25 * i, 0.05, -0.1));
    }
    wire->SetPoints(points);
    wire->SetLines(lines);
  }
  auto lifted = vtkSmartPointer<vtkPolyData>::New();
  lifted->DeepCopy(wire);
  for (vtkIdType i = 0; i < lifted->GetNumberOfPoints(); ++i)
  {
    double p[3];
    lifted->GetPoint(i, p);
    lifted->GetPoints()->SetPoint(i, p[0], p[1] + 0.1 * p[0] * p[0], p[2] + 0.1);
  }
  auto makeWire = []()
  {
    auto f = vtkSmartPointer<vtkWireDeformation>::New();
    f->SetDropoffRadius(0.4);
    return vtkSmartPointer<vtkDeformationFilter>(f);
  };
  auto wires = makeWire();
  wires->SetInputData(0, input);
  wires->SetInputData(1, wire);
  wires->SetInputData(2, lifted);
  wires->Update();
  wires->Update();
  EXPECT_EQ(wires->GetBindCount(), 4);
  ExpectEqualsBlockByBlock(makeWire, input, wires->GetOutputDataObject(0), wire, lifted);

  // Skinning: two bones along z, each block with its own weights.
  auto skinInput = vtkSmartPointer<vtkMultiBlockDataSet>::New();
  skinInput->SetNumberOfBlocks(3);
  for (int b = 0; b < 3; ++b)
  {
    auto cylinder = deformtest::ClosedCylinder(0.5 + 0.1 * b, 4, 11 + b, 12);
    deformtest::AddJointWeights(cylinder, 2.0, 0.2 + 0.1 * b);
    skinInput->SetBlock(b, cylinder);
  }
  auto skeleton = deformtest::TwoBoneSkeleton();
  auto posed = vtkSmartPointer<vtkPolyData>::New();
  posed->DeepCopy(skeleton);
  posed->GetPoints()->SetPoint(2, 1.0, 0, 3.7);
  auto makeSkin = []()
  {
    auto f = vtkSmartPointer<vtkSkinningDeformation>::New();
    f->SetMethod(vtkSkinningDeformation::DUAL_QUATERNION);
    return vtkSmartPointer<vtkDeformationFilter>(f);
  };
  auto skin = makeSkin();
  skin->SetInputData(0, skinInput);
  skin->SetInputData(1, skeleton);
  skin->SetInputData(2, posed);
  skin->Update();
  posed->GetPoints()->SetPoint(2, 1.2, 0.1, 3.6);
  posed->Modified();
  skin->Update();
  EXPECT_EQ(skin->GetBindCount(), 3);
  ExpectEqualsBlockByBlock(makeSkin, skinInput, skin->GetOutputDataObject(0), skeleton, posed);
  // New weights in one block (same points) bind that block again.
  auto* block1 = vtkPolyData::SafeDownCast(skinInput->GetBlock(1));
  auto reweighted = vtkSmartPointer<vtkPolyData>::New();
  reweighted->DeepCopy(block1);
  reweighted->GetPointData()->RemoveArray("SkinningWeights");
  deformtest::AddJointWeights(reweighted, 1.5, 0.3);
  skinInput->SetBlock(1, reweighted);
  skin->Update();
  EXPECT_EQ(skin->GetBindCount(), 4);
  ExpectEqualsBlockByBlock(makeSkin, skinInput, skin->GetOutputDataObject(0), skeleton, posed);
}

TEST(CompositeBinding, AMethodWhoseBindIgnoresTheInputBindsOnceForAllBlocks)
{
  auto input = Balls(10);
  vtkNew<vtkPolyData> centres;
  {
    vtkNew<vtkPoints> points;
    for (double x : { -0.9, 0.9 })
      for (double y : { -0.9, 0.9 })
        for (double z : { -0.9, 0.9 })
          points->InsertNextPoint(x, y, z);
    centres->SetPoints(points);
  }
  auto targets = vtkSmartPointer<vtkPolyData>::New();
  targets->DeepCopy(centres);
  targets->GetPoints()->SetPoint(0, -1.1, -0.8, -0.9);
  auto make = []()
  { return vtkSmartPointer<vtkDeformationFilter>(vtkSmartPointer<vtkRBFDeformation>::New()); };
  auto filter = make();
  filter->SetInputData(0, input);
  filter->SetInputData(1, centres);
  filter->SetInputData(2, targets);
  filter->Update();
  targets->GetPoints()->SetPoint(1, -1.0, -0.9, 1.0);
  targets->Modified();
  filter->Update();
  EXPECT_EQ(filter->GetBindCount(), 1);
  EXPECT_EQ(filter->GetNumberOfBindings(), 1);
  ExpectEqualsBlockByBlock(make, input, filter->GetOutputDataObject(0), centres, targets);

  // Lattices too.
  vtkNew<vtkLatticeBuilder> builder;
  builder->SetInputData(input);
  builder->SetResolution(4, 4, 4);
  builder->Update();
  auto lattice = vtkSmartPointer<vtkStructuredGrid>::New();
  lattice->DeepCopy(builder->GetOutput());
  auto bent = vtkSmartPointer<vtkStructuredGrid>::New();
  bent->DeepCopy(lattice);
  for (vtkIdType i = 0; i < bent->GetNumberOfPoints(); ++i)
  {
    double p[3];
    bent->GetPoint(i, p);
    bent->GetPoints()->SetPoint(i, p[0], p[1] + 0.3 * p[0] * p[0], p[2]);
  }
  auto makeLattice = []()
  { return vtkSmartPointer<vtkDeformationFilter>(vtkSmartPointer<vtkLatticeDeformation>::New()); };
  auto ffd = makeLattice();
  ffd->SetInputData(0, input);
  ffd->SetInputData(1, lattice);
  ffd->SetInputData(2, bent);
  ffd->Update();
  EXPECT_LE(ffd->GetBindCount(), 1);
  ExpectEqualsBlockByBlock(makeLattice, input, ffd->GetOutputDataObject(0), lattice, bent);
}

TEST(CompositeBinding, TheMemoryBudgetCoversEveryBlock)
{
  auto input = Balls(6, 20); // 6 x 362 points, 8 float coordinates each: 11.6 KiB a block
  auto cage = deformtest::CubeCage();
  auto moved = MovedCage(cage, 0.4);
  const double block = 362.0 * 8 * 4;
  vtkNew<vtkCageDeformation> filter;
  filter->SetMemoryBudget(3.5 * block / (1024.0 * 1024.0)); // room for three blocks
  filter->TransformNormalsOff(); // the coefficients only (normals would store gradients too)
  filter->SetInputData(0, input);
  filter->SetInputData(1, cage);
  filter->SetInputData(2, moved);
  vtkNew<MessageObserver> messages;
  messages->Watch(filter);
  filter->Update();
  EXPECT_TRUE(messages->Errors.empty());
  EXPECT_EQ(messages->Warnings.size(), 3u) << "three blocks over the budget";
  EXPECT_LE(filter->GetBindingMemorySize(), 3.5 * block);
  EXPECT_GE(filter->GetBindingMemorySize(), 3.0 * block);
  auto make = []()
  { return vtkSmartPointer<vtkDeformationFilter>(vtkSmartPointer<vtkCageDeformation>::New()); };
  ExpectEqualsBlockByBlock(make, input, filter->GetOutputDataObject(0), cage, moved, 1e-6);
}

TEST(CompositeBinding, AMethodWithOneBindingRebindsEveryBlock)
{
  // vtkTestControlTranslation keeps no per-block binding: correct, but binding each time.
  auto input = Balls(3);
  vtkNew<vtkPolyData> rest;
  vtkNew<vtkPoints> p0;
  p0->InsertNextPoint(0, 0, 0);
  rest->SetPoints(p0);
  vtkNew<vtkPolyData> deformed;
  vtkNew<vtkPoints> p1;
  p1->InsertNextPoint(0.5, 0, 0);
  deformed->SetPoints(p1);
  vtkNew<vtkTestControlTranslation> filter;
  filter->SetInputData(0, input);
  filter->SetInputData(1, rest);
  filter->SetInputData(2, deformed);
  filter->Update();
  EXPECT_EQ(filter->GetBindCount(), 3);
  auto* out = vtkMultiBlockDataSet::SafeDownCast(filter->GetOutputDataObject(0));
  for (int b = 0; b < 3; ++b)
  {
    ASSERT_EQ(LeafOf(out, b)->GetNumberOfPoints(), LeafOf(input, b)->GetNumberOfPoints());
    double x[3], y[3];
    LeafOf(out, b)->GetPoint(5, x);
    LeafOf(input, b)->GetPoint(5, y);
    EXPECT_NEAR(x[0] - y[0], 0.5, 1e-12);
  }
}

TEST(CompositeBinding, EmptyLeavesPassAndErrorsNameTheirBlock)
{
  // A partitioned dataset collection: named partitioned datasets, one with an empty
  // partition and one with a null one.
  vtkNew<vtkPartitionedDataSetCollection> input;
  const double c0[3] = { 0, 0, 0 };
  const double c1[3] = { 0.4, 0, 0 };
  vtkNew<vtkPartitionedDataSet> first;
  first->SetNumberOfPartitions(2);
  first->SetPartition(0, Ball(c0, 0.2));
  first->SetPartition(1, vtkSmartPointer<vtkPolyData>::New()); // empty
  vtkNew<vtkPartitionedDataSet> second;
  second->SetNumberOfPartitions(2);
  second->SetPartition(0, Ball(c1, 0.2));
  input->SetPartitionedDataSet(0, first);
  input->SetPartitionedDataSet(1, second);
  input->GetMetaData(0u)->Set(vtkCompositeDataSet::NAME(), "hull");
  input->GetMetaData(1u)->Set(vtkCompositeDataSet::NAME(), "wing");
  auto cage = deformtest::CubeCage();
  auto moved = MovedCage(cage, 0.3);
  vtkNew<vtkCageDeformation> filter;
  filter->SetInputData(0, input);
  filter->SetInputData(1, cage);
  filter->SetInputData(2, moved);
  vtkNew<MessageObserver> messages;
  messages->Watch(filter);
  filter->Update();
  EXPECT_TRUE(messages->Errors.empty()) << messages->Errors[0];
  EXPECT_TRUE(messages->Warnings.empty());
  auto* out = vtkPartitionedDataSetCollection::SafeDownCast(filter->GetOutputDataObject(0));
  ASSERT_NE(out, nullptr);
  EXPECT_EQ(filter->GetBindCount(), 2) << "the empty partition binds nothing";
  ASSERT_EQ(out->GetNumberOfPartitionedDataSets(), 2u);
  EXPECT_STREQ(out->GetMetaData(1u)->Get(vtkCompositeDataSet::NAME()), "wing");
  auto* wing = vtkPointSet::SafeDownCast(out->GetPartition(1, 0));
  ASSERT_NE(wing, nullptr);
  EXPECT_EQ(wing->GetNumberOfPoints(),
    vtkPointSet::SafeDownCast(second->GetPartition(0))->GetNumberOfPoints());
  auto* empty = vtkPointSet::SafeDownCast(out->GetPartition(0, 1));
  ASSERT_NE(empty, nullptr);
  EXPECT_EQ(empty->GetNumberOfPoints(), 0);

  // A block with a NaN point: the error names it, and the whole output is empty.
  auto bad = Ball(c1, 0.2);
  bad->GetPoints()->SetPoint(3, std::nan(""), 0, 0);
  second->SetPartition(0, bad);
  input->Modified();
  messages->Clear();
  filter->Update();
  ASSERT_EQ(messages->Errors.size(), 1u);
  EXPECT_NE(messages->Errors[0].find("'wing'"), std::string::npos) << messages->Errors[0];
  EXPECT_NE(messages->Errors[0].find("non-finite"), std::string::npos) << messages->Errors[0];
  out = vtkPartitionedDataSetCollection::SafeDownCast(filter->GetOutputDataObject(0));
  EXPECT_EQ(out->GetNumberOfPartitionedDataSets(), 0u);

  // Fixed: it works again.
  second->SetPartition(0, Ball(c1, 0.2));
  input->Modified();
  messages->Clear();
  filter->Update();
  EXPECT_TRUE(messages->Errors.empty());
  out = vtkPartitionedDataSetCollection::SafeDownCast(filter->GetOutputDataObject(0));
  EXPECT_EQ(out->GetNumberOfPartitionedDataSets(), 2u);
}

TEST(CompositeBinding, ConstraintArrayCentresComeFromEveryBlock)
{
  // One mesh with pinned and handle points, deformed whole and split into blocks (with
  // the points the blocks share duplicated, as pieces have them): the same result.
  vtkNew<vtkSphereSource> sphere;
  sphere->SetThetaResolution(24);
  sphere->SetPhiResolution(16);
  sphere->SetOutputPointsPrecision(vtkAlgorithm::DOUBLE_PRECISION);
  sphere->Update();
  auto whole = vtkSmartPointer<vtkPolyData>::New();
  whole->DeepCopy(sphere->GetOutput());
  vtkNew<vtkIntArray> marks;
  marks->SetName("Marks");
  marks->SetNumberOfTuples(whole->GetNumberOfPoints());
  for (vtkIdType i = 0; i < whole->GetNumberOfPoints(); ++i)
  {
    double x[3];
    whole->GetPoint(i, x);
    marks->SetValue(i, x[2] > 0.4 ? 2 : (x[2] < -0.4 ? 1 : 0));
  }
  whole->GetPointData()->AddArray(marks);
  // Two halves by x (each with every point, so shared points are duplicated).
  auto half = [&](bool positive)
  {
    auto part = vtkSmartPointer<vtkPolyData>::New();
    vtkNew<vtkPoints> points;
    points->SetDataTypeToDouble();
    vtkNew<vtkIntArray> m;
    m->SetName("Marks");
    for (vtkIdType i = 0; i < whole->GetNumberOfPoints(); ++i)
    {
      double x[3];
      whole->GetPoint(i, x);
      if ((x[0] >= 0) == positive || std::abs(x[0]) < 0.1)
      {
        points->InsertNextPoint(x);
        m->InsertNextValue(marks->GetValue(i));
      }
    }
    part->SetPoints(points);
    part->GetPointData()->AddArray(m);
    return part;
  };
  vtkNew<vtkMultiBlockDataSet> split;
  split->SetNumberOfBlocks(2);
  split->SetBlock(0, half(false));
  split->SetBlock(1, half(true));

  auto run = [](vtkDataObject* input)
  {
    vtkNew<vtkRBFDeformation> rbf;
    rbf->SetConstraintArray("Marks");
    rbf->SetHandleTranslation(0.1, 0.2, 0.3);
    rbf->SetInputData(0, input);
    rbf->Update();
    EXPECT_EQ(rbf->GetBindCount(), 1);
    vtkSmartPointer<vtkDataObject> out =
      vtkSmartPointer<vtkDataObject>::Take(rbf->GetOutputDataObject(0)->NewInstance());
    out->DeepCopy(rbf->GetOutputDataObject(0));
    return out;
  };
  vtkSmartPointer<vtkDataObject> wholeResult = run(whole);
  vtkSmartPointer<vtkDataObject> splitResult = run(split);
  auto* wholeOut = vtkPointSet::SafeDownCast(wholeResult);
  auto* splitOut = vtkMultiBlockDataSet::SafeDownCast(splitResult);
  ASSERT_NE(splitOut, nullptr);
  ASSERT_NE(wholeOut, nullptr);
  ASSERT_EQ(wholeOut->GetNumberOfPoints(), whole->GetNumberOfPoints());
  // Pair the split points with the whole mesh's by position.
  double worst = 0;
  vtkIdType compared = 0;
  for (int b = 0; b < 2; ++b)
  {
    auto* in = LeafOf(split, b);
    auto* out = LeafOf(splitOut, b);
    ASSERT_EQ(out->GetNumberOfPoints(), in->GetNumberOfPoints());
    for (vtkIdType i = 0; i < in->GetNumberOfPoints(); ++i)
    {
      double x[3];
      in->GetPoint(i, x);
      for (vtkIdType j = 0; j < whole->GetNumberOfPoints(); ++j)
      {
        double y[3];
        whole->GetPoint(j, y);
        if (x[0] == y[0] && x[1] == y[1] && x[2] == y[2])
        {
          double a[3], c[3];
          out->GetPoint(i, a);
          wholeOut->GetPoint(j, c);
          worst = std::max(worst,
            std::max({ std::abs(a[0] - c[0]), std::abs(a[1] - c[1]), std::abs(a[2] - c[2]) }));
          ++compared;
          break;
        }
      }
    }
  }
  EXPECT_GT(compared, whole->GetNumberOfPoints());
  EXPECT_LT(worst, 1e-12);
  // The handle moved by the translation.
  double top[3];
  double topIn[3];
  vtkIdType handle = -1;
  for (vtkIdType i = 0; i < whole->GetNumberOfPoints() && handle < 0; ++i)
  {
    handle = marks->GetValue(i) == 2 ? i : -1;
  }
  ASSERT_GE(handle, 0);
  wholeOut->GetPoint(handle, top);
  whole->GetPoint(handle, topIn);
  EXPECT_NEAR(top[2] - topIn[2], 0.3, 1e-9);
}

TEST(CompositeBinding, CageBuilderBuildsOneCageAroundEveryBlock)
{
  if (!vtkCageBuilder::HasCGAL())
  {
    GTEST_SKIP() << "built without CGAL";
  }
  const double a[3] = { -0.4, 0, 0 };
  const double b[3] = { 0.4, 0.1, 0 };
  vtkNew<vtkMultiBlockDataSet> blocks;
  blocks->SetNumberOfBlocks(2);
  blocks->SetBlock(0, Ball(a, 0.3, 16));
  blocks->SetBlock(1, Ball(b, 0.25, 16));
  vtkNew<vtkAppendPolyData> append;
  append->AddInputData(vtkPolyData::SafeDownCast(blocks->GetBlock(0)));
  append->AddInputData(vtkPolyData::SafeDownCast(blocks->GetBlock(1)));
  append->Update();
  auto build = [](vtkDataObject* input)
  {
    vtkNew<vtkCageBuilder> builder;
    builder->SetInputData(input);
    builder->SetTargetNumberOfVertices(80);
    builder->Update();
    auto cage = vtkSmartPointer<vtkPolyData>::New();
    cage->DeepCopy(builder->GetOutput());
    return cage;
  };
  auto fromBlocks = build(blocks);
  auto fromOne = build(append->GetOutput());
  ASSERT_GT(fromBlocks->GetNumberOfPoints(), 3);
  EXPECT_EQ(fromBlocks->GetNumberOfPolys(), fromOne->GetNumberOfPolys());
  EXPECT_EQ(MaxPointDistance(fromBlocks, fromOne), 0.0) << "the cage of the blocks appended";
  // Every point of both blocks is inside it.
  for (int k = 0; k < 2; ++k)
  {
    vtkNew<vtkSelectEnclosedPoints> inside;
    inside->SetInputData(blocks->GetBlock(k));
    inside->SetSurfaceData(fromBlocks);
    inside->Update();
    vtkIdType outside = 0;
    for (vtkIdType i = 0; i < LeafOf(blocks, k)->GetNumberOfPoints(); ++i)
    {
      outside += inside->IsInside(i) ? 0 : 1;
    }
    EXPECT_EQ(outside, 0) << "block " << k;
  }
}

TEST(CompositeBinding, SkinningWeightsSolveOnceOnTheWholeOfTheBlocks)
{
  if (!vtkSkinningWeights::HasTetGen())
  {
    GTEST_SKIP() << "built without TetGen";
  }
  // A closed cylinder and the same cylinder cut into two blocks by z (the cells of each
  // half, with all points): one domain, so the same weights at the same points.
  auto cylinder = deformtest::ClosedCylinder(0.5, 4, 17, 12);
  auto handles = deformtest::TwoBoneSkeleton();
  auto half = [&](bool top)
  {
    auto part = vtkSmartPointer<vtkPolyData>::New();
    part->SetPoints(cylinder->GetPoints());
    vtkNew<vtkCellArray> polys;
    vtkNew<vtkIdList> ids;
    for (vtkIdType c = 0; c < cylinder->GetNumberOfCells(); ++c)
    {
      cylinder->GetCellPoints(c, ids);
      double centre = 0;
      for (vtkIdType k = 0; k < ids->GetNumberOfIds(); ++k)
      {
        centre += cylinder->GetPoint(ids->GetId(k))[2] / ids->GetNumberOfIds();
      }
      if ((centre > 2.0) == top)
      {
        polys->InsertNextCell(ids);
      }
    }
    part->SetPolys(polys);
    return part;
  };
  vtkNew<vtkMultiBlockDataSet> blocks;
  blocks->SetNumberOfBlocks(2);
  blocks->SetBlock(0, half(false));
  blocks->SetBlock(1, half(true));
  auto solve = [&](vtkDataObject* input)
  {
    vtkNew<vtkSkinningWeights> weights;
    weights->SetInputData(0, input);
    weights->SetInputData(1, handles);
    weights->SetEdgeLength(0.1);
    vtkNew<MessageObserver> messages;
    messages->Watch(weights);
    weights->Update();
    EXPECT_TRUE(messages->Errors.empty()) << (messages->Errors.empty() ? "" : messages->Errors[0]);
    auto out = vtk::TakeSmartPointer(weights->GetOutputDataObject(0)->NewInstance());
    out->DeepCopy(weights->GetOutputDataObject(0));
    return out;
  };
  vtkSmartPointer<vtkDataObject> wholeOutput = solve(cylinder);
  vtkSmartPointer<vtkDataObject> splitOutput = solve(blocks);
  auto* whole = vtkPointSet::SafeDownCast(wholeOutput);
  auto* split = vtkMultiBlockDataSet::SafeDownCast(splitOutput);
  ASSERT_NE(whole, nullptr);
  ASSERT_NE(split, nullptr);
  vtkDataArray* reference = whole->GetPointData()->GetArray("SkinningWeights");
  ASSERT_NE(reference, nullptr);
  for (int k = 0; k < 2; ++k)
  {
    auto* leaf = LeafOf(split, k);
    ASSERT_NE(leaf, nullptr);
    vtkDataArray* w = leaf->GetPointData()->GetArray("SkinningWeights");
    ASSERT_NE(w, nullptr) << "block " << k;
    ASSERT_EQ(w->GetNumberOfTuples(), cylinder->GetNumberOfPoints());
    ASSERT_EQ(reference->GetNumberOfTuples(), cylinder->GetNumberOfPoints());
    double worst = 0;
    for (vtkIdType i = 0; i < w->GetNumberOfTuples(); ++i)
    {
      for (int j = 0; j < 2; ++j)
      {
        worst = std::max(worst, std::abs(w->GetComponent(i, j) - reference->GetComponent(i, j)));
      }
    }
    EXPECT_LT(worst, 1e-10) << "block " << k;
    EXPECT_NE(leaf->GetFieldData()->GetArray("SkinningWeightsTetrahedra"), nullptr);
  }
}
