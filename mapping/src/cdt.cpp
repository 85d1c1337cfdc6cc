// The only file of polyfab that includes CGAL (slow headers).
#include "cdt.h"

#include <CGAL/Constrained_Delaunay_triangulation_2.h>
#include <CGAL/Exact_predicates_inexact_constructions_kernel.h>
#include <CGAL/Spatial_sort_traits_adapter_2.h>
#include <CGAL/Triangulation_face_base_with_info_2.h>
#include <CGAL/Triangulation_vertex_base_with_info_2.h>
#include <CGAL/hilbert_sort.h>
#include <polyfab/io/error.h>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <deque>
#include <numeric>
#include <optional>

#include "segment_distance.h"

namespace polyfab::mapping::detail {

namespace {

using K = CGAL::Exact_predicates_inexact_constructions_kernel;
using Vb = CGAL::Triangulation_vertex_base_with_info_2<int, K>;
using FbInfo = CGAL::Triangulation_face_base_with_info_2<int, K>;  // nesting level
using Fb = CGAL::Constrained_triangulation_face_base_2<K, FbInfo>;
using Tds = CGAL::Triangulation_data_structure_2<Vb, Fb>;
using Cdt = CGAL::Constrained_Delaunay_triangulation_2<
    K, Tds, CGAL::No_constraint_intersection_requiring_constructions_tag>;
using Point = K::Point_2;

// Nesting level of every face: 0 for the faces reached from the infinite face without crossing
// a constraint, +1 per constraint crossed (breadth first over the constraint borders).
void markDomains(Cdt& cdt) {
  for (auto f = cdt.all_faces_begin(); f != cdt.all_faces_end(); ++f) f->info() = -1;
  std::deque<std::pair<Cdt::Face_handle, int>> seeds{{cdt.infinite_face(), 0}};
  while (!seeds.empty()) {
    auto [start, level] = seeds.front();
    seeds.pop_front();
    if (start->info() != -1) continue;
    std::deque<Cdt::Face_handle> queue{start};
    start->info() = level;
    while (!queue.empty()) {
      Cdt::Face_handle f = queue.front();
      queue.pop_front();
      for (int i = 0; i < 3; ++i) {
        Cdt::Face_handle n = f->neighbor(i);
        if (n->info() != -1) continue;
        if (cdt.is_constrained({f, i})) {
          seeds.emplace_back(n, level + 1);
        } else {
          n->info() = level;
          queue.push_back(n);
        }
      }
    }
  }
}

// Grid points (integer multiples i h, j h) inside the region, not within a quarter of their
// wanted spacing of a constraint of the face they fall in, in the order they are found.
class SteinerPoints {
 public:
  SteinerPoints(const Cdt& cdt, const CdtInput& input) : mCdt(cdt), mInput(input) {
    mH = input.steinerSpacing;
    for (std::size_t s = 0; s < input.segments.size(); ++s)
      if (input.sizing.empty() || input.sizing[s]) mSizing.push_back(input.segments[s]);
    if (input.grading > 0) mDistance.emplace(input.points, mSizing, 4 * mH);
  }

  std::vector<Point> find() {
    Eigen::Vector2d lo = mInput.points[0], hi = lo;
    for (const auto& p : mInput.points) lo = lo.cwiseMin(p), hi = hi.cwiseMax(p);
    mLo = {long(std::ceil(lo.x() / mH)), long(std::ceil(lo.y() / mH))};
    mHi = {long(std::floor(hi.x() / mH)), long(std::floor(hi.y() / mH))};
    if (!mDistance) {
      for (long j = mLo[1]; j <= mHi[1]; ++j)
        for (long i = mLo[0]; i <= mHi[0]; ++i) consider(i, j, mH);
      return std::move(mFound);
    }
    // Blocks of 2^top grid steps (top: the coarsest level below the region's extent), each
    // refined where its points may want a finer spacing (cf. wantedAtLeast()).
    int top = 0;
    while (top < 30 && std::max(mHi[0] - mLo[0], mHi[1] - mLo[1]) > (2L << top)) ++top;
    const long side = 1L << top;
    for (long bj = floorDiv(mLo[1], side); bj * side <= mHi[1]; ++bj)
      for (long bi = floorDiv(mLo[0], side); bi * side <= mHi[0]; ++bi) {
        if (inRange(bi * side, bj * side))
          consider(bi * side, bj * side, std::min(wanted(bi, bj, side), double(side) * mH));
        refine(bi * side, bj * side, top);
      }
    return std::move(mFound);
  }

