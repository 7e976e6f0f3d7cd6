#include "CageBuilder.h"

#include "CageGeometry.h"

#include <CGAL/AABB_face_graph_triangle_primitive.h>
#include <CGAL/AABB_traits.h>
#include <CGAL/AABB_tree.h>
#include <CGAL/Exact_predicates_inexact_constructions_kernel.h>
#include <CGAL/Polygon_mesh_processing/manifoldness.h>
#include <CGAL/Polygon_mesh_processing/self_intersections.h>
#include <CGAL/Side_of_triangle_mesh.h>
#include <CGAL/Surface_mesh.h>
#include <CGAL/Surface_mesh_simplification/Edge_collapse_visitor_base.h>
#include <CGAL/Surface_mesh_simplification/Policies/Edge_collapse/LindstromTurk_cost.h>
#include <CGAL/Surface_mesh_simplification/Policies/Edge_collapse/LindstromTurk_placement.h>
#include <CGAL/Surface_mesh_simplification/edge_collapse.h>
#include <CGAL/alpha_wrap_3.h>

#include <Eigen/Eigenvalues>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <limits>
#include <sstream>
#include <unordered_set>
#include <utility>

namespace
{
using Kernel = CGAL::Exact_predicates_inexact_constructions_kernel;
using Point = Kernel::Point_3;
using Mesh = CGAL::Surface_mesh<Point>;
using VertexIndex = Mesh::Vertex_index;
using FaceIndex = Mesh::Face_index;
namespace SMS = CGAL::Surface_mesh_simplification;
namespace PMP = CGAL::Polygon_mesh_processing;
using Vec = Eigen::Vector3d;
using Triangle = std::array<Vec, 3>;

Vec ToEigen(const Point& p)
{
  return Vec(p.x(), p.y(), p.z());
}

// Solid angle of the triangle (a, b, c) seen from the origin (Van Oosterom and Strackee).
double SolidAngle(const Vec& a, const Vec& b, const Vec& c)
{
  const double la = a.norm(), lb = b.norm(), lc = c.norm();
  const double num = a.dot(b.cross(c));
  const double den = la * lb * lc + a.dot(b) * lc + a.dot(c) * lb + b.dot(c) * la;
  return 2.0 * std::atan2(num, den);
}

// The input points thinned to one representative per small cell, bucketed in a coarser
// uniform grid for box queries. A representative stands for every point within Radius of it.
class PointGrid
{
public:
  void Build(const Eigen::MatrixX3d& points, double radius)
  {
    this->Lo = points.colwise().minCoeff().transpose();
    const Vec hi = points.colwise().maxCoeff().transpose();
    // Thinning cells of edge radius / sqrt(3): any point is within `radius` of the first
    // point of its cell.
    const double cell = radius / std::sqrt(3.0);
    this->Radius = 0.0;
    this->Reps.clear();
    if (cell > 0)
    {
      struct CellHash
      {
        std::size_t operator()(const std::array<std::int64_t, 3>& c) const
        {
          return std::hash<std::int64_t>()(c[0] * 73856093 ^ c[1] * 19349663 ^ c[2] * 83492791);
        }
      };
      std::unordered_set<std::array<std::int64_t, 3>, CellHash> seen;
      seen.reserve(static_cast<std::size_t>(points.rows()));
      for (Eigen::Index i = 0; i < points.rows(); ++i)
      {
        const Vec q = (points.row(i).transpose() - this->Lo) / cell;
        const std::array<std::int64_t, 3> key = { static_cast<std::int64_t>(q.x()),
          static_cast<std::int64_t>(q.y()), static_cast<std::int64_t>(q.z()) };
        if (seen.insert(key).second)
        {
          this->Reps.push_back(points.row(i).transpose());
        }
      }
      this->Radius = radius;
    }
    else
    {
      for (Eigen::Index i = 0; i < points.rows(); ++i)
      {
        this->Reps.push_back(points.row(i).transpose());
      }
    }
    // Query grid: about 8 representatives a cell, at most 128 cells an axis.
    const Vec extent = (hi - this->Lo).cwiseMax(1e-300);
    const double volume = std::max(extent.prod(), 1e-300);
    double h = std::cbrt(volume * 8.0 / std::max<std::size_t>(this->Reps.size(), 1));
    h = std::max(h, extent.maxCoeff() / 128.0);
    for (int a = 0; a < 3; ++a)
    {
      this->Size[a] = std::max(1, std::min(128, static_cast<int>(std::ceil(extent[a] / h))));
      this->Spacing[a] = extent[a] / this->Size[a];
    }
    const std::size_t cells =
      static_cast<std::size_t>(this->Size[0]) * this->Size[1] * this->Size[2];
    this->Start.assign(cells + 1, 0);
    std::vector<std::size_t> cellOf(this->Reps.size());
    for (std::size_t i = 0; i < this->Reps.size(); ++i)
    {
      cellOf[i] = this->CellIndex(this->Reps[i]);
      ++this->Start[cellOf[i] + 1];
    }
    for (std::size_t c = 0; c < cells; ++c)
    {
      this->Start[c + 1] += this->Start[c];
    }
    this->Items.resize(this->Reps.size());
    std::vector<std::size_t> fill(this->Start.begin(), this->Start.end() - 1);
    for (std::size_t i = 0; i < this->Reps.size(); ++i)
    {
      this->Items[fill[cellOf[i]]++] = static_cast<int>(i);
    }
  }

  // Calls f(point) for the representatives in the box [lo, hi] (and a few near it) until f
  // returns false; returns whether it went through all of them.
  template <typename F>
  bool ForEachIn(const Vec& lo, const Vec& hi, F&& f) const
  {
    int a[3], b[3];
    for (int k = 0; k < 3; ++k)
    {
      a[k] = this->Clamp(k, (lo[k] - this->Lo[k]) / this->Spacing[k]);
      b[k] = this->Clamp(k, (hi[k] - this->Lo[k]) / this->Spacing[k]);
    }
    for (int z = a[2]; z <= b[2]; ++z)
    {
      for (int y = a[1]; y <= b[1]; ++y)
      {
        for (int x = a[0]; x <= b[0]; ++x)
        {
          const std::size_t c =
            (static_cast<std::size_t>(z) * this->Size[1] + y) * this->Size[0] + x;
          for (std::size_t j = this->Start[c]; j < this->Start[c + 1]; ++j)
          {
            const Vec& p = this->Reps[this->Items[j]];
            if ((p.array() >= lo.array()).all() && (p.array() <= hi.array()).all() && !f(p))
            {
              return false;
            }
          }
        }
      }
    }
    return true;
  }

