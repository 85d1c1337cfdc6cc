#include <polyfab/fabrication/merge.h>
#include <polyfab/io/error.h>
#include <tbb/parallel_for.h>
#include <tbb/parallel_invoke.h>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <map>
#include <numeric>
#include <queue>
#include <tuple>
#include <unordered_map>
#include <unordered_set>

namespace polyfab::fabrication {

namespace {

bool nearlyLess(double a, double b) {
  return a < b - 1e-9 * std::max({std::abs(a), std::abs(b), 1.0});
}

std::vector<std::vector<std::pair<int, double>>> neighbourLists(const MergeGraph& g) {
  std::vector<std::vector<std::pair<int, double>>> nb(g.size());
  for (const auto& e : g.edges) {
    nb[e.a].emplace_back(e.b, e.area);
    nb[e.b].emplace_back(e.a, e.area);
  }
  for (auto& l : nb) std::sort(l.begin(), l.end());
  return nb;
}

// The connected components of @a g, each sorted, in order of their smallest node; @a comp the
// component of each node.
std::vector<std::vector<int>> connectedComponents(const MergeGraph& g, std::vector<int>& comp) {
  const auto nb = neighbourLists(g);
  comp.assign(g.size(), -1);
  std::vector<std::vector<int>> components;
  for (std::size_t s = 0; s < g.size(); ++s) {
    if (comp[s] >= 0) continue;
    components.emplace_back();
    std::vector<int> stack{int(s)};
    comp[s] = int(components.size() - 1);
    while (!stack.empty()) {
      const int x = stack.back();
      stack.pop_back();
      components.back().push_back(x);
      for (const auto& [m, a] : nb[std::size_t(x)])
        if (comp[std::size_t(m)] < 0) {
          comp[std::size_t(m)] = comp[s];
          stack.push_back(m);
        }
    }
    std::sort(components.back().begin(), components.back().end());
  }
  return components;
}

ClusterVerdict judge(const ClusterTest& test, const std::vector<int>& nodes) {
  ClusterVerdict v = test(nodes);
  if (nodes.size() == 1) v.fits = v.accept = true;  // a part is always its own cluster
  return v;
}

}  // namespace

bool Partition::betterThan(const Partition& o) const {
  if (clusters.size() != o.clusters.size()) return clusters.size() < o.clusters.size();
  if (nearlyLess(cost, o.cost)) return true;
  if (nearlyLess(o.cost, cost)) return false;
  return nearlyLess(cutArea, o.cutArea);
}

Partition makePartition(const MergeGraph& graph, const ClusterTest& test,
                        std::vector<std::vector<int>> clusters) {
  Partition p;
  std::vector<int> of(graph.size(), -1);
  for (auto& c : clusters) std::sort(c.begin(), c.end());
  clusters.erase(
      std::remove_if(clusters.begin(), clusters.end(), [](const auto& c) { return c.empty(); }),
      clusters.end());
  std::sort(clusters.begin(), clusters.end());
  for (std::size_t i = 0; i < clusters.size(); ++i) {
    for (int n : clusters[i]) of[n] = int(i);
    p.cost += judge(test, clusters[i]).cost;
  }
  for (const auto& e : graph.edges)
    if (of[e.a] != of[e.b]) p.cutArea += e.area;
  p.clusters = std::move(clusters);
  return p;
}

// ---------------------------------------------------------------------------------------------
// Greedy agglomeration and local moves.

namespace {

std::vector<int> unite(const std::vector<int>& a, const std::vector<int>& b) {
  std::vector<int> u;
  std::merge(a.begin(), a.end(), b.begin(), b.end(), std::back_inserter(u));
  return u;
}

}  // namespace

std::vector<std::vector<int>> agglomerate(const MergeGraph& g, const ClusterTest& test,
                                          int lowerBound) {
  const int n = int(g.size());
  int live = n;
  std::vector<std::vector<int>> members(n);
  std::vector<double> volume = g.volume;
  std::vector<int> version(n, 0);
  std::vector<std::map<int, double>> shared(n);  // cluster -> neighbour cluster -> area
  for (int i = 0; i < n; ++i) members[i] = {i};
  for (const auto& e : g.edges) {
    shared[e.a][e.b] += e.area;
    shared[e.b][e.a] += e.area;
  }
  using Item = std::tuple<double, int, int, int, int>;  // priority, -a, -b, version a, version b
  std::priority_queue<Item> queue;
  const auto push = [&](int a, int b) {
    if (a > b) std::swap(a, b);
    const double smaller = std::max(std::min(volume[a], volume[b]), 1e-300);
    queue.emplace(shared[a][b] / std::cbrt(smaller * smaller), -a, -b, version[a], version[b]);
  };
  for (int a = 0; a < n; ++a)
    for (const auto& [b, area] : shared[a])
      if (a < b) push(a, b);
  while (!queue.empty() && live > lowerBound) {
    const auto [priority, na, nb, va, vb] = queue.top();
    queue.pop();
    const int a = -na, b = -nb;
    if (members[a].empty() || members[b].empty() || version[a] != va || version[b] != vb) continue;
    std::vector<int> u = unite(members[a], members[b]);
    const ClusterVerdict verdict = judge(test, u);
    if (!verdict.fits || !verdict.accept) continue;
    members[a] = std::move(u);
    members[b].clear();
    --live;
    volume[a] += volume[b];
    ++version[a];
    for (const auto& [c, area] : shared[b]) {
      if (c == a) continue;
      shared[a][c] += area;
      shared[c][a] += area;
      shared[c].erase(b);
    }
    shared[a].erase(b);
    shared[b].clear();
    for (const auto& [c, area] : shared[a]) push(a, c);
  }
  return members;
}

namespace {

// The clusters after a trial to empty one of them, if it emptied.
struct Emptied {
  bool ok = false;
  std::vector<std::vector<int>> clusters;
  std::vector<int> of;
};

// Try to move every node of cluster @a c into adjacent other clusters (on copies).
Emptied emptyCluster(int c, const std::vector<std::vector<int>>& clusters,
                     const std::vector<int>& of,
                     const std::vector<std::vector<std::pair<int, double>>>& nb,
                     const ClusterTest& test) {
  Emptied result;
  std::vector<std::vector<int>> trial = clusters;
  std::vector<int> trialOf = of;
  std::vector<std::pair<int, int>> refused;  // (node, target): targets only grow in a trial
  // A node that every other cluster refused can never leave: the trial fails.
  std::size_t others = 0;
  for (std::size_t d = 0; d < clusters.size(); ++d)
    others += d != std::size_t(c) && !clusters[d].empty();
  std::map<int, std::size_t> refusals;  // node -> targets that refused it
  bool progress = true;
  while (!trial[c].empty() && progress) {
    progress = false;
    for (int node : std::vector<int>(trial[c])) {
      // Best target: the adjacent cluster sharing the most area with this node that accepts it.
      std::map<int, double> area;
      for (const auto& [m, a] : nb[node])
        if (trialOf[m] != c) area[trialOf[m]] += a;
      std::vector<std::pair<double, int>> order;
      for (const auto& [d, a] : area) order.emplace_back(-a, d);
      std::sort(order.begin(), order.end());
      for (const auto& [negArea, d] : order) {
        if (std::count(refused.begin(), refused.end(), std::make_pair(node, d))) continue;
        std::vector<int> u = unite(trial[d], {node});
        const ClusterVerdict v = judge(test, u);
        if (!v.fits) {
          refused.emplace_back(node, d);
          if (++refusals[node] == others) return result;
        }
        if (!v.fits || !v.accept) continue;
        trial[d] = std::move(u);
        trial[c].erase(std::find(trial[c].begin(), trial[c].end(), node));
        trialOf[node] = d;
        progress = true;
        break;
      }
    }
  }
  if (!trial[c].empty()) return result;
  result.ok = true;
  result.clusters = std::move(trial);
  result.of = std::move(trialOf);
  return result;
}

// Region growing: from each seed in @a order not yet taken, add the untaken neighbour sharing the
// most area with the cluster while the cluster stays acceptable.
std::vector<std::vector<int>> growRegions(const MergeGraph& g, const ClusterTest& test,
                                          const std::vector<int>& order) {
  const auto nb = neighbourLists(g);
  std::vector<int> of(g.size(), -1);
  std::vector<std::vector<int>> clusters;
  for (int seed : order) {
    if (of[seed] >= 0) continue;
    std::vector<int> c{seed};
    of[seed] = int(clusters.size());
    std::vector<int> rejected;  // fits are monotone: a node refused stays refused as c grows
    for (bool grown = true; grown;) {
      grown = false;
      std::map<int, double> area;
      for (int x : c)
        for (const auto& [m, a] : nb[x])
          if (of[m] < 0 && !std::count(rejected.begin(), rejected.end(), m)) area[m] += a;
      std::vector<std::pair<double, int>> candidates;
      for (const auto& [m, a] : area) candidates.emplace_back(-a, m);
      std::sort(candidates.begin(), candidates.end());
      for (const auto& [negArea, m] : candidates) {
        std::vector<int> u = unite(c, {m});
        const ClusterVerdict v = judge(test, u);
        if (!v.fits) rejected.push_back(m);
        if (!v.fits || !v.accept) continue;
        c = std::move(u);
        of[m] = int(clusters.size());
        grown = true;
        break;
      }
    }
    clusters.push_back(std::move(c));
  }
  return clusters;
}

// Breadth-first order from @a start (neighbours by id); nodes of other components appended in
// their own breadth-first orders.
std::vector<int> bfsOrder(const MergeGraph& g, int start) {
  const auto nb = neighbourLists(g);
  std::vector<int> order;
  std::vector<std::uint8_t> seen(g.size(), 0);
  const auto from = [&](int s) {
    std::size_t head = order.size();
    seen[s] = 1;
    order.push_back(s);
    for (; head < order.size(); ++head)
      for (const auto& [m, a] : nb[order[head]])
        if (!seen[m]) {
          seen[m] = 1;
          order.push_back(m);
        }
  };
  from(start);
  for (std::size_t s = 0; s < g.size(); ++s)
    if (!seen[s]) from(int(s));
  return order;
}

// Local moves until none helps: empty clusters into their neighbours, smallest first. Most
// trials fail and leave the clusters as they were, so the next one in order is tried beside
// each on another thread: taken when this one failed (the same state it was tried on), else
// tried again after it. The same moves as one trial at a time.
std::vector<std::vector<int>> improve(const MergeGraph& graph, const ClusterTest& test,
                                      std::vector<std::vector<int>> clusters, int lowerBound) {
  std::vector<int> of(graph.size());
  for (std::size_t c = 0; c < clusters.size(); ++c)
    for (int n : clusters[c]) of[n] = int(c);
  const auto nb = neighbourLists(graph);
  const std::size_t bound = std::size_t(std::max(lowerBound, 0));
  const auto commit = [&](Emptied& e) {
    clusters = std::move(e.clusters);
    of = std::move(e.of);
  };
  for (bool improved = true; improved;) {
    improved = false;
    std::vector<std::pair<std::size_t, int>> order;
    for (std::size_t c = 0; c < clusters.size(); ++c)
      if (!clusters[c].empty()) order.emplace_back(clusters[c].size(), int(c));
    std::sort(order.begin(), order.end());
    std::size_t live = order.size();
    const auto nextLive = [&](std::size_t i) {
      while (i < order.size() && clusters[std::size_t(order[i].second)].empty()) ++i;
      return i;
    };
    for (std::size_t i = nextLive(0); i < order.size();) {
      if (live <= bound) return clusters;  // none can go
      const std::size_t j = nextLive(i + 1);
      Emptied first, second;
      if (j < order.size())
        tbb::parallel_invoke(
            [&] { first = emptyCluster(order[i].second, clusters, of, nb, test); },
            [&] { second = emptyCluster(order[j].second, clusters, of, nb, test); });
      else
        first = emptyCluster(order[i].second, clusters, of, nb, test);
      if (first.ok) {
        commit(first);
        improved = true;
        --live;
        i = nextLive(i + 1);
        continue;
      }
      if (j < order.size() && second.ok) {
        commit(second);
        improved = true;
        --live;
      }
      i = nextLive(j + 1);
    }
  }
  return clusters;
}

}  // namespace

Partition mergeGreedy(const MergeGraph& graph, const ClusterTest& test, int lowerBound) {
  if (graph.size() == 0) return {};
  // Starts: agglomeration, and region growing from the largest node, from a peripheral node
  // (last in breadth-first order from node 0) and from the leaves (fewest neighbours first,
  // larger first among equals: each end, e.g. a finger, then takes its share of what it hangs on
  // instead of being left alone by a grown centre).
  std::vector<int> byVolume(graph.size());
  std::iota(byVolume.begin(), byVolume.end(), 0);
  std::stable_sort(byVolume.begin(), byVolume.end(),
                   [&](int a, int b) { return graph.volume[a] > graph.volume[b]; });
  const std::vector<int> fromZero = bfsOrder(graph, 0);
  const std::vector<int> fromEnd = bfsOrder(graph, fromZero.back());
  const auto nb = neighbourLists(graph);
  std::vector<int> leavesFirst = byVolume;
  std::stable_sort(leavesFirst.begin(), leavesFirst.end(),
                   [&](int a, int b) { return nb[a].size() < nb[b].size(); });
  const std::vector<int>* orders[3] = {&byVolume, &fromEnd, &leavesFirst};
  // The starts run concurrently (the test must be thread-safe); the best is taken in start
  // order, so the result does not depend on the threads.
  std::vector<Partition> results(4);
  tbb::parallel_for(0, 4, [&](int k) {
    std::vector<std::vector<int>> start =
        k == 0 ? agglomerate(graph, test, lowerBound) : growRegions(graph, test, *orders[k - 1]);
    results[std::size_t(k)] =
        makePartition(graph, test, improve(graph, test, std::move(start), lowerBound));
  });
  Partition best = std::move(results[0]);
  for (std::size_t k = 1; k < results.size(); ++k)
    if (results[k].betterThan(best)) best = std::move(results[k]);
  return best;
}

// ---------------------------------------------------------------------------------------------
// Branch and bound.

namespace {

struct Exact {
  Exact(const MergeGraph& graph, const ClusterTest& t, const MergeOptions& o, Partition start)
      : g(graph),
        test(t),
        options(o),
        nb(neighbourLists(graph)),
        local(graph.size(), -1),
        best(std::move(start)) {}