 private:
  static long floorDiv(long a, long b) { return a >= 0 ? a / b : -((-a + b - 1) / b); }
  bool inRange(long i, long j) const {
    return i >= mLo[0] && i <= mHi[0] && j >= mLo[1] && j <= mHi[1];
  }
  Eigen::Vector2d at(long i, long j) const { return {double(i) * mH, double(j) * mH}; }
  // Spacing wanted at grid point (i, j) * step, or more than @a limit when that is all it says.
  double wanted(long i, long j, long step, double limit = 0) const {
    const double cap = limit > 0 ? 2 * limit / mInput.grading : HUGE_VAL;
    return std::max(mH, mInput.grading * (*mDistance)(at(i * step, j * step), cap));
  }

  // The points of level k - 1 (a multiple of 2^(k-1), not of 2^k) in the block of side 2^k
  // grid steps at (i, j): kept where the spacing wanted is at most 2^(k-1) steps. Skipped with
  // its sub-blocks when no point of the block can want that (the distance is 1-Lipschitz).
  void refine(long i, long j, int k) {
    if (k < 1) return;
    const long half = 1L << (k - 1);
    const double fine = double(half) * mH, radius = 0.70711 * double(2 * half) * mH;
    const Eigen::Vector2d centre = at(i + half, j + half);
    const double d = (*mDistance)(centre, (fine + mH) / mInput.grading + radius);
    if (std::max(mH, mInput.grading * (d - radius)) > fine) return;
    for (const auto& [a, b] : {std::pair{1, 0}, {0, 1}, {1, 1}}) {
      const long pi = i + a * half, pj = j + b * half;
      if (!inRange(pi, pj)) continue;
      const double w = wanted(pi, pj, 1, fine);
      if (w <= fine) consider(pi, pj, w);
    }
    for (const auto& [a, b] : {std::pair{0, 0}, {1, 0}, {0, 1}, {1, 1}}) {
      const long ci = i + a * half, cj = j + b * half;
      if (ci <= mHi[0] && cj <= mHi[1] && ci + half >= mLo[0] && cj + half >= mLo[1])
        refine(ci, cj, k - 1);
    }
  }

  void consider(long i, long j, double spacing) {
    const Point p(double(i) * mH, double(j) * mH);
    Cdt::Locate_type type;
    int li;
    Cdt::Face_handle f = mCdt.locate(p, type, li, mHint);
    if (f != Cdt::Face_handle()) mHint = f;
    // On an unconstrained edge (a grid point on a diagonal): inserted there, splitting it.
    const bool onEdge = type == Cdt::EDGE && !mCdt.is_constrained({f, li});
    if ((type != Cdt::FACE && !onEdge) || mCdt.is_infinite(f)) return;
    if (mInput.allFaces ? f->info() <= 0 : f->info() % 2 != 1) return;
    for (int e = 0; e < 3; ++e) {
      if (!mCdt.is_constrained({f, e})) continue;
      const auto &a = f->vertex(mCdt.cw(e))->point(), &b = f->vertex(mCdt.ccw(e))->point();
      if (pointSegmentDistance({p.x(), p.y()}, {a.x(), a.y()}, {b.x(), b.y()}) < 0.25 * spacing)
        return;
    }
    mFound.push_back(p);
  }