  std::size_t NumberOfRepresentatives() const { return this->Reps.size(); }
  double RepresentativeRadius() const { return this->Radius; }

private:
  int Clamp(int axis, double q) const
  {
    if (!(q > 0))
    {
      return 0;
    }
    if (q >= this->Size[axis] - 1)
    {
      return this->Size[axis] - 1; // also for a huge q, which would overflow an int
    }
    return static_cast<int>(q);
  }
  std::size_t CellIndex(const Vec& p) const
  {
    int c[3];
    for (int k = 0; k < 3; ++k)
    {
      c[k] = this->Clamp(k, (p[k] - this->Lo[k]) / this->Spacing[k]);
    }
    return (static_cast<std::size_t>(c[2]) * this->Size[1] + c[1]) * this->Size[0] + c[0];
  }

  Vec Lo = Vec::Zero();
  Vec Spacing = Vec::Ones();
  int Size[3] = { 1, 1, 1 };
  double Radius = 0.0;
  std::vector<Vec> Reps;
  std::vector<std::size_t> Start;
  std::vector<int> Items;
};

// The test every move of the cage (a collapse, a smoothing step) must pass: the faces that
// change go from OldStar to NewStar (NewStar[i] replaces OldStar[Pairs[i]]).
struct MoveChecker
{
  const PointGrid* Grid = nullptr;
  double Clearance = 0.0; // for representatives: the required clearance + their radius
  double MinArea2 = 0.0;  // squared doubled area below which a new face is degenerate

  bool Accept(const std::vector<Triangle>& oldStar, const std::vector<Triangle>& newStar,
    const std::vector<int>& pairs, const std::function<bool()>& noIntersection) const
  {
    for (std::size_t i = 0; i < newStar.size(); ++i)
    {
      const Triangle& t = newStar[i];
      const Vec n = (t[1] - t[0]).cross(t[2] - t[0]);
      if (n.squaredNorm() <= this->MinArea2)
      {
        return false;
      }
      const Triangle& o = oldStar[pairs[i]];
      if (n.dot((o[1] - o[0]).cross(o[2] - o[0])) <= 0)
      {
        return false; // the face flips (or turns by 90 degrees or more)
      }
    }
    if (!noIntersection())
    {
      return false;
    }
    Vec lo = Vec::Constant(std::numeric_limits<double>::max());
    Vec hi = -lo;
    for (const auto* star : { &oldStar, &newStar })
    {
      for (const Triangle& t : *star)
      {
        for (const Vec& p : t)
        {
          lo = lo.cwiseMin(p);
          hi = hi.cwiseMax(p);
        }
      }
    }
    const double c2 = this->Clearance * this->Clearance;
    const Vec pad = Vec::Constant(this->Clearance);
    return this->Grid->ForEachIn(lo - pad, hi + pad,
      [&](const Vec& x)
      {
        for (const Triangle& t : newStar)
        {
          if (deform::PointTriangleDistance2(x, t[0], t[1], t[2]) < c2)
          {
            return false;
          }
        }
        // The swept region (old star and reversed new star, a closed surface) lies within the
        // stars' bounding box; a point inside it would change side of the cage.
        if ((x.array() >= lo.array()).all() && (x.array() <= hi.array()).all())
        {
          double omega = 0.0;
          for (const Triangle& t : oldStar)
          {
            omega += SolidAngle(t[0] - x, t[1] - x, t[2] - x);
          }
          for (const Triangle& t : newStar)
          {
            omega -= SolidAngle(t[0] - x, t[1] - x, t[2] - x);
          }
          if (std::abs(omega) > 2.0 * M_PI) // winding number beyond 1/2
          {
            return false;
          }
        }
        return true;
      });
  }
};

Triangle FaceTriangle(const Mesh& mesh, FaceIndex f, VertexIndex moved, const Vec* to,
  VertexIndex moved2 = VertexIndex())
{
  Triangle t;
  int k = 0;
  for (VertexIndex v : CGAL::vertices_around_face(mesh.halfedge(f), mesh))
  {
    t[k++] = (to && (v == moved || v == moved2)) ? *to : ToEigen(mesh.point(v));
  }
  return t;
}

using FaceIds = std::array<VertexIndex, 3>;

FaceIds FaceVertices(
  const Mesh& mesh, FaceIndex f, VertexIndex from = VertexIndex(), VertexIndex to = VertexIndex())
{
  FaceIds ids;
  int k = 0;
  for (VertexIndex v : CGAL::vertices_around_face(mesh.halfedge(f), mesh))
  {
    ids[k++] = v == from ? to : v;
  }
  return ids;
}

Point ToPoint(const Vec& p)
{
  return Point(p.x(), p.y(), p.z());
}

// Whether two triangles intersect anywhere but at the vertices or edge they share (exact
// predicates). Two triangles with one vertex in common meet elsewhere only if an edge of one
// crosses the other; with an edge in common, only if they fold onto each other.
bool Intersect(const FaceIds& ai, const Triangle& a, const FaceIds& bi, const Triangle& b)
{
  int shared = 0;
  int sa[3], sb[3];
  for (int i = 0; i < 3; ++i)
  {
    for (int j = 0; j < 3; ++j)
    {
      if (ai[i] == bi[j])
      {
        sa[shared] = i;
        sb[shared] = j;
        ++shared;
      }
    }
  }
  const Kernel::Triangle_3 ta(ToPoint(a[0]), ToPoint(a[1]), ToPoint(a[2]));
  const Kernel::Triangle_3 tb(ToPoint(b[0]), ToPoint(b[1]), ToPoint(b[2]));
  if (shared == 0)
  {
    return CGAL::do_intersect(ta, tb);
  }
  if (shared == 1)
  {
    const Kernel::Segment_3 oa(ToPoint(a[(sa[0] + 1) % 3]), ToPoint(a[(sa[0] + 2) % 3]));
    const Kernel::Segment_3 ob(ToPoint(b[(sb[0] + 1) % 3]), ToPoint(b[(sb[0] + 2) % 3]));
    return CGAL::do_intersect(oa, tb) || CGAL::do_intersect(ob, ta);
  }
  if (shared == 2)
  {
    const Vec& p = a[sa[0]];
    const Vec& q = a[sa[1]];
    const Vec& c = a[3 - sa[0] - sa[1]];
    const Vec& d = b[3 - sb[0] - sb[1]];
    if (CGAL::orientation(ToPoint(p), ToPoint(q), ToPoint(c), ToPoint(d)) != CGAL::COPLANAR)
    {
      return false;
    }
    return (c - p).cross(q - p).dot((d - p).cross(q - p)) > 0; // folded onto each other
  }
  return true; // the same face twice
}

// The cage's faces in a uniform grid over the wrap's bounding box, for the self-intersection
// test of each move. A changed face is inserted again where it now lies; entries where it no
// longer is stay (they only cost a test), removed faces are skipped.
class FaceGrid
{
public:
  FaceGrid(const Mesh& mesh, int cells)
    : Surface(mesh)
  {
    this->Lo = Vec::Constant(std::numeric_limits<double>::max());
    Vec hi = -this->Lo;
    for (VertexIndex v : mesh.vertices())
    {
      this->Lo = this->Lo.cwiseMin(ToEigen(mesh.point(v)));
      hi = hi.cwiseMax(ToEigen(mesh.point(v)));
    }
    this->N = cells;
    this->Spacing = ((hi - this->Lo) / cells).cwiseMax(1e-300);
    this->Cells.resize(static_cast<std::size_t>(cells) * cells * cells);
    this->Stamp.assign(mesh.num_faces(), 0);
    for (FaceIndex f : mesh.faces())
    {
      this->Insert(f);
    }
  }

