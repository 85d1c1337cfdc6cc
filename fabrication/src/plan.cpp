#include <polyfab/fabrication/interlock.h>
#include <polyfab/fabrication/plan.h>
#include <polyfab/fabrication/plates.h>
#include <polyfab/io/error.h>
#include <tbb/parallel_for.h>

#include <Eigen/Geometry>
#include <algorithm>
#include <chrono>
#include <cmath>
#include <map>
#include <mutex>
#include <numeric>
#include <optional>
#include <queue>
#include <tuple>
#include <unordered_map>

#include "hull_points.h"

namespace polyfab::fabrication {

const char* toString(MergeMode mode) {
  switch (mode) {
    case MergeMode::None:
      return "none";
    case MergeMode::Box:
      return "box";
    case MergeMode::Free:
      return "free";
  }
  return "free";
}

MergeMode mergeModeFromString(const std::string& name) {
  if (name == "none") return MergeMode::None;
  if (name == "box") return MergeMode::Box;
  if (name == "free") return MergeMode::Free;
  throw InputError("", 0, "unknown merge mode '" + name + "'", "use one of none, box, free");
}

std::optional<PlanOptions> planOptions(const PrintRequest& r) {
  if (r.printer.empty()) return std::nullopt;
  PlanOptions p;
  p.printer = parsePrinter(r.printer);
  unitScale(r.units);  // reject unknown units even with a model size
  p.scale.units = r.units;
  if (r.modelSize < 0 || !std::isfinite(r.modelSize))
    throw InputError("", 0, "the model size must be a positive length in mm",
                     "give the model's longest side, e.g. 300");
  p.scale.modelSize = r.modelSize;
  p.clearance = r.clearance;
  p.merge = mergeModeFromString(r.merge);
  p.minThickness = r.minThickness;
  p.support.overhangDegrees = r.overhang;
  usableVolume(p.printer, p.clearance);  // a clearance that leaves room
  return p;
}

std::vector<std::vector<int>> Plan::pieceCuboids() const {
  std::vector<std::vector<int>> out;
  for (const auto& p : pieces) out.push_back(p.cuboids);
  return out;
}

std::vector<Eigen::Vector3d> Plan::posedPoints(int piece) const {
  const PlannedPiece& p = pieces[piece];
  std::vector<Eigen::Vector3d> out;
  for (const auto& q : p.mesh.points) out.push_back(p.orientation.pose.apply(q));
  return out;
}

namespace {

void checkOptions(const PlanOptions& o) {
  if (!(std::isfinite(o.minThickness) && o.minThickness >= 0))
    throw InputError("", 0, "minimum thickness must be a non-negative length in mm",
                     "give e.g. --min-thickness 3");
  if (!(o.support.overhangDegrees >= 0 && o.support.overhangDegrees <= 90))
    throw InputError("", 0, "overhang angle must be between 0 and 90 degrees",
                     "give e.g. --overhang 45");
}

// The input pieces as nodes: their surfaces in mm, hull points, frame sums, and the graph with
// areas in mm^2.
struct Nodes {
  std::vector<PieceSoup> soups;
  /// Hull candidates of each piece, for the final boxes and poses (their principal axes too).
  std::vector<std::vector<Eigen::Vector3d>> hulls;
  /// The hull candidates less the vertices of flat closed fans (surfaceHullPoints()), for the
  /// fit verdicts, which see only the hull; and their extremes, for the boxes of unions.
  std::vector<std::vector<Eigen::Vector3d>> verdictHulls;
  std::vector<detail::HullExtremes> extremes;
  std::vector<FrameMoments> moments;
  std::vector<std::vector<int>> cuboids;  ///< of each node
  MergeGraph graph;
};

Nodes makeNodes(const mapping::Pieces& pieces, double mm) {
  Nodes n;
  const std::size_t count = pieces.pieces.size();
  n.soups.resize(count);
  n.hulls.resize(count);
  n.verdictHulls.resize(count);
  n.extremes.resize(count);
  n.moments.resize(count);
  n.graph.volume.resize(count);
  for (std::size_t i = 0; i < count; ++i) n.cuboids.push_back(pieces.pieces[i].cuboids);
  std::vector<std::map<int, double>> areas(count);  // per piece: higher neighbour -> area
  // Each piece on its own (any thread), gathered in piece order: the same result on any count.
  tbb::parallel_for(std::size_t(0), count, [&](std::size_t i) {
    PieceSoup soup = clusterSoup(pieces, {int(i)});
    for (auto& p : soup.points) p *= mm;
    for (std::size_t t = 0; t < soup.triangles.size(); ++t) {
      const int j = soup.neighbours[t];
      if (j > int(i)) areas[i][j] += triangleArea(soup, t);
    }
    n.graph.volume[i] = std::abs(soupVolume(soup));
    for (std::size_t k = 0; k < soup.points.size(); ++k)
      n.moments[i].add(soup.latticePoints[k], soup.points[k]);
    n.hulls[i] = detail::hullCandidates(soup.points);
    n.verdictHulls[i] =
        detail::hullCandidates(detail::surfaceHullPoints(soup.points, soup.triangles));
    n.extremes[i] = detail::hullExtremes(n.verdictHulls[i]);
    n.soups[i] = std::move(soup);
  });
  for (std::size_t i = 0; i < count; ++i)
    for (const auto& [j, a] : areas[i]) n.graph.edges.push_back({int(i), j, a});
  return n;
}

// Fit (and box, sliver) verdicts on unions of input pieces, memoized.
class Judge {
 public:
  Judge(const Nodes& nodes, const sweep::Decomposition& d, const PlanOptions& options,
        const Eigen::Vector3d& usable)
      : mNodes(nodes), mD(d), mOptions(options), mUsable(usable), mRemovability(d) {}