  const Cdt& mCdt;
  const CdtInput& mInput;
  double mH = 0;
  std::vector<std::array<int, 2>> mSizing;
  std::optional<SegmentDistance> mDistance;
  std::array<long, 2> mLo{0, 0}, mHi{0, 0};
  Cdt::Face_handle mHint;
  std::vector<Point> mFound;
};

std::size_t insertSteinerPoints(Cdt& cdt, const CdtInput& input,
                                std::vector<Eigen::Vector2d>& out) {
  if (!(input.steinerSpacing > 0) || input.points.empty()) return 0;
  const std::vector<Point> points = SteinerPoints(cdt, input).find();
  Cdt::Face_handle hint;
  for (const Point& p : points) {
    Cdt::Vertex_handle v = cdt.insert(p, hint);
    hint = v->face();
    v->info() = int(out.size());
    out.emplace_back(p.x(), p.y());
  }
  return points.size();
}

// Whether segments a-b and c-d cross: their interiors meet at one point that is an endpoint of
// neither (exact orientations).
bool cross(const Point& a, const Point& b, const Point& c, const Point& d) {
  const auto o1 = CGAL::orientation(a, b, c), o2 = CGAL::orientation(a, b, d);
  const auto o3 = CGAL::orientation(c, d, a), o4 = CGAL::orientation(c, d, b);
  return o1 != CGAL::COLLINEAR && o2 != CGAL::COLLINEAR && o1 != o2 && o3 != CGAL::COLLINEAR &&
         o4 != CGAL::COLLINEAR && o3 != o4;
}

// Ids of the segments that cross another one, sorted: candidate pairs from a uniform grid of
// about one segment per cell (each pair tested once, in the cell of the lower-left corner of
// the overlap of their boxes).
std::vector<int> crossingSegments(const std::vector<Point>& points,
                                  const std::vector<std::array<int, 2>>& segments) {
  std::vector<int> live;
  for (std::size_t s = 0; s < segments.size(); ++s)
    if (points[segments[s][0]] != points[segments[s][1]]) live.push_back(int(s));
  if (live.size() < 2) return {};
  double x0 = points[segments[live[0]][0]].x(), x1 = x0, y0 = points[segments[live[0]][0]].y(),
         y1 = y0;
  for (int s : live)
    for (int v : segments[s])
      x0 = std::min(x0, points[v].x()), x1 = std::max(x1, points[v].x()),
      y0 = std::min(y0, points[v].y()), y1 = std::max(y1, points[v].y());
  const int n = std::max(1, int(std::sqrt(double(live.size()))));
  const double w = std::max(x1 - x0, y1 - y0) / n + 1e-300;
  auto cell = [&](double x, double y) {
    return std::array<int, 2>{std::min(n - 1, int((x - x0) / w)),
                              std::min(n - 1, int((y - y0) / w))};
  };
  std::vector<std::vector<int>> grid(std::size_t(n) * std::size_t(n));
  auto box = [&](int s) {
    const Point &a = points[segments[s][0]], &b = points[segments[s][1]];
    return std::array<double, 4>{std::min(a.x(), b.x()), std::min(a.y(), b.y()),
                                 std::max(a.x(), b.x()), std::max(a.y(), b.y())};
  };
  for (int s : live) {
    const auto b = box(s);
    const auto lo = cell(b[0], b[1]), hi = cell(b[2], b[3]);
    for (int i = lo[0]; i <= hi[0]; ++i)
      for (int j = lo[1]; j <= hi[1]; ++j) grid[std::size_t(i) * n + j].push_back(s);
  }
  std::vector<std::uint8_t> crossing(segments.size(), 0);
  for (std::size_t c = 0; c < grid.size(); ++c) {
    const auto& in = grid[c];
    for (std::size_t i = 0; i < in.size(); ++i)
      for (std::size_t j = i + 1; j < in.size(); ++j) {
        const auto a = box(in[i]), b = box(in[j]);
        if (a[2] < b[0] || b[2] < a[0] || a[3] < b[1] || b[3] < a[1]) continue;
        const auto home = cell(std::max(a[0], b[0]), std::max(a[1], b[1]));
        if (std::size_t(home[0]) * n + home[1] != c) continue;  // tested in that cell
        const auto &s = segments[in[i]], &t = segments[in[j]];
        if (cross(points[s[0]], points[s[1]], points[t[0]], points[t[1]]))
          crossing[in[i]] = crossing[in[j]] = 1;
      }
  }
  std::vector<int> out;
  for (std::size_t s = 0; s < segments.size(); ++s)
    if (crossing[s]) out.push_back(int(s));
  return out;
}

}  // namespace

namespace {

// triangulateRegion() without the segments @a skipped (sorted ids).
CdtResult triangulate(const CdtInput& input, const std::vector<Point>& points,
                      const std::vector<int>& skipped) {
  CdtResult result;
  result.points = input.points;
  result.mergedInto.resize(input.points.size());
  result.crossingSegments = skipped;
  Cdt cdt;
  std::vector<Cdt::Vertex_handle> handles(input.points.size());
  // In Hilbert order, each located from the last (in id order a walk crosses the plane).
  std::vector<std::ptrdiff_t> order(points.size());
  std::iota(order.begin(), order.end(), 0);
  CGAL::hilbert_sort(order.begin(), order.end(),
                     CGAL::Spatial_sort_traits_adapter_2<K, const Point*>(points.data()),
                     CGAL::Hilbert_sort_median_policy());
  Cdt::Face_handle hint;
  for (const std::ptrdiff_t i : order) {
    const std::size_t before = cdt.number_of_vertices();
    handles[i] = cdt.insert(points[i], hint);
    hint = handles[i]->face();
    // A duplicate is the vertex of its smallest id.
    if (cdt.number_of_vertices() > before || handles[i]->info() > int(i))
      handles[i]->info() = int(i);
  }
  for (std::size_t i = 0; i < input.points.size(); ++i) result.mergedInto[i] = handles[i]->info();
  try {
    std::size_t next = 0;  // into skipped
    for (std::size_t i = 0; i < input.segments.size(); ++i) {
      if (next < skipped.size() && skipped[next] == int(i)) {
        ++next;
        continue;
      }
      const auto& s = input.segments[i];
      if (handles[s[0]] != handles[s[1]]) cdt.insert_constraint(handles[s[0]], handles[s[1]]);
    }
  } catch (const Cdt::Intersection_of_constraints_exception&) {
    throw GeometryError("interface boundary crosses itself (" +
                        std::to_string(input.segments.size()) +
                        " segments); the polycube's surface may self-intersect near a cut");
  }
  markDomains(cdt);
  result.steinerPoints = insertSteinerPoints(cdt, input, result.points);
  if (result.steinerPoints) markDomains(cdt);
  for (auto f = cdt.finite_faces_begin(); f != cdt.finite_faces_end(); ++f)
    if (input.allFaces || f->info() % 2 == 1) {
      result.triangles.push_back(
          {f->vertex(0)->info(), f->vertex(1)->info(), f->vertex(2)->info()});
      if (input.allFaces) result.levels.push_back(f->info());
    }
  return result;
}

}  // namespace

CdtResult triangulateRegion(const CdtInput& input) {
  std::vector<Point> points;
  points.reserve(input.points.size());
  for (const auto& p : input.points) points.emplace_back(p.x(), p.y());
  try {
    return triangulate(input, points, {});
  } catch (const GeometryError&) {
    // CGAL refused a crossing (its triangulation is then half-made): once more without the
    // crossing segments, found only now (most boundaries have none).
    if (!input.skipCrossings) throw;
    return triangulate(input, points, crossingSegments(points, input.segments));
  }
}

}  // namespace polyfab::mapping::detail