  void Insert(FaceIndex f)
  {
    Vec lo, hi;
    this->Bounds(FaceTriangle(this->Surface, f, VertexIndex(), nullptr), lo, hi);
    this->ForEachCell(lo, hi, [&](std::vector<FaceIndex>& cell) { cell.push_back(f); });
  }

  // Calls f(face) once for each live face listed in the cells of [lo, hi]; stops when f
  // returns false and returns false then.
  template <typename F>
  bool ForEachNear(const Vec& lo, const Vec& hi, F&& f)
  {
    ++this->Visit;
    bool go = true;
    this->ForEachCell(lo, hi,
      [&](std::vector<FaceIndex>& cell)
      {
        for (FaceIndex g : cell)
        {
          if (!go || this->Surface.is_removed(g) || this->Stamp[g.idx()] == this->Visit)
          {
            continue;
          }
          this->Stamp[g.idx()] = this->Visit;
          go = f(g);
        }
      });
    return go;
  }

  static void Bounds(const Triangle& t, Vec& lo, Vec& hi)
  {
    lo = t[0].cwiseMin(t[1]).cwiseMin(t[2]);
    hi = t[0].cwiseMax(t[1]).cwiseMax(t[2]);
  }

private:
  int Cell(int axis, double x) const
  {
    const double q = (x - this->Lo[axis]) / this->Spacing[axis];
    if (!(q > 0))
    {
      return 0;
    }
    return q >= this->N - 1 ? this->N - 1 : static_cast<int>(q);
  }
  template <typename F>
  void ForEachCell(const Vec& lo, const Vec& hi, F&& f)
  {
    const int a0 = this->Cell(0, lo[0]), a1 = this->Cell(1, lo[1]), a2 = this->Cell(2, lo[2]);
    const int b0 = this->Cell(0, hi[0]), b1 = this->Cell(1, hi[1]), b2 = this->Cell(2, hi[2]);
    for (int z = a2; z <= b2; ++z)
      for (int y = a1; y <= b1; ++y)
        for (int x = a0; x <= b0; ++x)
          f(this->Cells[(static_cast<std::size_t>(z) * this->N + y) * this->N + x]);
  }

  const Mesh& Surface;
  Vec Lo, Spacing;
  int N = 1;
  std::vector<std::vector<FaceIndex>> Cells;
  std::vector<unsigned> Stamp;
  unsigned Visit = 0;
};

// Whether the new faces (ids and triangles) would intersect each other or a face of the
// cage other than the ones they replace (`replaced`).
bool CreatesIntersection(FaceGrid& grid, const Mesh& mesh, const std::vector<FaceIndex>& replaced,
  const std::vector<FaceIds>& ids, const std::vector<Triangle>& tris)
{
  for (std::size_t i = 0; i < tris.size(); ++i)
  {
    for (std::size_t j = i + 1; j < tris.size(); ++j)
    {
      if (Intersect(ids[i], tris[i], ids[j], tris[j]))
      {
        return true;
      }
    }
  }
  for (std::size_t i = 0; i < tris.size(); ++i)
  {
    Vec lo, hi;
    FaceGrid::Bounds(tris[i], lo, hi);
    const bool clear = grid.ForEachNear(lo, hi,
      [&](FaceIndex g)
      {
        if (std::find(replaced.begin(), replaced.end(), g) != replaced.end())
        {
          return true;
        }
        return !Intersect(
          ids[i], tris[i], FaceVertices(mesh, g), FaceTriangle(mesh, g, VertexIndex(), nullptr));
      });
    if (!clear)
    {
      return true;
    }
  }
  return false;
}

// State shared by the placement and the visitor of one simplification run.
struct Simplification
{
  const Mesh* Surface = nullptr;
  const MoveChecker* Checker = nullptr;
  FaceGrid* Faces = nullptr;
  std::size_t Target = 0;
  bool Selected = false; // the next placement query is the collapse of a selected edge
  bool Aborted = false;
  std::size_t Collapses = 0;
  std::size_t InitialVertices = 0;
  const std::function<bool(double)>* Progress = nullptr;
  double ProgressFrom = 0.0, ProgressTo = 1.0;