  struct Verdict {
    bool fits = false, box = false, sliver = false;
    std::uint8_t freeDirections = 0x3f;  ///< see Removability (free merges of a fitting set)
    double volume = 0, thickness = 0;
    BoxSearch search;
    Eigen::Matrix3d frame = Eigen::Matrix3d::Identity();
  };

  /// The least-volume fitting box of the members (all candidates), on their hull candidates.
  BoxSearch fullSearch(const std::vector<int>& members, const BoxSearchOptions& boxes) {
    const Verdict& v = (*this)(members);
    BoxSearch s = searchBoxes(points(members), v.frame, mUsable, boxes);
    if (!s.fits && v.fits) s = v.search;  // keep the verdict's own fitting box
    return s;
  }

  std::vector<Eigen::Vector3d> points(const std::vector<int>& members) const {
    std::vector<Eigen::Vector3d> out;
    for (int m : members) out.insert(out.end(), mNodes.hulls[m].begin(), mNodes.hulls[m].end());
    return out;
  }

  /// The verdict of the union of @a members. With @a acceptOnly (the merge's test of a cluster,
  /// which takes a fitting one only if it does not interlock), a union that interlocks is not
  /// searched for a turned fit: its verdict says fits (not known) and freeDirections 0, and is
  /// kept apart from the searched ones. The merge retries such a union when it grows, where the
  /// growth of a region met the same interlocked neighbours again at every step and searched
  /// each (kitty's bare mesh at 24 cells: 7,051 of 7,992 tests).
  const Verdict& operator()(const std::vector<int>& members, bool acceptOnly = false) {
    {
      const std::lock_guard<std::mutex> lock(mMutex);
      auto it = mMemo.find(members);
      if (it != mMemo.end()) return it->second;
      if (acceptOnly) {
        it = mInterlocked.find(members);
        if (it != mInterlocked.end()) return it->second;
      }
    }
    FrameMoments moments;
    double volume = 0;
    Parts parts;
    for (int m : members) {
      moments += mNodes.moments[m];
      volume += mNodes.graph.volume[m];
      parts.points.push_back(&mNodes.verdictHulls[m]);
      parts.extremes.push_back(&mNodes.extremes[m]);
    }
    Verdict v;
    v.frame = moments.frame();
    // A free merge's interlock test, computed once (the acceptOnly test needs it first).
    std::optional<std::uint8_t> free;
    const auto freeDirections = [&] {
      if (!free) free = mRemovability.freeDirections(cuboidsOf(members));
      return *free;
    };
    const auto interlocked = [&] {
      return acceptOnly && mOptions.merge == MergeMode::Free && members.size() > 1 &&
             freeDirections() == 0;
    };
    // The members' box to the bit: from the pass of the turned search below when the union
    // surely needs one (the box of its extreme points does not fit the lattice frame, and their
    // extents leave a turn possible), else from a pass over the runs of points that may reach
    // beyond those extreme points. The same box either way.
    const detail::FrameExtents seeds = detail::seedExtents(parts.points, parts.extremes, v.frame);
    std::optional<detail::FramedPoints> turned;
    detail::FrameExtents extents;
    if (!fitsIn(detail::frameBox(seeds, v.frame).size(), mUsable) && volume <= mUsable.prod() &&
        !interlocked() && !detail::noRotationFits(seeds, mUsable)) {
      // The members' hull candidates as they are: most are not the union's, but projecting
      // them all costs less than the 3D filter of the union (hullCandidates()) did.
      turned = detail::inFrame(parts.points, v.frame);
      extents = turned->extents;
    } else {
      extents = detail::frameExtents(parts.points, parts.extremes, v.frame, 3);
    }
    const OrientedBox framed = detail::frameBox(extents, v.frame);
    v.thickness = framed.size().minCoeff();
    v.sliver = v.thickness < mOptions.minThickness;
    v.search.smallest = v.search.fitting = framed;
    v.volume = framed.volume();
    std::array<int, 3> permutation;
    if (fitsIn(framed.size(), mUsable, &permutation)) {  // the lattice frame fits: done
      v.search.fits = v.fits = true;
      v.search.permutation = permutation;
    } else if (volume <= mUsable.prod()) {  // else it cannot fit: skip the search
      if (interlocked()) {
        v.fits = true;  // not known: the merge refuses it anyway
        v.freeDirections = 0;
        v.box = mOptions.merge == MergeMode::Box && isLatticeBox(members);
        const std::lock_guard<std::mutex> lock(mMutex);
        return mInterlocked.emplace(members, v).first->second;
      }
      // searchBoxes()'s fit test about the lattice frame's axes, 3 degree steps, settled first by
      // its rotation bound where it can be: on the box and the other keys' extents of the union's
      // extreme points (inside the true ones, and the bound is monotone in them; those of every
      // member's extreme points cost a third of the pass below on fandisk and spared it in 43 of
      // 490 tests), then on those of the hull candidates (the same as all the points').
      if (!detail::noRotationFits(extents, mUsable)) {
        if (!turned) turned = detail::inFrame(parts.points, v.frame);
        if (!detail::noRotationFits(turned->extents, mUsable)) {
          v.search = detail::firstFitAboutFrame(*turned, mUsable,
                                                std::min(mOptions.boxes.angleSamples, 30), framed);
          v.fits = v.search.fits;
          v.volume = v.search.fitting.volume();
        }
      }
    }
    v.box = mOptions.merge == MergeMode::Box && isLatticeBox(members);
    if (mOptions.merge == MergeMode::Free && v.fits && members.size() > 1)
      v.freeDirections = freeDirections();
    const std::lock_guard<std::mutex> lock(mMutex);  // another thread may have added it
    return mMemo.emplace(members, v).first->second;
  }

