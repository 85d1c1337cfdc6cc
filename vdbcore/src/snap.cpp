#include <polyfab/detail/rows.h>
#include <polyfab/detail/union_find.h>
#include <polyfab/io/error.h>
#include <polyfab/vdbcore/snap.h>
#include <tbb/blocked_range.h>
#include <tbb/parallel_for.h>

#include <algorithm>
#include <cmath>
#include <map>
#include <numeric>
#include <sstream>

namespace polyfab::vdbcore {

namespace {

const char kAxis[3] = {'x', 'y', 'z'};

std::string num(double v) {
  std::ostringstream s;
  s.precision(6);
  s << v;
  return s.str();
}

struct Chart {
  int axis = 0;
  int sign = 1;
  double coordinate = 0;
  double area = 0;
  double width = 0;  ///< area / in-plane bounding-box diagonal: tiny for slivers
  std::vector<int> triangles;
};

// A triangle whose normal is farther than this from every axis belongs to no chart: real polycubes
// carry zero-area slivers and needles along their edges whose normals point anywhere.
const double kAlignedCosine = std::cos(25.0 * M_PI / 180.0);

struct Unaligned {
  std::size_t count = 0;
  double area = 0, totalArea = 0;
  int worst = -1;
  double worstArea = 0;
};

// Charts: connected triangles (through shared edges) with the same dominant normal axis and
// sign. @a opposed gets the pairs of triangles sharing an edge that lie along the same axis but
// face opposite ways (the input folded over itself, if they lie on one plane).
std::vector<Chart> buildCharts(const MeshPair& pair, std::vector<int>& triangleChart,
                               Unaligned& unaligned, std::vector<std::pair<int, int>>& opposed) {
  const auto& P = pair.polycubePoints;
  const auto& T = pair.boundary;
  const std::size_t n = T.size();
  std::vector<int> dir(n, -1);  // axis*2 + (sign<0); -2 for unaligned until summed
  std::vector<double> area(n, 0);
  tbb::parallel_for(tbb::blocked_range<std::size_t>(0, n, 16384), [&](const auto& range) {
    for (std::size_t t = range.begin(); t != range.end(); ++t) {
      Eigen::Vector3d nrm = (P[T[t][1]] - P[T[t][0]]).cross(P[T[t][2]] - P[T[t][0]]);
      area[t] = 0.5 * nrm.norm();
      if (!(area[t] > 0)) continue;
      int axis;
      nrm.cwiseAbs().maxCoeff(&axis);
      dir[t] = std::abs(nrm[axis]) < kAlignedCosine * 2 * area[t] ? -2 : axis * 2 + (nrm[axis] < 0);
    }
  });
  // The sums in triangle order, as one pass made them.
  for (std::size_t t = 0; t < n; ++t) {
    unaligned.totalArea += area[t];
    if (dir[t] != -2) continue;
    dir[t] = -1;
    unaligned.count++;
    unaligned.area += area[t];
    if (area[t] > unaligned.worstArea) {
      unaligned.worstArea = area[t];
      unaligned.worst = int(t);
    }
  }
  // Triangles sharing an edge with the same direction are one chart. Half-edges bucketed by
  // their smaller vertex (counting sort) as (larger vertex, triangle), each bucket sorted: the
  // first triangle of an edge is its owner, every later one joins the owner's chart when they
  // face the same way (a hash map of edges, then one sort of every half-edge, was most of
  // snapping's time).
  const std::size_t vertices = P.size();
  detail::Rows<std::pair<int, int>> halfEdges;
  halfEdges.build(vertices, [&](auto&& put) {
    for (std::size_t t = 0; t < n; ++t)
      if (dir[t] >= 0)
        for (int i = 0; i < 3; ++i) {
          const auto [a, b] = std::minmax(T[t][i], T[t][(i + 1) % 3]);
          put(std::size_t(a), std::pair{b, int(t)});
        }
  });
  tbb::parallel_for(tbb::blocked_range<std::size_t>(0, vertices, 4096),
                    [&](const tbb::blocked_range<std::size_t>& range) {
                      for (std::size_t v = range.begin(); v < range.end(); ++v)
                        halfEdges.sortRow(v);
                    });
  detail::UnionFind connected(n);
  for (std::size_t v = 0; v < vertices; ++v) {
    const auto row = halfEdges[v];
    for (auto i = row.begin(); i != row.end();) {
      auto end = i + 1;
      const int owner = i->second;
      for (; end != row.end() && end->first == i->first; ++end) {
        const int d = dir[std::size_t(end->second)], o = dir[std::size_t(owner)];
        if (d == o) connected.unite(owner, end->second);
        else if (d / 2 == o / 2) opposed.emplace_back(owner, end->second);
      }
      i = end;
    }
  }
  std::vector<Chart> charts;
  std::vector<int> rootChart(n, -1);
  triangleChart.assign(n, -1);
  for (std::size_t t = 0; t < n; ++t) {
    if (dir[t] < 0) continue;
    int r = connected.find(int(t));
    if (rootChart[r] < 0) {
      rootChart[r] = int(charts.size());
      charts.push_back({dir[t] / 2, (dir[t] & 1) ? -1 : 1, 0, 0, 0, {}});
    }
    triangleChart[t] = rootChart[r];
    charts[rootChart[r]].triangles.push_back(int(t));
  }
  // Plane of a chart: area-weighted median of its triangles' centroid coordinates, robust to
  // the few sliver triangles that straddle a polycube edge. Charts in parallel.
  tbb::parallel_for(std::size_t(0), charts.size(), [&](std::size_t id) {
    Chart& c = charts[id];
    std::vector<std::pair<double, double>> samples;
    for (int t : c.triangles) {
      double coord = (P[T[t][0]][c.axis] + P[T[t][1]][c.axis] + P[T[t][2]][c.axis]) / 3.0;
      samples.push_back({coord, area[t]});
      c.area += area[t];
    }
    Eigen::AlignedBox3d box;
    for (int t : c.triangles)
      for (int v : T[t]) box.extend(P[v]);
    Eigen::Vector3d extent = box.sizes();
    extent[c.axis] = 0;
    c.width = extent.norm() > 0 ? c.area / extent.norm() : 0;
    std::sort(samples.begin(), samples.end());
    double acc = 0;
    c.coordinate = samples.back().first;
    for (const auto& [coord, a] : samples) {
      acc += a;
      if (acc >= 0.5 * c.area) {
        c.coordinate = coord;
        break;
      }
    }
  });
  return charts;
}

struct Cluster {
  double coordinate = 0;
  double spread = 0;
  double area = 0;
  int charts = 0;
  int signs = 0;  ///< bit 0: a chart faces +axis, bit 1: a chart faces -axis
};

// Single-linkage clustering of chart planes along one axis; chartCluster gets each chart's cluster.
std::vector<Cluster> clusterAxis(const std::vector<Chart>& charts, int axis, double tolerance,
                                 std::vector<int>& chartCluster) {
  std::vector<int> ids;
  for (std::size_t c = 0; c < charts.size(); ++c)
    if (charts[c].axis == axis && !charts[c].triangles.empty()) ids.push_back(int(c));
  std::sort(ids.begin(), ids.end(), [&](int a, int b) {
    return std::tie(charts[a].coordinate, a) < std::tie(charts[b].coordinate, b);
  });
  std::vector<Cluster> clusters;
  std::size_t begin = 0;
  while (begin < ids.size()) {
    std::size_t end = begin + 1;
    while (end < ids.size() &&
           charts[ids[end]].coordinate - charts[ids[end - 1]].coordinate <= tolerance)
      ++end;
    double sumA = 0, sumC = 0;
    for (std::size_t i = begin; i < end; ++i) {
      sumA += charts[ids[i]].area;
      sumC += charts[ids[i]].area * charts[ids[i]].coordinate;
    }
    Cluster cl;
    cl.coordinate = sumA > 0 ? sumC / sumA : charts[ids[begin]].coordinate;
    cl.charts = int(end - begin);
    cl.area = sumA;
    for (std::size_t i = begin; i < end; ++i) {
      cl.signs |= charts[ids[i]].sign > 0 ? 1 : 2;
      cl.spread = std::max(cl.spread, std::abs(charts[ids[i]].coordinate - cl.coordinate));
      chartCluster[ids[i]] = int(clusters.size());
    }
    clusters.push_back(cl);
    begin = end;
  }
  return clusters;
}

long long latticeOf(double coordinate, double offset, double scale) {
  return std::llround((coordinate - offset) * scale);
}

// Consecutive clusters that land on one integer merge into one plane. Going up the axis, a face
// facing -axis enters the solid and a face facing +axis leaves it: a -facing plane followed by a
// +facing one within the group is a solid slab that would collapse to zero thickness, which is a
// conflict. Same-facing planes only flatten the step between them, and a +facing plane followed
// by a -facing one closes a thin gap (the parts fuse); both merge, with a warning.
// Returns the first conflicting group {first, last} on any axis, or {-1, -1}.
std::pair<int, int> firstConflict(const std::array<std::vector<Cluster>, 3>& clusters,
                                  const Eigen::Vector3d& offset, double scale, int& axisOut) {
  for (int a = 0; a < 3; ++a) {
    const auto& c = clusters[a];
    std::size_t begin = 0;
    while (begin < c.size()) {
      const long long l = latticeOf(c[begin].coordinate, offset[a], scale);
      std::size_t end = begin + 1;
      bool entered = (c[begin].signs & 2) != 0, slab = false;
      while (end < c.size() && latticeOf(c[end].coordinate, offset[a], scale) == l) {
        slab |= entered && (c[end].signs & 1);
        entered |= (c[end].signs & 2) != 0;
        ++end;
      }
      if (slab) {
        axisOut = a;
        return {int(begin), int(end - 1)};
      }
      begin = end;
    }
  }
  return {-1, -1};
}

// Smallest resolution (cells along the longest side) at which no planes conflict.
long long smallestResolution(const std::array<std::vector<Cluster>, 3>& clusters,
                             const Eigen::Vector3d& lo, double longest, long long limit) {
  double gap = longest;
  for (const auto& axis : clusters)
    for (std::size_t i = 1; i < axis.size(); ++i)
      if ((axis[i - 1].signs & 2) && (axis[i].signs & 1))
        gap = std::min(gap, axis[i].coordinate - axis[i - 1].coordinate);
  long long r = std::max<long long>(1, (long long)std::floor(longest / gap));
  for (long long tries = 0; r <= limit && tries < 100000; ++r, ++tries) {
    int axis;
    if (firstConflict(clusters, lo, double(r) / longest, axis).first < 0) return r;
  }
  return -1;
}

bool allIntegral(const std::array<std::vector<Cluster>, 3>& clusters, double longest) {
  for (const auto& axis : clusters)
    for (const auto& c : axis)
      if (std::abs(c.coordinate - std::round(c.coordinate)) > 1e-9 * std::max(1.0, longest))
        return false;
  return true;
}

}  // namespace

namespace {

void checkSnapOptions(const SnapOptions& options) {
  if (options.resolution < 0)
    throw InputError("", 0, "resolution " + std::to_string(options.resolution) + " is negative",
                     "give lattice.resolution a positive number of cells along the longest side");
  if (options.resolution > 0 && options.scale != 0)
    throw InputError("", 0, "both a resolution and a scale were given", "give one of them");
  if (options.scale < 0 || !std::isfinite(options.scale))
    throw InputError("", 0, "scale " + num(options.scale) + " is not a positive number",
                     "give lattice.scale a positive factor");
  if (options.resolution > options.maxResolution)
    throw InputError("", 0,
                     "resolution " + std::to_string(options.resolution) + " exceeds the maximum " +
                         std::to_string(options.maxResolution),
                     "give a smaller lattice.resolution");
  if (!(options.snapTolerance >= 0) || options.snapTolerance >= 0.5)
    throw InputError("", 0, "snap tolerance " + num(options.snapTolerance) + " is out of range",
                     "give lattice.snapTolerance in [0, 0.5) of the longest side");
}

/// Drop sliver charts (narrower than the snap tolerance, or smaller than a square of 4
/// tolerances: the folds and needles along polycube edges in real data): they define no plane,
/// their vertices are placed by the real charts they touch. Then every face vertex must lie near
/// its chart's plane.
void checkAlignment(const MeshPair& pair, const SnapOptions& options, double longest,
                    std::vector<Chart>& charts, std::vector<int>& triangleChart,
                    SnappedPolycube& out) {
  const auto& P = pair.polycubePoints;
  const double noise = options.snapTolerance * longest;
  for (auto& c : charts)
    if (c.width < noise || c.area < 16 * noise * noise) {
      for (int t : c.triangles) triangleChart[t] = -1;
      out.sliverTriangles += c.triangles.size();
      c.triangles.clear();
    }
  for (std::size_t t = 0; t < out.triangles.size(); ++t) {
    if (triangleChart[t] < 0) continue;
    const Chart& c = charts[triangleChart[t]];
    for (int v : out.triangles[t]) {
      double d = std::abs(P[v][c.axis] - c.coordinate);
      if (d > out.maxDeviation) {
        out.maxDeviation = d;
        out.worstFace = int(t);
      }
    }
  }
  if (out.maxDeviation > options.alignTolerance * longest) {
    const Chart& c = charts[triangleChart[out.worstFace]];
    throw InputError(
        pair.polycubePath, 0,
        "the polycube is not axis-aligned: boundary triangle " + std::to_string(out.worstFace + 1) +
            " deviates " + num(out.maxDeviation) + " (" + num(out.maxDeviation / longest * 100) +
            "% of the longest side) " + "from its plane " + kAxis[c.axis] + "=" + num(c.coordinate),
        "give a polycube whose faces are axis-aligned, or raise lattice.alignTolerance");
  }
}

/// The polycube -> lattice transform: an explicit scale or resolution, else integers kept, else
/// the smallest power-of-two resolution >= 64 that keeps every plane apart.
void chooseTransform(const MeshPair& pair, const SnapOptions& options,
                     const std::array<std::vector<Cluster>, 3>& clusters, const Eigen::Vector3d& lo,
                     double longest, SnappedPolycube& out) {
  // Lattice transform.
  const long long limit = options.maxResolution;
  if (options.scale > 0) {
    out.scale = options.scale;
    out.offset.setZero();
    if (longest * options.scale > double(limit) ||
        (lo.cwiseAbs().maxCoeff() + longest) * options.scale > double(limit))
      throw InputError("", 0,
                       "scale " + num(options.scale) + " gives " + num(longest * options.scale) +
                           " cells along the longest side, more than the maximum " +
                           std::to_string(limit),
                       "give a smaller lattice.scale");
  } else if (options.resolution > 0) {
    out.scale = double(options.resolution) / longest;
    out.offset = lo;
  } else if (allIntegral(clusters, longest) && longest <= double(limit)) {
    // An integer polycube keeps its integers: the smallest whole scale giving >= 64 cells.
    out.scale = std::max(1.0, std::ceil(64.0 / longest));
    out.offset.setZero();
    out.autoScale = true;
  } else {
    long long r = smallestResolution(clusters, lo, longest, limit);
    if (r < 0)
      throw InputError(pair.polycubePath, 0,
                       "no resolution up to " + std::to_string(limit) + " keeps every plane apart",
                       "raise lattice.snapTolerance to merge nearby planes");
    long long pow2 = 64;
    while (pow2 < r) pow2 *= 2;
    out.scale = double(std::min<long long>(pow2, limit)) / longest;
    out.offset = lo;
    out.autoScale = true;
  }
}

/// Two clusters on one integer with opposite facing would collapse a slab: refuse, naming the
/// resolution that keeps them apart.
void checkConflicts(const MeshPair& pair, const SnapOptions& options,
                    const std::array<std::vector<Cluster>, 3>& clusters, const Eigen::Vector3d& lo,
                    double longest, const SnappedPolycube& out) {
  const long long limit = options.maxResolution;
  int axis = 0;
  auto [i, j] = firstConflict(clusters, out.offset, out.scale, axis);
  if (i >= 0) {
    long long need = smallestResolution(clusters, lo, longest, limit);
    const auto &a = clusters[axis][i], &b = clusters[axis][j];
    std::string fix = need > 0 ? "set lattice.resolution to " + std::to_string(need) +
                                     " or more, or a lattice.snapTolerance above " +
                                     num((b.coordinate - a.coordinate) / longest) + " to merge them"
                               : "raise lattice.snapTolerance to merge them";
    throw InputError(
        pair.polycubePath, 0,
        std::string("planes ") + kAxis[axis] + "=" + num(a.coordinate) + " and " + kAxis[axis] +
            "=" + num(b.coordinate) + " both land on lattice " + kAxis[axis] + "=" +
            std::to_string(latticeOf(a.coordinate, out.offset[axis], out.scale)) +
            " (a slab of zero thickness) at resolution " + std::to_string(out.resolution),
        fix);
  }
}

/// Planes: clusters on distinct integers; same-facing clusters on one integer merge. Returns the
/// plane index of every cluster per axis.
std::array<std::vector<int>, 3> mergePlanes(const MeshPair& pair,
                                            const std::array<std::vector<Cluster>, 3>& clusters,
                                            SnappedPolycube& out) {
  std::array<std::vector<int>, 3> clusterPlane;
  std::size_t flattened = 0;
  double largestStep = 0;
  for (int a = 0; a < 3; ++a)
    for (std::size_t c = 0; c < clusters[a].size(); ++c) {
      const Cluster& cl = clusters[a][c];
      const int l = int(latticeOf(cl.coordinate, out.offset[a], out.scale));
      if (!out.planes[a].empty() && out.planes[a].back().lattice == l) {
        Plane& p = out.planes[a].back();
        largestStep = std::max(largestStep, cl.coordinate - clusters[a][c - 1].coordinate);
        ++flattened;
        p.charts += cl.charts;
        p.spread = std::max(p.spread, cl.coordinate - p.coordinate);
      } else {
        Plane p;
        p.axis = a;
        p.coordinate = cl.coordinate;
        p.lattice = l;
        p.charts = cl.charts;
        p.spread = cl.spread;
        out.planes[a].push_back(p);
      }
      clusterPlane[a].push_back(int(out.planes[a].size()) - 1);
    }
  if (flattened > 0)
    out.warnings.push_back(
        std::to_string(flattened) +
        " pairs of nearby parallel planes were merged (steps flattened, thin gaps "
        "closed) at resolution " +
        std::to_string(out.resolution) + " (the largest " + num(largestStep) +
        " polycube units); a higher lattice.resolution keeps them");
  for (int a = 0; a < 3; ++a)
    if (out.planes[a].size() < 2)
      throw InputError(pair.polycubePath, 0,
                       std::string("the polycube is flat along ") + kAxis[a] + " at resolution " +
                           std::to_string(out.resolution),
                       "give a higher lattice.resolution");

  return clusterPlane;
}

/// Transform every vertex, then put each boundary vertex exactly on its charts' planes.
void moveVertices(const MeshPair& pair, const std::vector<Chart>& charts,
                  const std::vector<int>& triangleChart, const std::vector<int>& chartCluster,
                  const std::array<std::vector<int>, 3>& clusterPlane, SnappedPolycube& out) {
  const auto& P = pair.polycubePoints;
  out.points.resize(P.size());
  for (std::size_t v = 0; v < P.size(); ++v) out.points[v] = out.toLattice(P[v]);
  std::vector<std::array<int, 3>> vertexPlane(P.size(), {-1, -1, -1});
  out.trianglePlane.assign(out.triangles.size(), -1);
  for (std::size_t t = 0; t < out.triangles.size(); ++t) {
    if (triangleChart[t] < 0) continue;
    const int c = triangleChart[t];
    const int a = charts[c].axis, cl = clusterPlane[a][chartCluster[c]];
    out.trianglePlane[t] = (a << 28) | cl;
    for (int v : out.triangles[t]) {
      int& slot = vertexPlane[v][a];
      if (slot >= 0 && slot != cl)
        throw InputError(pair.polycubePath, 0,
                         "vertex " + std::to_string(v + 1) + " lies on two parallel planes " +
                             kAxis[a] + "=" + num(out.planes[a][slot].coordinate) + " and " +
                             kAxis[a] + "=" + num(out.planes[a][cl].coordinate),
                         "the polycube has a face of zero thickness; repair it or raise "
                         "lattice.snapTolerance");
      slot = cl;
    }
  }
  for (std::size_t v = 0; v < P.size(); ++v) {
    Eigen::Vector3d before = out.points[v];
    for (int a = 0; a < 3; ++a)
      if (vertexPlane[v][a] >= 0) out.points[v][a] = out.planes[a][vertexPlane[v][a]].lattice;
    double d = (out.points[v] - before).norm();
    if (d > out.maxDisplacement) {
      out.maxDisplacement = d;
      out.worstVertex = int(v);
    }
  }
}

/// Each triangle's outward side: the sign of the signed area of its sheet (its plane's charts
/// joined across edges where they face opposite ways), and the triangles folded against it.
void chartSides(const MeshPair& pair, const std::vector<Chart>& charts,
                const std::vector<int>& triangleChart,
                const std::vector<std::pair<int, int>>& opposed, SnappedPolycube& out) {
  detail::UnionFind sheets(charts.size());
  for (const auto& [a, b] : opposed)
    if (out.trianglePlane[a] >= 0 && out.trianglePlane[a] == out.trianglePlane[b])
      sheets.unite(triangleChart[a], triangleChart[b]);
  std::vector<double> signedArea(charts.size(), 0);
  for (std::size_t c = 0; c < charts.size(); ++c)
    signedArea[sheets.find(int(c))] += charts[c].sign * charts[c].area;
  const auto& P = pair.polycubePoints;
  out.triangleSide.assign(out.triangles.size(), 0);
  for (std::size_t t = 0; t < out.triangles.size(); ++t) {
    const int c = triangleChart[t];
    if (c < 0) continue;
    const double sheet = signedArea[sheets.find(c)];
    const int side = sheet > 0 ? 1 : sheet < 0 ? -1 : charts[c].sign;
    out.triangleSide[t] = side;
    if (side != charts[c].sign) {
      const auto& f = out.triangles[t];
      ++out.foldedTriangles;
      out.foldedArea += 0.5 * (P[f[1]] - P[f[0]]).cross(P[f[2]] - P[f[0]]).norm();
    }
  }
  if (out.foldedTriangles > 0)
    out.warnings.push_back(std::to_string(out.foldedTriangles) +
                           " polycube triangles face against the triangles around them on their "
                           "plane (the input polycube is folded there, area " +
                           num(out.foldedArea) +
                           " polycube units); they count as facing their plane's way");
}

}  // namespace

SnappedPolycube snapPolycube(const MeshPair& pair, const SnapOptions& options) {
  checkSnapOptions(options);
  const auto [lo, hi] = io::boundingBox(pair.polycubePoints);
  const double longest = (hi - lo).maxCoeff();
  if (!(longest > 0)) throw InputError(pair.polycubePath, 0, "the polycube is flat or empty");

  SnappedPolycube out;
  out.triangles = pair.boundary;
  std::vector<int> triangleChart;
  Unaligned unaligned;
  std::vector<std::pair<int, int>> opposed;
  std::vector<Chart> charts = buildCharts(pair, triangleChart, unaligned, opposed);
  out.charts = int(charts.size());
  out.unalignedTriangles = unaligned.count;
  out.unalignedArea = unaligned.area;
  if (unaligned.area > options.unalignedAreaFraction * unaligned.totalArea)
    throw InputError(pair.polycubePath, 0,
                     "the polycube is not axis-aligned: " + std::to_string(unaligned.count) +
                         " boundary triangles (" + num(unaligned.area / unaligned.totalArea * 100) +
                         "% of the surface) are more than 25 degrees off every axis, the largest "
                         "is triangle " +
                         std::to_string(unaligned.worst + 1),
                     "give a polycube whose faces are axis-aligned");
  checkAlignment(pair, options, longest, charts, triangleChart, out);

  std::vector<int> chartCluster(charts.size(), -1);
  std::array<std::vector<Cluster>, 3> clusters;
  for (int a = 0; a < 3; ++a) {
    clusters[a] = clusterAxis(charts, a, options.snapTolerance * longest, chartCluster);
    out.planesBefore[a] =
        std::size_t(std::count_if(charts.begin(), charts.end(), [a](const Chart& c) {
          return c.axis == a && !c.triangles.empty();
        }));
    if (clusters[a].size() < 2)
      throw InputError(pair.polycubePath, 0,
                       std::string("the polycube has fewer than two planes along ") + kAxis[a],
                       "the polycube must be a closed axis-aligned solid");
  }

  chooseTransform(pair, options, clusters, lo, longest, out);
  out.resolution = int(std::llround(longest * out.scale));
  checkConflicts(pair, options, clusters, lo, longest, out);
  const auto clusterPlane = mergePlanes(pair, clusters, out);
  moveVertices(pair, charts, triangleChart, chartCluster, clusterPlane, out);
  chartSides(pair, charts, triangleChart, opposed, out);
  return out;
}

}  // namespace polyfab::vdbcore