  bool AcceptCollapse(VertexIndex v0, VertexIndex v1, const Vec& p) const
  {
    const Mesh& m = *this->Surface;
    std::vector<FaceIndex> faces;
    for (VertexIndex v : { v0, v1 })
    {
      for (FaceIndex f : CGAL::faces_around_target(m.halfedge(v), m))
      {
        if (f != Mesh::null_face() && std::find(faces.begin(), faces.end(), f) == faces.end())
        {
          faces.push_back(f);
        }
      }
    }
    std::vector<Triangle> oldStar, newStar;
    std::vector<FaceIds> newIds;
    std::vector<int> pairs;
    for (FaceIndex f : faces)
    {
      oldStar.push_back(FaceTriangle(m, f, v0, nullptr));
      bool has0 = false, has1 = false;
      for (VertexIndex v : CGAL::vertices_around_face(m.halfedge(f), m))
      {
        has0 = has0 || v == v0;
        has1 = has1 || v == v1;
      }
      if (!(has0 && has1)) // the two faces on the edge disappear
      {
        newStar.push_back(FaceTriangle(m, f, v0, &p, v1));
        newIds.push_back(FaceVertices(m, f, v1, v0));
        pairs.push_back(static_cast<int>(oldStar.size() - 1));
      }
    }
    return this->Checker->Accept(oldStar, newStar, pairs,
      [&]() { return !CreatesIntersection(*this->Faces, m, faces, newIds, newStar); });
  }
};

// Lindstrom-Turk's placement, checked when the edge is about to be collapsed (the cost of
// every edge also asks for a placement: those queries get it unchecked, since the check
// scans input points and the collapse queue asks for many more placements than it makes
// collapses). Falls back on the midpoint and the two ends.
struct CheckedPlacement
{
  Simplification* State;
  SMS::LindstromTurk_placement<Mesh> LindstromTurk;