  const MergeGraph& g;
  const ClusterTest& test;
  const MergeOptions& options;
  std::vector<std::vector<std::pair<int, double>>> nb;
  std::vector<int> nodes;  // the component, local index -> node
  std::vector<int> local;  // node -> local index (-1 outside)
  std::vector<std::vector<int>> current;
  Partition best;
  long visited = 0;
  bool outOfBudget = false;
  // Every set's verdict once judged: the search asks for the same sets from many branches.
  std::unordered_map<std::uint32_t, ClusterVerdict> judged;
  // The sets a walk has seen: stamps over all 2^n sets for small n (sized once, a new stamp per
  // walk instead of clearing), a hash set above.
  struct Marks {
    std::vector<std::uint32_t> stamps;
    std::unordered_set<std::uint32_t> sparse;
    std::uint32_t stamp = 0;
    void newWalk(std::size_t nodes) {
      if (nodes > 20) {
        sparse.clear();
        return;
      }
      if (stamps.empty()) stamps.assign(std::size_t(1) << nodes, 0);
      if (++stamp == 0) {
        std::fill(stamps.begin(), stamps.end(), 0);
        stamp = 1;
      }
    }
    /// Whether @a set is new to this walk; marks it.
    bool mark(std::uint32_t set) {
      if (stamps.empty()) return sparse.insert(set).second;
      if (stamps[set] == stamp) return false;
      stamps[set] = stamp;
      return true;
    }
  };
  Marks queued, seen;