 private:
  // The members' hull points and their summaries, in member order.
  struct Parts {
    std::vector<const std::vector<Eigen::Vector3d>*> points;
    std::vector<const detail::HullExtremes*> extremes;
  };

  std::vector<int> cuboidsOf(const std::vector<int>& members) const {
    std::vector<int> out;
    for (int m : members) out.insert(out.end(), mNodes.cuboids[m].begin(), mNodes.cuboids[m].end());
    return out;
  }

  bool isLatticeBox(const std::vector<int>& members) const {
    Eigen::Vector3i lo = Eigen::Vector3i::Constant(INT32_MAX), hi = -lo;
    std::uint64_t cells = 0;
    for (int m : members)
      for (int c : mNodes.cuboids[m]) {
        const sweep::Cuboid& q = mD.cuboids[c];
        lo = lo.cwiseMin(q.min);
        hi = hi.cwiseMax(q.max);
        cells += q.volume();
      }
    const Eigen::Vector3i d = hi - lo;
    return cells == std::uint64_t(d[0]) * std::uint64_t(d[1]) * std::uint64_t(d[2]);
  }

  const Nodes& mNodes;
  const sweep::Decomposition& mD;
  const PlanOptions& mOptions;
  Eigen::Vector3d mUsable;
  Removability mRemovability;
  // A set's hash: one pass over it (a tree map compared long member lists at every level).
  struct MembersHash {
    std::size_t operator()(const std::vector<int>& members) const {
      std::uint64_t h = 1469598103934665603ull;
      for (int m : members) h = (h ^ std::uint64_t(std::uint32_t(m))) * 1099511628211ull;
      return std::size_t(h ^ (h >> 29));
    }
  };
  using Memo = std::unordered_map<std::vector<int>, Verdict, MembersHash>;
  Memo mMemo;         // node references stay valid on insertion
  Memo mInterlocked;  ///< acceptOnly verdicts not searched
  std::mutex mMutex;
};

std::vector<int> unite(std::vector<int> a, const std::vector<int>& b) {
  a.insert(a.end(), b.begin(), b.end());
  std::sort(a.begin(), a.end());
  return a;
}

// Merge every sliver group into the neighbour group sharing the most area whose union fits
// (in box mode a box-keeping neighbour first). Groups are sets of input pieces.
std::vector<std::vector<int>> mergeSlivers(const Nodes& nodes, Judge& judge, MergeMode mode) {
  const std::size_t n = nodes.graph.size();
  std::vector<int> group(n);
  std::iota(group.begin(), group.end(), 0);
  std::vector<std::vector<int>> members(n);
  for (std::size_t i = 0; i < n; ++i) members[i] = {int(i)};
  for (bool changed = true; changed;) {
    changed = false;
    for (std::size_t g = 0; g < n; ++g) {
      if (members[g].empty() || !judge(members[g]).sliver) continue;
      std::map<int, double> shared;
      for (const auto& e : nodes.graph.edges) {
        const int ga = group[e.a], gb = group[e.b];
        if (ga == gb) continue;
        if (ga == int(g)) shared[gb] += e.area;
        if (gb == int(g)) shared[ga] += e.area;
      }
      int best = -1;
      double bestKey = -1;
      for (const auto& [h, a] : shared) {
        const auto& v = judge(unite(members[g], members[h]));
        if (!v.fits) continue;
        const double key = a + (mode == MergeMode::Box && v.box ? 1e300 : 0);
        if (key > bestKey) {
          bestKey = key;
          best = h;
        }
      }
      if (best < 0) continue;
      for (int m : members[g]) group[m] = best;
      members[best] = unite(members[best], members[g]);
      members[g].clear();
      changed = true;
    }
  }
  std::vector<std::vector<int>> out;
  for (auto& m : members)
    if (!m.empty()) out.push_back(std::move(m));
  return out;
}

MergeGraph contract(const MergeGraph& graph, const std::vector<std::vector<int>>& groups);

// With free merges, a large graph first becomes fewer, coarser nodes: groups agglomerated
// (agglomerate(), merge.h: pairs by shared area over the smaller one's volume^(2/3)) while the
// union's box in the model's axes fits a sixth of the printer along every side and the
// merge accepts the union (it fits and does not interlock). Each such node lies far inside the
// printer, so the search loses little by keeping it whole, and it sees fewer nodes: every union
// test reads all of its members' hull points. A third of the printer was faster still but cost
// pieces (a blob at 16 cells: 8 became 12). Not in box mode, where boxes made early block the
// larger boxes the search would find (kitty-tet's bare mesh at 20 cells: 153 became 232).
std::vector<std::vector<int>> coarsen(const Nodes& nodes, Judge& judge, MergeMode mode,
                                      const std::vector<std::vector<int>>& groups,
                                      const Eigen::Vector3d& usable, std::size_t above) {
  if (groups.size() <= above || mode != MergeMode::Free) return groups;
  std::vector<Eigen::AlignedBox3d> box(groups.size());
  for (std::size_t k = 0; k < groups.size(); ++k)
    for (int m : groups[k])
      for (const auto& p : nodes.verdictHulls[std::size_t(m)]) box[k].extend(p);
  Eigen::Vector3d limit = usable / 6;
  std::sort(limit.data(), limit.data() + 3);
  const ClusterTest test = [&](const std::vector<int>& g) {
    Eigen::AlignedBox3d both;
    std::vector<int> m;
    for (int k : g) {
      both.extend(box[std::size_t(k)]);
      m.insert(m.end(), groups[std::size_t(k)].begin(), groups[std::size_t(k)].end());
    }
    Eigen::Vector3d size = both.sizes();
    std::sort(size.data(), size.data() + 3);
    if (!(size.array() <= limit.array()).all()) return ClusterVerdict{false, false, 0};
    std::sort(m.begin(), m.end());
    const auto& v = judge(m);
    return ClusterVerdict{v.fits, v.fits && v.freeDirections != 0, v.volume};
  };
  std::vector<std::vector<int>> out;
  for (const auto& cluster : agglomerate(contract(nodes.graph, groups), test)) {
    if (cluster.empty()) continue;
    std::vector<int> m;
    for (int k : cluster)
      m.insert(m.end(), groups[std::size_t(k)].begin(), groups[std::size_t(k)].end());
    std::sort(m.begin(), m.end());
    out.push_back(std::move(m));
  }
  return out;
}

// The nodes that @a groups of @a fine ones make: their hull candidates those of the members'
// (the same hulls, fewer points to read), frame sums, cuboids and graph.
Nodes coarseNodes(const Nodes& fine, const std::vector<std::vector<int>>& groups) {
  Nodes n;
  const std::size_t count = groups.size();
  n.hulls.resize(count);
  n.verdictHulls.resize(count);
  n.extremes.resize(count);
  n.moments.resize(count);
  n.cuboids.resize(count);
  tbb::parallel_for(std::size_t(0), count, [&](std::size_t k) {
    std::vector<Eigen::Vector3d> verdict;
    for (int m : groups[k]) {
      const auto i = std::size_t(m);
      verdict.insert(verdict.end(), fine.verdictHulls[i].begin(), fine.verdictHulls[i].end());
      n.moments[k] += fine.moments[i];
      n.cuboids[k].insert(n.cuboids[k].end(), fine.cuboids[i].begin(), fine.cuboids[i].end());
    }
    n.verdictHulls[k] = detail::hullCandidates(verdict);
    n.extremes[k] = detail::hullExtremes(n.verdictHulls[k]);
  });
  n.graph = contract(fine.graph, groups);
  return n;
}

// The graph of groups.
MergeGraph contract(const MergeGraph& graph, const std::vector<std::vector<int>>& groups) {
  std::vector<int> of(graph.size());
  MergeGraph g;
  for (std::size_t k = 0; k < groups.size(); ++k) {
    double v = 0;
    for (int m : groups[k]) {
      of[m] = int(k);
      v += graph.volume[m];
    }
    g.volume.push_back(v);
  }
  std::map<std::pair<int, int>, double> area;
  for (const auto& e : graph.edges) {
    const int a = of[e.a], b = of[e.b];
    if (a != b) area[{std::min(a, b), std::max(a, b)}] += e.area;
  }
  for (const auto& [key, a] : area) g.edges.push_back({key.first, key.second, a});
  return g;
}

// Each next piece: the unplaced one sharing the most area with those placed (largest first).
std::vector<AssemblyStep> assemblyOrder(const std::vector<PlannedPiece>& pieces) {
  const std::size_t n = pieces.size();
  std::vector<std::map<int, double>> shared(n);
  for (std::size_t i = 0; i < n; ++i)
    for (std::size_t t = 0; t < pieces[i].mesh.triangles.size(); ++t)
      if (pieces[i].mesh.neighbours[t] >= 0)
        shared[i][pieces[i].mesh.neighbours[t]] += triangleArea(pieces[i].mesh, t);
  std::vector<std::uint8_t> placed(n, 0);
  std::vector<AssemblyStep> order;
  while (order.size() < n) {
    int next = -1;
    double bestArea = -1, bestVolume = -1;
    for (std::size_t i = 0; i < n; ++i) {
      if (placed[i]) continue;
      double a = 0;
      for (const auto& [j, area] : shared[i])
        if (placed[j]) a += area;
      // A new component starts from its largest piece.
      if (a > bestArea || (a == bestArea && pieces[i].volume > bestVolume)) {
        bestArea = a;
        bestVolume = pieces[i].volume;
        next = int(i);
      }
    }
    AssemblyStep step;
    step.piece = next;
    for (const auto& [j, area] : shared[next])
      if (placed[j]) step.touches.emplace_back(j, area);
    placed[next] = 1;
    order.push_back(std::move(step));
  }
  return order;
}

}  // namespace

Plan makePlan(const mapping::Pieces& pieces, const sweep::Decomposition& decomposition,
              const PlanOptions& options) {
  const auto start = std::chrono::steady_clock::now();
  checkOptions(options);
  Plan plan;
  plan.printer = options.printer;
  plan.clearance = options.clearance;
  plan.merge = options.merge;
  plan.usable = usableVolume(options.printer, options.clearance);
  plan.millimetresPerUnit = millimetresPerUnit(pieces.points, options.scale);
  plan.piecesBefore = pieces.pieces.size();
  const Nodes nodes = makeNodes(pieces, plan.millimetresPerUnit);
  Judge judge(nodes, decomposition, options, plan.usable);
  const ClusterTest pieceTest = [&](const std::vector<int>& m) {
    const auto& v = judge(m);
    return ClusterVerdict{v.fits, v.fits, v.volume};
  };
  plan.lowerBound = clusterLowerBound(nodes.graph, pieceTest, plan.usable.prod());

  // Slivers first, then the merge over the groups they leave (of a large graph: over coarser
  // nodes, judged on their own hull candidates).
  const std::vector<std::vector<int>> slivered = mergeSlivers(nodes, judge, options.merge);
  const std::vector<std::vector<int>> groups =
      coarsen(nodes, judge, options.merge, slivered, plan.usable, options.coarsenAbove);
  const bool coarse = groups.size() < slivered.size();
  const Nodes level = coarse ? coarseNodes(nodes, groups) : Nodes{};
  std::optional<Judge> levelJudge;
  if (coarse) levelJudge.emplace(level, decomposition, options, plan.usable);
  const MergeGraph graph = coarse ? level.graph : contract(nodes.graph, groups);
  plan.searchNodes = graph.size();
  // The merge's test: on the coarse nodes themselves, or on the members of the groups.
  const auto groupVerdict = [&](const std::vector<int>& g) -> const Judge::Verdict& {
    if (coarse) return (*levelJudge)(g, true);
    std::vector<int> m;
    for (int k : g) m.insert(m.end(), groups[k].begin(), groups[k].end());
    std::sort(m.begin(), m.end());
    return judge(m, true);
  };
  const ClusterTest groupTest = [&](const std::vector<int>& g) {
    const auto& v = groupVerdict(g);
    // Free merges must not interlock (interlock.h), box merges must stay lattice boxes.
    const bool accept = (options.merge == MergeMode::Free && v.freeDirections != 0) ||
                        (options.merge == MergeMode::Box && v.box) || g.size() == 1;
    return ClusterVerdict{v.fits, v.fits && accept, v.volume};
  };
  Partition partition;
  if (options.merge == MergeMode::None) {
    std::vector<std::vector<int>> singles;
    for (std::size_t k = 0; k < groups.size(); ++k) singles.push_back({int(k)});
    partition = makePartition(graph, groupTest, singles);
    partition.exact = true;
  } else {
    MergeOptions search = options.search;
    search.capacity = plan.usable.prod();
    search.costCoversVolume = true;  // the cost is a box around the cluster
    search.lowerBound = plan.lowerBound;
    partition = mergeClusters(graph, groupTest, search);
  }
  plan.exact = partition.exact;

  // The plan pieces.
  std::vector<int> clusterOf(pieces.pieces.size(), -1);
  std::vector<std::vector<int>> sources;
  for (const auto& c : partition.clusters) {
    std::vector<int> m;
    for (int k : c) m.insert(m.end(), groups[k].begin(), groups[k].end());
    std::sort(m.begin(), m.end());
    for (int x : m) clusterOf[x] = int(sources.size());
    sources.push_back(std::move(m));
  }
  const SupportEstimator estimator;
  OrientOptions orient;
  orient.support = options.support;
  orient.clearance = options.clearance;
  orient.angleSamples = options.boxes.angleSamples;
  // The merge's own verdicts and the least fitting boxes, then every piece, each in parallel
  // (the judge is thread-safe, and every result a function of its piece alone).
  std::vector<Judge::Verdict> verdicts(sources.size());
  std::vector<BoxSearch> full(sources.size());
  std::vector<std::vector<Eigen::Vector3d>> hulls(sources.size());
  tbb::parallel_for(std::size_t(0), sources.size(), [&](std::size_t k) {
    verdicts[k] = judge(sources[k]);
    full[k] = judge.fullSearch(sources[k], options.boxes);
    hulls[k] = detail::hullCandidates(judge.points(sources[k]));  // the poses need only these
  });
  plan.pieces.resize(sources.size());
  tbb::parallel_for(std::size_t(0), sources.size(), [&](std::size_t k) {
    PlannedPiece& p = plan.pieces[k];
    p.id = int(k);
    p.sources = sources[k];
    for (int s : p.sources)
      p.cuboids.insert(p.cuboids.end(), pieces.pieces[s].cuboids.begin(),
                       pieces.pieces[s].cuboids.end());
    std::sort(p.cuboids.begin(), p.cuboids.end());
    p.mesh = clusterSoup(pieces, p.sources, clusterOf);
    for (auto& q : p.mesh.points) q *= plan.millimetresPerUnit;
    p.volume = std::abs(soupVolume(p.mesh));
    p.box = full[k].fitting;
    p.thickness = verdicts[k].thickness;
    p.sliver = verdicts[k].sliver;
    p.freeDirections = verdicts[k].freeDirections;
    p.orientation = chooseOrientation(p.mesh, verdicts[k].frame, plan.usable, estimator, orient,
                                      &full[k], nullptr, &hulls[k]);
    p.fits = p.orientation.fits;
  });
  for (const auto& p : plan.pieces) {
    if (p.sliver) plan.slivers.push_back(p.id);
    if (!p.orientation.fits) plan.unfitting.push_back(p.id);
  }

  // Plates: the poses put footprints at (clearance, clearance); move them to their places.
  std::vector<Eigen::Vector2d> footprints;
  for (const auto& p : plan.pieces) footprints.push_back(p.orientation.size.head<2>());
  const Packing packing = packPlates(footprints, options.printer.size.head<2>(), options.clearance);
  plan.plates = packing.plates;
  for (std::size_t k = 0; k < plan.pieces.size(); ++k) {
    PlannedPiece& p = plan.pieces[k];
    p.plate = packing.placements[k].plate;
    p.orientation.pose.translation.head<2>() +=
        packing.placements[k].corner - Eigen::Vector2d::Constant(options.clearance);
  }
  plan.assembly = assemblyOrder(plan.pieces);
  plan.milliseconds =
      std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - start).count();
  return plan;
}

}  // namespace polyfab::fabrication