  template <typename Profile>
  boost::optional<typename Profile::Point> operator()(const Profile& profile) const
  {
    const boost::optional<typename Profile::Point> lt = this->LindstromTurk(profile);
    const Point mid = CGAL::midpoint(profile.p0(), profile.p1());
    if (!this->State->Selected)
    {
      return lt ? lt : boost::optional<typename Profile::Point>(mid);
    }
    this->State->Selected = false;
    std::vector<Point> candidates;
    if (lt)
    {
      candidates.push_back(*lt);
    }
    candidates.push_back(mid);
    candidates.push_back(profile.p0());
    candidates.push_back(profile.p1());
    for (const Point& c : candidates)
    {
      if (this->State->AcceptCollapse(profile.v0(), profile.v1(), ToEigen(c)))
      {
        return c;
      }
    }
    return boost::none;
  }
};

struct VertexCountStop
{
  Simplification* State;
  template <typename F, typename Profile>
  bool operator()(const F&, const Profile&, std::size_t, std::size_t) const
  {
    return this->State->Aborted ||
      this->State->Surface->number_of_vertices() <= this->State->Target;
  }
};

struct Visitor : SMS::Edge_collapse_visitor_base<Mesh>
{
  Simplification* State;
  explicit Visitor(Simplification* state)
    : State(state)
  {
  }
  template <typename Profile, typename Cost, typename Size>
  void OnSelected(const Profile&, const Cost&, Size, Size)
  {
    this->State->Selected = true;
  }
  template <typename Profile>
  void OnNonCollapsable(const Profile&)
  {
    this->State->Selected = false;
  }
  template <typename Profile, typename V>
  void OnCollapsed(const Profile&, V kept)
  {
    Simplification& s = *this->State;
    for (FaceIndex f : CGAL::faces_around_target(s.Surface->halfedge(kept), *s.Surface))
    {
      if (f != Mesh::null_face())
      {
        s.Faces->Insert(f);
      }
    }
    if (++s.Collapses % 200 == 0 && s.Progress && *s.Progress)
    {
      const double total = std::max<double>(1.0, double(s.InitialVertices) - double(s.Target));
      const double f = std::min(1.0, s.Collapses / total);
      s.Aborted = (*s.Progress)(s.ProgressFrom + f * (s.ProgressTo - s.ProgressFrom));
    }
  }
};

void Simplify(Mesh& mesh, const MoveChecker& checker, std::size_t target,
  const std::function<bool(double)>& progress, double from, double to, bool& aborted)
{
  FaceGrid faces(mesh, 32);
  Simplification state;
  state.Surface = &mesh;
  state.Checker = &checker;
  state.Faces = &faces;
  state.Target = target;
  state.InitialVertices = mesh.number_of_vertices();
  state.Progress = &progress;
  state.ProgressFrom = from;
  state.ProgressTo = to;
  SMS::edge_collapse(mesh, VertexCountStop{ &state },
    CGAL::parameters::get_cost(SMS::LindstromTurk_cost<Mesh>())
      .get_placement(CheckedPlacement{ &state, SMS::LindstromTurk_placement<Mesh>() })
      .visitor(Visitor(&state)));
  aborted = state.Aborted;
}

// Moves every vertex half-way to the centroid of its neighbours where the move passes the
// checks (the clearance then stops the shrinking that plain Laplacian smoothing causes).
void Smooth(Mesh& mesh, const MoveChecker& checker, int iterations)
{
  if (iterations <= 0)
  {
    return;
  }
  FaceGrid grid(mesh, 32);
  for (int it = 0; it < iterations; ++it)
  {
    for (VertexIndex v : mesh.vertices())
    {
      Vec centroid = Vec::Zero();
      int n = 0;
      for (VertexIndex w : CGAL::vertices_around_target(mesh.halfedge(v), mesh))
      {
        centroid += ToEigen(mesh.point(w));
        ++n;
      }
      if (n == 0)
      {
        continue;
      }
      const Vec p = ToEigen(mesh.point(v));
      const Vec q = p + 0.5 * (centroid / n - p);
      std::vector<Triangle> oldStar, newStar;
      std::vector<FaceIds> newIds;
      std::vector<FaceIndex> star;
      std::vector<int> pairs;
      for (FaceIndex f : CGAL::faces_around_target(mesh.halfedge(v), mesh))
      {
        if (f == Mesh::null_face())
        {
          continue;
        }
        star.push_back(f);
        oldStar.push_back(FaceTriangle(mesh, f, v, nullptr));
        newStar.push_back(FaceTriangle(mesh, f, v, &q));
        newIds.push_back(FaceVertices(mesh, f));
        pairs.push_back(static_cast<int>(oldStar.size() - 1));
      }
      if (checker.Accept(oldStar, newStar, pairs,
            [&]() { return !CreatesIntersection(grid, mesh, star, newIds, newStar); }))
      {
        mesh.point(v) = Point(q.x(), q.y(), q.z());
        for (FaceIndex f : star)
        {
          grid.Insert(f);
        }
      }
    }
  }
}

// Checks the cage and fills the result's arrays and flags.
void Verify(
  Mesh& mesh, const Eigen::MatrixX3d& points, double required, deform::CageBuilderResult& r)
{
  mesh.collect_garbage();
  r.Vertices.resize(static_cast<Eigen::Index>(mesh.number_of_vertices()), 3);
  for (VertexIndex v : mesh.vertices())
  {
    r.Vertices.row(static_cast<Eigen::Index>(v.idx())) = ToEigen(mesh.point(v)).transpose();
  }
  r.Triangles.resize(static_cast<Eigen::Index>(mesh.number_of_faces()), 3);
  Eigen::Index row = 0;
  bool triangles = true;
  for (FaceIndex f : mesh.faces())
  {
    int k = 0;
    for (VertexIndex v : CGAL::vertices_around_face(mesh.halfedge(f), mesh))
    {
      if (k < 3)
      {
        r.Triangles(row, k) = static_cast<int>(v.idx());
      }
      ++k;
    }
    triangles = triangles && k == 3;
    ++row;
  }
  r.Closed = triangles && mesh.number_of_faces() > 0 && CGAL::is_closed(mesh);
  // One pass over the mesh (is_non_manifold_vertex per vertex scans the whole mesh each
  // time: quadratic, minutes for a wrap of 30k vertices).
  std::vector<Mesh::Halfedge_index> pinched;
  if (r.Closed)
  {
    PMP::non_manifold_vertices(mesh, std::back_inserter(pinched));
  }
  r.Manifold = r.Closed && pinched.empty();
  r.Outward = r.Closed && deform::CountInconsistentEdges(r.Triangles) == 0 &&
    deform::SignedVolume(r.Vertices, r.Triangles) > 0;
  r.SelfIntersecting = !r.Closed || PMP::does_self_intersect(mesh);
  r.MinimumClearance = -std::numeric_limits<double>::infinity();
  r.EnclosesInput = false;
  if (r.Closed && r.Outward)
  {
    using Primitive = CGAL::AABB_face_graph_triangle_primitive<Mesh>;
    using Tree = CGAL::AABB_tree<CGAL::AABB_traits<Kernel, Primitive>>;
    Tree tree(faces(mesh).first, faces(mesh).second, mesh);
    tree.accelerate_distance_queries();
    CGAL::Side_of_triangle_mesh<Mesh, Kernel> side(tree);
    double worst = std::numeric_limits<double>::infinity();
    for (Eigen::Index i = 0; i < points.rows(); ++i)
    {
      const Point p(points(i, 0), points(i, 1), points(i, 2));
      const double d = std::sqrt(tree.squared_distance(p));
      const double signedD = side(p) == CGAL::ON_BOUNDED_SIDE ? d : -d;
      worst = std::min(worst, signedD);
    }
    r.MinimumClearance = worst;
    r.EnclosesInput = worst > 0 && worst >= required * (1.0 - 1e-9);
  }
  r.Valid = r.Closed && r.Manifold && r.Outward && !r.SelfIntersecting && r.EnclosesInput;
}

// Alpha wrap of the triangles when there are, with the points no triangle uses.
void Wrap(const std::vector<Point>& points, const std::vector<std::array<std::size_t, 3>>& faces,
  const std::vector<Point>& loose, double alpha, double offset, Mesh& wrap)
{
  wrap.clear();
  if (faces.empty())
  {
    CGAL::alpha_wrap_3(points, alpha, offset, wrap);
  }
  else if (loose.empty())
  {
    CGAL::alpha_wrap_3(points, faces, alpha, offset, wrap);
  }
  else
  {
    // Triangles and loose points together: CGAL 5.5 composes its oracles (what
    // alpha_wrap_3 does for one kind of input) but has no public function for a mix.
    namespace AW = CGAL::Alpha_wraps_3::internal;
    using SoupOracle = AW::Triangle_soup_oracle<Kernel>;
    using MixedOracle = AW::Point_set_oracle<Kernel, SoupOracle>;
    SoupOracle soup(alpha, Kernel());
    soup.add_triangle_soup(points, faces);
    MixedOracle mixed(soup, Kernel());
    mixed.add_point_set(loose);
    AW::Alpha_wrap_3<MixedOracle> wrapper(mixed);
    wrapper(alpha, offset, wrap);
  }
}

// `unit`: the world length of one frame unit (BuildCage works in a scale-free frame).
std::string Describe(const deform::CageBuilderResult& r, double unit = 1.0)
{
  std::ostringstream s;
  if (!r.Closed)
    s << " not closed;";
  if (!r.Manifold)
    s << " not manifold;";
  if (!r.Outward)
    s << " not outward-oriented;";
  if (r.SelfIntersecting)
    s << " self-intersecting;";
  if (!r.EnclosesInput)
    s << " minimum clearance " << r.MinimumClearance * unit << " below the required "
      << r.RequiredClearance * unit << ";";
  std::string text = s.str();
  if (!text.empty())
    text.pop_back();
  return text;
}
// The most triangles an alpha wrap may be expected to have: beyond, CGAL takes several
// minutes (measured on 2 cores: 15k triangles 3.5 s, 62k 21 s, 173k 136 s) and, towards
// millions, gigabytes, then std::bad_alloc.
constexpr double MaximumWrapTriangles = 2.5e5;

// About how many triangles the alpha wrap of the input (in the scale-free frame: diagonal
// 1) has with ball size `alpha` and offset `offset`: twice its area over the area of a
// triangle of side alpha (twice: calibrated on wraps of a point cloud, 1.8 times). Its
// area is at most that of the bounding box grown by the offset; and at most the area of
// the triangles plus the offset spheres of the points no triangle uses, grown by the
// offset as a convex body of diameter 1 grows (Steiner: 2 pi offset + 4 pi offset^2).
double EstimatedWrapTriangles(
  const Eigen::MatrixX3d& points, const Eigen::MatrixX3i& triangles, double alpha, double offset)
{
  const Eigen::RowVector3d e =
    (points.colwise().maxCoeff() - points.colwise().minCoeff()).array() + 2.0 * offset;
  const double box = 2.0 * (e[0] * e[1] + e[1] * e[2] + e[2] * e[0]);
  double surface = 0.0;
  std::vector<char> used(static_cast<std::size_t>(points.rows()), 0);
  for (Eigen::Index t = 0; t < triangles.rows(); ++t)
  {
    const Eigen::Vector3d a = points.row(triangles(t, 0)), b = points.row(triangles(t, 1)),
                          c = points.row(triangles(t, 2));
    surface += 0.5 * (b - a).cross(c - a).norm();
    for (int k = 0; k < 3; ++k)
    {
      used[static_cast<std::size_t>(triangles(t, k))] = 1;
    }
  }
  const double loose = double(std::count(used.begin(), used.end(), 0));
  const double spheres = loose * 4.0 * M_PI * offset * offset;
  const double grown = surface + spheres + 2.0 * M_PI * offset + 4.0 * M_PI * offset * offset;
  return 2.0 * std::min(box, grown) / (0.433 * alpha * alpha);
}

deform::CageBuilderResult BuildCageInFrame(const Eigen::MatrixX3d& points,
  const Eigen::MatrixX3i& triangles, const deform::CageBuilderOptions& options,
  const std::function<bool(double)>& progress, double unit);
} // namespace