  double areaOut(std::uint32_t set, std::uint32_t open) const {
    double a = 0;
    for (std::size_t i = 0; i < nodes.size(); ++i) {
      if (!(set >> i & 1)) continue;
      for (const auto& [m, area] : nb[nodes[i]])
        if (local[m] >= 0 && ((open & ~set) >> local[m] & 1)) a += area;
    }
    return a;
  }

  std::vector<int> members(std::uint32_t set) const {
    std::vector<int> m;
    for (std::size_t i = 0; i < nodes.size(); ++i)
      if (set >> i & 1) m.push_back(nodes[i]);
    std::sort(m.begin(), m.end());
    return m;
  }

  // The sets one node larger than @a s within @a open, connected, in the order of s's nodes and
  // their neighbours.
  template <typename F>
  void forEachGrowth(std::uint32_t s, std::uint32_t open, F&& f) const {
    for (std::size_t i = 0; i < nodes.size(); ++i) {
      if (!(s >> i & 1)) continue;
      for (const auto& [m, area] : nb[nodes[i]]) {
        const int j = local[m];
        if (j < 0 || !(open >> j & 1) || (s >> j & 1)) continue;
        f(s | (1u << j));
      }
    }
  }

  // Whether removing one node from @a s leaves a set judged not to fit.
  static bool hasUnfitSubset(std::uint32_t s,
                             const std::unordered_map<std::uint32_t, ClusterVerdict>& verdicts) {
    for (std::uint32_t rest = s; rest; rest &= rest - 1) {
      const auto it = verdicts.find(s & ~(rest & -rest));
      if (it != verdicts.end() && !it->second.fits) return true;
    }
    return false;
  }

  // The verdicts of every set that growing {v} within @a open one neighbour at a time while it
  // fits reaches: level by level, each level's sets tested concurrently (the test is a pure
  // function of the set, so the verdicts do not depend on the threads).
  std::unordered_map<std::uint32_t, ClusterVerdict> reachable(int v, std::uint32_t open) {
    std::unordered_map<std::uint32_t, ClusterVerdict> verdicts;
    std::vector<std::uint32_t> level{1u << v};
    queued.newWalk(nodes.size());
    queued.mark(1u << v);
    while (!level.empty()) {
      // A set with a subset that does not fit does not fit either (fits is monotone): only the
      // others are tested, those judged before from the record.
      std::vector<ClusterVerdict> levelVerdicts(level.size());
      std::vector<std::size_t> tested;
      for (std::size_t i = 0; i < level.size(); ++i) {
        if (hasUnfitSubset(level[i], verdicts)) continue;
        const auto it = judged.find(level[i]);
        if (it != judged.end())
          levelVerdicts[i] = it->second;
        else
          tested.push_back(i);
      }
      tbb::parallel_for(std::size_t(0), tested.size(), [&](std::size_t k) {
        levelVerdicts[tested[k]] = judge(test, members(level[tested[k]]));
      });
      for (std::size_t i : tested) judged.emplace(level[i], levelVerdicts[i]);
      std::vector<std::uint32_t> next;
      for (std::size_t i = 0; i < level.size(); ++i) {
        verdicts.emplace(level[i], levelVerdicts[i]);
        if (!levelVerdicts[i].fits) continue;
        forEachGrowth(level[i], open, [&](std::uint32_t t) {
          if (queued.mark(t)) next.push_back(t);
        });
      }
      level = std::move(next);
    }
    return verdicts;
  }