namespace deform
{
CageBuilderResult BuildCage(const Eigen::MatrixX3d& points, const Eigen::MatrixX3i& triangles,
  const CageBuilderOptions& options, const std::function<bool(double)>& progress)
{
  CageBuilderResult r;
  if (points.rows() == 0)
  {
    r.Error = "The input has no points: there is nothing to build a cage around.";
    return r;
  }
  if (!points.allFinite())
  {
    r.Error = "The input has NaN or infinite point coordinates; fix its points.";
    return r;
  }
  const Eigen::RowVector3d extent = points.colwise().maxCoeff() - points.colwise().minCoeff();
  if (!extent.allFinite() || !std::isfinite(std::hypot(extent[0], extent[1], extent[2])))
  {
    r.Error = "The input spans more than the largest double (its coordinates differ by more "
              "than 1.8e308); rescale it.";
    return r;
  }
  // In a scale-free frame (bounding-box centre at 0, diagonal 1), so that CGAL's filtered
  // predicates and every tolerance below work whatever the units; then back to world units.
  Eigen::RowVector3d centre;
  double scale = 1.0;
  const Eigen::MatrixX3d frame = NormalizedVertices(points, centre, scale);
  r = BuildCageInFrame(frame, triangles, options, progress, scale);
  if (r.Vertices.rows() > 0)
  {
    r.Vertices = (r.Vertices * scale).rowwise() + centre;
  }
  r.Diagonal *= scale;
  r.RequiredClearance *= scale;
  r.MinimumClearance *= scale;
  return r;
}
} // namespace deform