  // Connected sets containing local node v within @a open, grown one neighbour at a time while
  // they fit; accepted ones are collected with their verdicts, in depth-first order.
  std::vector<std::pair<std::uint32_t, ClusterVerdict>> clustersFrom(int v, std::uint32_t open) {
    const auto verdicts = reachable(v, open);
    std::vector<std::pair<std::uint32_t, ClusterVerdict>> found;
    std::vector<std::uint32_t> stack{1u << v};
    seen.newWalk(nodes.size());
    seen.mark(1u << v);
    while (!stack.empty()) {
      const std::uint32_t s = stack.back();
      stack.pop_back();
      const ClusterVerdict& verdict = verdicts.at(s);
      if (!verdict.fits) continue;
      if (verdict.accept) found.emplace_back(s, verdict);
      forEachGrowth(s, open, [&](std::uint32_t t) {
        if (seen.mark(t)) stack.push_back(t);
      });
    }
    // Larger clusters first: good solutions early.
    std::stable_sort(found.begin(), found.end(), [](const auto& a, const auto& b) {
      return __builtin_popcount(a.first) > __builtin_popcount(b.first);
    });
    return found;
  }

  void search(std::uint32_t open, double cost, double cut) {
    if (++visited > options.exactBudget) {
      outOfBudget = true;
      return;
    }
    if (!open) {
      Partition p;
      p.clusters = current;
      p.cost = cost;
      p.cutArea = cut;
      if (p.betterThan(best)) best = std::move(p);
      return;
    }
    double rest = 0;
    for (std::size_t i = 0; i < nodes.size(); ++i)
      if (open >> i & 1) rest += g.volume[nodes[i]];
    std::size_t bound = current.size() + 1;
    if (options.capacity > 0)
      bound = current.size() +
              std::max<std::size_t>(1, std::size_t(std::ceil(rest / options.capacity - 1e-9)));
    if (bound > best.clusters.size()) return;
    // Every completion costs at least this (the rest's clusters at least its volume) and cuts at
    // least as much: if that cannot beat the best, neither can any completion.
    const double least = cost + (options.costCoversVolume ? rest * (1 - 1e-9) : 0);
    if (bound == best.clusters.size() && !nearlyLess(least, best.cost) &&
        (nearlyLess(best.cost, least) || !nearlyLess(cut, best.cutArea)))
      return;
    const int v = __builtin_ctz(open);
    for (const auto& [set, verdict] : clustersFrom(v, open)) {
      current.push_back(members(set));
      search(open & ~set, cost + verdict.cost, cut + areaOut(set, open));
      current.pop_back();
      if (outOfBudget) return;
    }
  }
};

}  // namespace

Partition mergeExact(const MergeGraph& graph, const ClusterTest& test, const Partition& start,
                     const MergeOptions& options) {
  if (graph.size() > 31)
    throw GeometryError("mergeExact() takes at most 31 nodes; use mergeClusters()");
  Exact e(graph, test, options, start);
  for (std::size_t i = 0; i < graph.size(); ++i) {
    e.local[i] = int(i);
    e.nodes.push_back(int(i));
  }
  const std::uint32_t all = graph.size() == 32 ? ~0u : (1u << graph.size()) - 1;
  e.search(all, 0, 0);
  Partition result = makePartition(graph, test, e.best.clusters);
  result.exact = !e.outOfBudget;
  return result;
}

// ---------------------------------------------------------------------------------------------
// Brute force and the dispatcher.

Partition mergeBruteForce(const MergeGraph& graph, const ClusterTest& test) {
  const int n = int(graph.size());
  if (n > 12) throw GeometryError("mergeBruteForce() takes at most 12 nodes");
  const auto nb = neighbourLists(graph);
  std::vector<int> label(n, 0);
  Partition best;
  bool have = false;
  const auto connected = [&](const std::vector<int>& block) {
    std::vector<int> stack{block[0]}, seen{block[0]};
    while (!stack.empty()) {
      const int x = stack.back();
      stack.pop_back();
      for (const auto& [m, a] : nb[x])
        if (std::binary_search(block.begin(), block.end(), m) &&
            std::find(seen.begin(), seen.end(), m) == seen.end()) {
          seen.push_back(m);
          stack.push_back(m);
        }
    }
    return seen.size() == block.size();
  };
  // Restricted growth strings: label[i] <= 1 + max(label[0..i-1]).
  std::function<void(int, int)> visit = [&](int i, int blocks) {
    if (i == n) {
      std::vector<std::vector<int>> clusters(blocks);
      for (int k = 0; k < n; ++k) clusters[label[k]].push_back(k);
      for (const auto& c : clusters) {
        if (!connected(c)) return;
        const ClusterVerdict v = judge(test, c);
        if (!v.fits || !v.accept) return;
      }
      Partition p = makePartition(graph, test, std::move(clusters));
      if (!have || p.betterThan(best)) best = std::move(p);
      have = true;
      return;
    }
    for (int l = 0; l <= blocks && l < n; ++l) {
      label[i] = l;
      visit(i + 1, std::max(blocks, l + 1));
    }
  };
  if (n > 0) visit(0, 0);
  best.exact = true;
  return best;
}

Partition mergeClusters(const MergeGraph& graph, const ClusterTest& test,
                        const MergeOptions& options) {
  Partition greedy = mergeGreedy(graph, test, options.lowerBound);
  // Components of the graph, each solved exactly when small enough.
  std::vector<int> comp;
  const std::vector<std::vector<int>> components = connectedComponents(graph, comp);
  std::vector<std::vector<int>> clusters;
  bool exact = true;
  for (const auto& nodes : components) {
    // The greedy clusters of this component.
    std::vector<std::vector<int>> mine;
    for (const auto& c : greedy.clusters)
      if (comp[c[0]] == comp[nodes[0]]) mine.push_back(c);
    if (int(nodes.size()) > std::min(options.exactLimit, 31)) {
      exact = false;
      clusters.insert(clusters.end(), mine.begin(), mine.end());
      continue;
    }
    // The component as its own graph, nodes renumbered.
    MergeGraph sub;
    std::vector<int> index(graph.size(), -1);
    for (std::size_t i = 0; i < nodes.size(); ++i) {
      index[nodes[i]] = int(i);
      sub.volume.push_back(graph.volume[nodes[i]]);
    }
    for (const auto& e : graph.edges)
      if (index[e.a] >= 0) sub.edges.push_back({index[e.a], index[e.b], e.area});
    const ClusterTest subTest = [&](const std::vector<int>& local) {
      std::vector<int> global;
      for (int l : local) global.push_back(nodes[l]);
      std::sort(global.begin(), global.end());
      return test(global);
    };
    for (auto& c : mine)
      for (int& x : c) x = index[x];
    const Partition start = makePartition(sub, subTest, mine);
    const Partition best = mergeExact(sub, subTest, start, options);
    exact = exact && best.exact;
    for (auto c : best.clusters) {
      for (int& x : c) x = nodes[x];
      clusters.push_back(c);
    }
  }
  Partition result = makePartition(graph, test, std::move(clusters));
  result.exact = exact;
  return result;
}

int clusterLowerBound(const MergeGraph& graph, const ClusterTest& test, double capacity,
                      int candidates) {
  if (graph.size() == 0) return 0;
  int bound = 1;
  if (capacity > 0) {
    const double total = std::accumulate(graph.volume.begin(), graph.volume.end(), 0.0);
    bound = std::max(bound, int(std::ceil(total / capacity - 1e-9)));
  }
  std::vector<int> order(graph.size());
  std::iota(order.begin(), order.end(), 0);
  std::stable_sort(order.begin(), order.end(),
                   [&](int a, int b) { return graph.volume[a] > graph.volume[b]; });
  order.resize(std::min<std::size_t>(order.size(), std::size_t(std::max(candidates, 0))));
  std::vector<int> apart;  // no two fit together
  for (int x : order) {
    bool ok = true;
    for (int y : apart) {
      std::vector<int> pair{std::min(x, y), std::max(x, y)};
      if (test(pair).fits) {
        ok = false;
        break;
      }
    }
    if (ok) apart.push_back(x);
  }
  bound = std::max(bound, int(apart.size()));
  // Clusters are connected: one per component at least; and two when the whole does not fit.
  std::vector<int> comp;
  bound = std::max(bound, int(connectedComponents(graph, comp).size()));
  if (bound < 2 && graph.size() > 1) {
    std::vector<int> all(graph.size());
    std::iota(all.begin(), all.end(), 0);
    if (!test(all).fits) bound = 2;
  }
  return bound;
}

}  // namespace polyfab::fabrication