namespace
{
// Reports the fraction done; true when the caller asks to stop.
bool Report(const std::function<bool(double)>& progress, double f)
{
  return progress && progress(f);
}

// Checks the options and the triangles' point indices; false (with r.Error) when invalid.
bool CheckOptions(const Eigen::MatrixX3d& points, const Eigen::MatrixX3i& triangles,
  const deform::CageBuilderOptions& options, deform::CageBuilderResult& r)
{
  if (!(options.Alpha > 0) || !(options.Offset > 0) || !(options.ClearanceFraction > 0) ||
    !(options.ClearanceFraction < 1) || options.TargetNumberOfVertices < 4 ||
    options.ReductionRatio < 0 || options.ReductionRatio > 1 || options.SmoothingIterations < 0)
  {
    std::ostringstream s;
    s << "Invalid options: Alpha (" << options.Alpha << ") and Offset (" << options.Offset
      << ") must be positive, ClearanceFraction (" << options.ClearanceFraction
      << ") in (0, 1), TargetNumberOfVertices (" << options.TargetNumberOfVertices
      << ") at least 4, ReductionRatio (" << options.ReductionRatio
      << ") in [0, 1] and SmoothingIterations (" << options.SmoothingIterations
      << ") not negative.";
    r.Error = s.str();
    return false;
  }
  for (Eigen::Index t = 0; t < triangles.rows(); ++t)
  {
    if (triangles.row(t).minCoeff() < 0 || triangles.row(t).maxCoeff() >= points.rows())
    {
      std::ostringstream s;
      s << "Triangle " << t << " refers to a point that does not exist (the input has "
        << points.rows() << " points).";
      r.Error = s.str();
      return false;
    }
  }
  return true;
}

// Size and shape of the input: sets r.Diagonal; refuses (false, with r.Error) an input
// without extent or one whose wrap would be too large; warns about collinear or coplanar
// points.
bool CheckInputShape(const Eigen::MatrixX3d& points, const Eigen::MatrixX3i& triangles,
  const deform::CageBuilderOptions& options, deform::CageBuilderResult& r)
{
  const Vec lo = points.colwise().minCoeff().transpose();
  const Vec hi = points.colwise().maxCoeff().transpose();
  r.Diagonal = (hi - lo).norm();
  const double scale = std::max(lo.cwiseAbs().maxCoeff(), hi.cwiseAbs().maxCoeff());
  if (!(r.Diagonal > 1e-12 * std::max(scale, 1e-300)))
  {
    std::ostringstream s;
    s << "All " << points.rows() << " input points are at one place: the bounding box has no "
      << "extent, so a cage whose Alpha and Offset are relative to its diagonal would be "
      << "empty, and one point is no shape to deform. Give an input with some extent.";
    r.Error = s.str();
    return false;
  }
  {
    const double estimate =
      EstimatedWrapTriangles(points, triangles, options.Alpha, options.Offset);
    if (estimate > MaximumWrapTriangles)
    {
      // The Alpha at which the estimate meets the limit.
      const double least = options.Alpha * std::sqrt(estimate / MaximumWrapTriangles);
      std::ostringstream s;
      s.precision(2);
      s << "Alpha " << options.Alpha << " would make an alpha wrap of about "
        << std::llround(estimate / 1000.0) << " thousand triangles (estimated from the "
        << "input's area and Offset), more than the " << std::llround(MaximumWrapTriangles / 1000.0)
        << " thousand this filter builds (beyond, many minutes and gigabytes); raise Alpha "
        << "to at least " << least << ".";
      r.Error = s.str();
      return false;
    }
  }
  {
    const Eigen::RowVector3d mean = points.colwise().mean();
    const Eigen::MatrixX3d centred = points.rowwise() - mean;
    const Eigen::Matrix3d covariance = centred.transpose() * centred / double(points.rows());
    Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> eigen(covariance);
    const Eigen::Vector3d spread = eigen.eigenvalues().cwiseMax(0).cwiseSqrt(); // ascending
    if (spread[1] < 1e-6 * r.Diagonal)
    {
      r.Warnings.push_back("The input points are collinear: the cage is a degenerate "
                           "envelope, a thin tube about twice the offset across around "
                           "their segment. It deforms along the segment only; increase "
                           "Offset for a thicker cage.");
    }
    else if (spread[0] < 1e-6 * r.Diagonal)
    {
      r.Warnings.push_back("The input points are coplanar: the cage is a thin slab about "
                           "twice the offset thick around their plane; increase Offset for "
                           "a thicker cage.");
    }
  }
  return true;
}

// The wrap's input: the points, the triangles (without degenerate ones) and the loose
// points (those no triangle uses).
struct WrapInput
{
  std::vector<Point> Points;
  std::vector<std::array<std::size_t, 3>> Faces;
  std::vector<Point> Loose;
};

WrapInput MakeWrapInput(const Eigen::MatrixX3d& points, const Eigen::MatrixX3i& triangles)
{
  WrapInput input;
  std::vector<Point>& cgalPoints = input.Points;
  cgalPoints.resize(static_cast<std::size_t>(points.rows()));
  for (Eigen::Index i = 0; i < points.rows(); ++i)
  {
    cgalPoints[i] = Point(points(i, 0), points(i, 1), points(i, 2));
  }
  std::vector<std::array<std::size_t, 3>>& faces = input.Faces;
  std::vector<char> used(cgalPoints.size(), 0);
  for (Eigen::Index t = 0; t < triangles.rows(); ++t)
  {
    const std::array<std::size_t, 3> f = { std::size_t(triangles(t, 0)),
      std::size_t(triangles(t, 1)), std::size_t(triangles(t, 2)) };
    if (CGAL::collinear(cgalPoints[f[0]], cgalPoints[f[1]], cgalPoints[f[2]]))
    {
      continue; // degenerate: its points are wrapped as points
    }
    faces.push_back(f);
    for (std::size_t v : f)
    {
      used[v] = 1;
    }
  }
  std::vector<Point>& loose = input.Loose;
  for (std::size_t i = 0; i < cgalPoints.size(); ++i)
  {
    if (!used[i])
    {
      loose.push_back(cgalPoints[i]);
    }
  }
  return input;
}

// What the wrapping and simplification steps share.
struct CageJob
{
  const Eigen::MatrixX3d& Points;
  const Eigen::MatrixX3i& Triangles;
  const deform::CageBuilderOptions& Options;
  const std::function<bool(double)>& Progress;
  double Unit; // the world length of one frame unit (for messages)
  const MoveChecker& Checker;
};

// Simplifies (and smooths) a copy of the valid `wrap` towards `target` vertices, and
// simplifies less while the result is not valid (noting why in `backoff`); r has the last
// cage's checks. Returns false (with r.Error) when aborted.
bool SimplifyWrap(const CageJob& job, const Mesh& wrap, std::size_t target,
  std::vector<std::string>& backoff, deform::CageBuilderResult& r)
{
  const Eigen::MatrixX3d& points = job.Points;
  const double unit = job.Unit;
  std::size_t attempt = target;
  while (r.Valid)
  {
    Mesh cage = wrap;
    bool aborted = false;
    if (attempt < wrap.number_of_vertices())
    {
      Simplify(cage, job.Checker, attempt, job.Progress, 0.4, 0.85, aborted);
    }
    if (aborted)
    {
      r.Error = "Aborted.";
      return false;
    }
    Smooth(cage, job.Checker, job.Options.SmoothingIterations);
    if (Report(job.Progress, 0.9))
    {
      r.Error = "Aborted.";
      return false;
    }
    Verify(cage, points, r.RequiredClearance, r);
    if (r.Valid || attempt >= wrap.number_of_vertices())
    {
      break;
    }
    // Not valid (self-intersecting, in practice): simplify less. The wrap is valid, so
    // this ends with a valid cage.
    std::ostringstream s;
    s << r.Vertices.rows() << " vertices:" << Describe(r, unit);
    backoff.push_back(s.str());
    attempt = std::min<std::size_t>(wrap.number_of_vertices(),
      2 * std::max<std::size_t>(attempt, static_cast<std::size_t>(r.Vertices.rows())));
    r.Valid = true; // go on
  }
  return true;
}

// Wraps the input with ball size Alpha and offset `offset` and simplifies the wrap within
// the clearance, wrapping again with half Alpha while no valid cage is found. `target` gets
// the last wrap's vertex target. Returns false (with r.Error) on an error or an abort.
bool WrapAndSimplify(const CageJob& job, const WrapInput& input, double offset, std::size_t& target,
  std::vector<std::string>& backoff, deform::CageBuilderResult& r)
{
  const Eigen::MatrixX3d& points = job.Points;
  const Eigen::MatrixX3i& triangles = job.Triangles;
  const deform::CageBuilderOptions& options = job.Options;
  const double unit = job.Unit;
  // The wrap's faces are chords between points at the offset; with a coarse Alpha they can
  // pass closer to the input than the clearance. Then it is wrapped again with half Alpha.
  for (int wrapping = 0; wrapping < 3; ++wrapping)
  {
    const double alpha = options.Alpha * r.Diagonal * std::pow(0.5, wrapping);
    if (wrapping > 0 &&
      EstimatedWrapTriangles(points, triangles, alpha / r.Diagonal, options.Offset) >
        MaximumWrapTriangles)
    {
      std::ostringstream s;
      s << "A wrap with Alpha " << alpha / r.Diagonal << " (half the last) would have about "
        << std::llround(
             EstimatedWrapTriangles(points, triangles, alpha / r.Diagonal, options.Offset) / 1000.0)
        << " thousand triangles, more than the " << std::llround(MaximumWrapTriangles / 1000.0)
        << " thousand this filter builds, so it was not tried; a larger Offset gives the "
        << "cage more room.";
      r.Warnings.push_back(s.str());
      break; // keep the last wrap, with its warning
    }
    Mesh wrap;
    Wrap(input.Points, input.Faces, input.Loose, alpha, offset, wrap);
    r.WrapVertices = static_cast<Eigen::Index>(wrap.number_of_vertices());
    if (wrap.number_of_faces() == 0)
    {
      r.Error = "The alpha wrap is empty; try a smaller Alpha or a larger Offset.";
      return false;
    }
    if (Report(job.Progress, 0.4))
    {
      r.Error = "Aborted.";
      return false;
    }
    target = options.ReductionRatio > 0
      ? static_cast<std::size_t>(std::llround(options.ReductionRatio * double(r.WrapVertices)))
      : static_cast<std::size_t>(options.TargetNumberOfVertices);
    target = std::max<std::size_t>(target, 4);
    r.TargetVertices = static_cast<Eigen::Index>(target);

    // The wrap itself first: simplification cannot restore a clearance it lacks.
    {
      Mesh copy = wrap;
      Verify(copy, points, r.RequiredClearance, r);
    }
    if (!SimplifyWrap(job, wrap, target, backoff, r))
    {
      return false;
    }
    if (r.Valid)
    {
      break;
    }
    std::ostringstream s;
    s << "the wrap with Alpha " << alpha / r.Diagonal << ":" << Describe(r, unit);
    backoff.push_back(s.str());
  }
  return true;
}

// The warnings about the result: the back-offs, a target too small, an invalid cage.
void AddResultWarnings(const std::vector<std::string>& backoff, std::size_t target, double unit,
  deform::CageBuilderResult& r)
{
  const Eigen::Index k = r.Vertices.rows();
  if (!backoff.empty())
  {
    std::ostringstream s;
    s << "The simplified cage was not valid (";
    for (std::size_t i = 0; i < backoff.size(); ++i)
    {
      s << (i ? "; " : "") << backoff[i];
    }
    s << "), so it was simplified again towards more vertices (or wrapped again with a "
      << "smaller Alpha).";
    r.Warnings.push_back(s.str());
  }
  if (r.Valid && double(k) > 1.2 * double(target))
  {
    std::ostringstream s;
    s << "The target of " << target << " cage vertices is too small to enclose the input "
      << "within the clearance (" << r.RequiredClearance * unit << "); the coarsest valid cage "
      << "found has " << k << " vertices. Increase Offset or Alpha for a coarser cage.";
    r.Warnings.push_back(s.str());
  }
  if (!r.Valid)
  {
    r.Warnings.push_back("Even the alpha wrap fails the checks (" + Describe(r, unit) +
      "); try a larger Offset or a smaller Alpha.");
  }
}

deform::CageBuilderResult BuildCageInFrame(const Eigen::MatrixX3d& points,
  const Eigen::MatrixX3i& triangles, const deform::CageBuilderOptions& options,
  const std::function<bool(double)>& progress, double unit)
{
  deform::CageBuilderResult r;
  if (!CheckOptions(points, triangles, options, r))
  {
    return r;
  }

  // Size and shape of the input.
  if (!CheckInputShape(points, triangles, options, r))
  {
    return r;
  }
  const double offset = options.Offset * r.Diagonal;
  r.RequiredClearance = options.ClearanceFraction * offset;
  if (Report(progress, 0.0))
  {
    r.Error = "Aborted.";
    return r;
  }

  // 1. The wrap's input: the triangles (without degenerate ones) and the loose points.
  const WrapInput input = MakeWrapInput(points, triangles);
  // 2. Simplify within the clearance.
  PointGrid grid;
  grid.Build(points, 0.25 * r.RequiredClearance);
  MoveChecker checker;
  checker.Grid = &grid;
  checker.Clearance = r.RequiredClearance + grid.RepresentativeRadius();
  checker.MinArea2 = std::pow(1e-10 * r.Diagonal * r.Diagonal, 2);

  std::vector<std::string> backoff;
  std::size_t target = 4;
  const CageJob job{ points, triangles, options, progress, unit, checker };
  if (!WrapAndSimplify(job, input, offset, target, backoff, r))
  {
    return r;
  }

  AddResultWarnings(backoff, target, unit, r);
  Report(progress, 1.0);
  return r;
}
} // namespace

namespace deform
{
std::string BuildEnclosingDomain(const Eigen::MatrixX3d& points, const Eigen::MatrixX3i& triangles,
  const CageBuilderOptions& options, Eigen::MatrixX3d& domainVertices,
  Eigen::MatrixX3i& domainTriangles)
{
  CageBuilderResult r = BuildCage(points, triangles, options);
  if (!r.Error.empty())
  {
    return r.Error;
  }
  if (!r.Valid)
  {
    return "No valid enclosing domain: " + Describe(r) + ".";
  }
  domainVertices = std::move(r.Vertices);
  domainTriangles = std::move(r.Triangles);
  return std::string();
}
} // namespace deform
