// The merge searches against their brute-force twin on small random graphs.
#include <gtest/gtest.h>
#include <polyfab/fabrication/merge.h>
#include <tbb/global_control.h>

#include <algorithm>
#include <iostream>
#include <random>
#include <set>

namespace {

namespace fab = polyfab::fabrication;

// A random connected graph: a random spanning tree plus extra edges; node "volumes" 1..9.
fab::MergeGraph randomGraph(std::mt19937& rng, int n, int extra) {
  fab::MergeGraph g;
  std::uniform_int_distribution<int> vol(1, 9), area(1, 5);
  for (int i = 0; i < n; ++i) g.volume.push_back(vol(rng));
  std::set<std::pair<int, int>> edges;
  for (int i = 1; i < n; ++i) edges.insert({std::uniform_int_distribution<int>(0, i - 1)(rng), i});
  for (int k = 0; k < extra; ++k) {
    int a = std::uniform_int_distribution<int>(0, n - 1)(rng);
    int b = std::uniform_int_distribution<int>(0, n - 1)(rng);
    if (a != b) edges.insert({std::min(a, b), std::max(a, b)});
  }
  for (const auto& [a, b] : edges) g.edges.push_back({a, b, double(area(rng))});
  return g;
}

// Monotone test: total volume within capacity and at most @a span distinct node ids apart
// (a stand-in for a shape constraint); cost = volume squared sum (compactness-like).
fab::ClusterTest capacityTest(const fab::MergeGraph& g, double capacity, int span) {
  return [&g, capacity, span](const std::vector<int>& nodes) {
    double v = 0;
    for (int n : nodes) v += g.volume[n];
    const bool fits = v <= capacity && nodes.back() - nodes.front() <= span;
    return fab::ClusterVerdict{fits, fits, v * v};
  };
}

TEST(Merge, ExactEqualsBruteForceOnRandomGraphs) {
  std::mt19937 rng(12345);
  int proven = 0;
  for (int trial = 0; trial < 60; ++trial) {
    const int n = 4 + trial % 6;  // 4..9 nodes
    const fab::MergeGraph g = randomGraph(rng, n, n / 2);
    const double capacity = 8 + trial % 10;
    const auto test = capacityTest(g, capacity, 3 + trial % 4);
    const fab::Partition brute = fab::mergeBruteForce(g, test);
    std::vector<std::vector<int>> singles;
    for (int i = 0; i < n; ++i) singles.push_back({i});
    fab::MergeOptions options;
    options.capacity = capacity;
    const fab::Partition exact =
        fab::mergeExact(g, test, fab::makePartition(g, test, singles), options);
    ASSERT_TRUE(exact.exact);
    EXPECT_EQ(exact.clusters.size(), brute.clusters.size()) << "trial " << trial;
    EXPECT_NEAR(exact.cost, brute.cost, 1e-9) << "trial " << trial;
    EXPECT_NEAR(exact.cutArea, brute.cutArea, 1e-9) << "trial " << trial;
    const fab::Partition both = fab::mergeClusters(g, test, options);
    EXPECT_EQ(both.clusters.size(), brute.clusters.size()) << "trial " << trial;
    EXPECT_TRUE(both.exact);
    // The greedy never beats the optimum, and the bound never exceeds it.
    EXPECT_GE(fab::mergeGreedy(g, test).clusters.size(), brute.clusters.size());
    EXPECT_LE(fab::clusterLowerBound(g, test, capacity), int(brute.clusters.size()));
    proven += exact.clusters.size() < std::size_t(n);
  }
  EXPECT_GT(proven, 30);  // the test graphs do merge
}

// Costs like the plan's (a box around the cluster: its volume plus some waste that depends on
// the set), so that many partitions come close: with costCoversVolume, and with the sets that
// contain an unfit set left untested, the search must find the brute-force optimum with fewer
// tests.
TEST(Merge, ExactBoundsKeepTheOptimumWithFewerTests) {
  std::mt19937 rng(777);
  long calls[2] = {0, 0};
  for (int trial = 0; trial < 60; ++trial) {
    const int n = 5 + trial % 6;  // 5..10 nodes
    const fab::MergeGraph g = randomGraph(rng, n, n / 2);
    const double capacity = 10 + trial % 12;
    const int span = 3 + trial % 5;
    long counted = 0;
    const fab::ClusterTest test = [&](const std::vector<int>& nodes) {
      ++counted;
      double v = 0;
      unsigned hash = 2166136261u;
      for (int x : nodes) {
        v += g.volume[x];
        hash = (hash ^ unsigned(x + 1)) * 16777619u;
      }
      const bool fits = v <= capacity && nodes.back() - nodes.front() <= span;
      return fab::ClusterVerdict{fits, fits, v + double(hash % 4) / 2};
    };
    const fab::Partition brute = fab::mergeBruteForce(g, test);
    std::vector<std::vector<int>> singles;
    for (int i = 0; i < n; ++i) singles.push_back({i});
    for (bool bound : {false, true}) {
      fab::MergeOptions options;
      options.capacity = capacity;
      options.costCoversVolume = bound;
      counted = 0;
      const fab::Partition exact =
          fab::mergeExact(g, test, fab::makePartition(g, test, singles), options);
      calls[bound] += counted;
      ASSERT_TRUE(exact.exact);
      EXPECT_EQ(exact.clusters.size(), brute.clusters.size()) << "trial " << trial;
      EXPECT_NEAR(exact.cost, brute.cost, 1e-9) << "trial " << trial << " bound " << bound;
      EXPECT_NEAR(exact.cutArea, brute.cutArea, 1e-9) << "trial " << trial << " bound " << bound;
    }
  }
  EXPECT_LT(calls[1], calls[0]);  // the volume bound does prune
}

// A lower bound lets the greedy stop where no merge or emptied cluster can succeed: with the
// brute-force optimum's count as the bound it finds the same partition as without one, testing
// fewer sets (counted over all trials; the greedy reaches the optimum on many of them).
TEST(Merge, GreedyStopsAtTheLowerBoundWithTheSamePartition) {
  std::mt19937 rng(4242);
  long calls[2] = {0, 0};
  int atBound = 0;
  for (int trial = 0; trial < 60; ++trial) {
    const int n = 6 + trial % 6;  // 6..11 nodes
    const fab::MergeGraph g = randomGraph(rng, n, n / 2);
    const double capacity = 9 + trial % 10;
    const auto inner = capacityTest(g, capacity, 3 + trial % 5);
    long counted = 0;
    const fab::ClusterTest test = [&](const std::vector<int>& nodes) {
      ++counted;
      return inner(nodes);
    };
    const int optimum = int(fab::mergeBruteForce(g, test).clusters.size());
    fab::Partition result[2];
    for (int bounded : {0, 1}) {
      counted = 0;
      result[bounded] = fab::mergeGreedy(g, test, bounded ? optimum : 0);
      calls[bounded] += counted;
    }
    EXPECT_EQ(result[1].clusters, result[0].clusters) << "trial " << trial;
    EXPECT_NEAR(result[1].cost, result[0].cost, 1e-12) << "trial " << trial;
    atBound += int(result[0].clusters.size()) == optimum;
  }
  EXPECT_GT(atBound, 20);
  EXPECT_LT(calls[1], calls[0]);
  std::cout << "greedy tests: " << calls[0] << " without the bound, " << calls[1] << " with it; "
            << atBound << " of 60 at the optimum\n";
}

// The bound's cheap parts on hand-made graphs: clusters are connected (two components need two),
// and a whole that does not fit needs two even when every pair fits and the volume fits.
TEST(Merge, LowerBoundCountsComponentsAndAWholeThatDoesNotFit) {
  fab::MergeGraph path;  // 0 - 1 - 2 - 3, volumes 1
  path.volume = {1, 1, 1, 1};
  path.edges = {{0, 1, 1}, {1, 2, 1}, {2, 3, 1}};
  const auto fitsUpTo = [](std::size_t most) {
    return [most](const std::vector<int>& nodes) {
      const bool fits = nodes.size() <= most;
      return fab::ClusterVerdict{fits, fits, double(nodes.size())};
    };
  };
  EXPECT_EQ(fab::clusterLowerBound(path, fitsUpTo(4), 100), 1);
  EXPECT_EQ(fab::clusterLowerBound(path, fitsUpTo(3), 100), 2);  // every pair fits, not all
  EXPECT_EQ(fab::mergeBruteForce(path, fitsUpTo(3)).clusters.size(), 2u);
  fab::MergeGraph apart = path;  // 0 - 1   2 - 3
  apart.edges = {{0, 1, 1}, {2, 3, 1}};
  EXPECT_EQ(fab::clusterLowerBound(apart, fitsUpTo(4), 100), 2);
  EXPECT_EQ(fab::mergeBruteForce(apart, fitsUpTo(4)).clusters.size(), 2u);
  EXPECT_EQ(fab::clusterLowerBound(path, fitsUpTo(4), 1.5), 3);  // the volume bound still rules
}

// The greedy's starts and its speculative trials (the next cluster emptied beside each on
// another thread) give the partition of one thread on any thread count.
TEST(Merge, GreedyIsTheSameOnOneThreadAndOnAll) {
  std::mt19937 rng(99);
  int improved = 0;
  for (int trial = 0; trial < 40; ++trial) {
    const int n = 20 + trial;
    const fab::MergeGraph g = randomGraph(rng, n, n);
    const auto test = capacityTest(g, 12 + trial % 9, 4 + trial % 7);
    fab::Partition one;
    {
      tbb::global_control single(tbb::global_control::max_allowed_parallelism, 1);
      one = fab::mergeGreedy(g, test, trial % 3);
    }
    const fab::Partition all = fab::mergeGreedy(g, test, trial % 3);
    EXPECT_EQ(all.clusters, one.clusters) << "trial " << trial;
    EXPECT_EQ(all.cost, one.cost) << "trial " << trial;
    improved += all.clusters.size() < std::size_t(n);
  }
  EXPECT_EQ(improved, 40);
}

TEST(Merge, GreedyPartitionIsValidOnALargeGraph) {
  std::mt19937 rng(7);
  const fab::MergeGraph g = randomGraph(rng, 200, 200);
  const auto test = capacityTest(g, 30, 1000);
  const fab::Partition p = fab::mergeClusters(g, test);
  std::vector<int> seen(200, 0);
  for (const auto& c : p.clusters) {
    EXPECT_TRUE(test(c).fits);
    for (int x : c) ++seen[x];
  }
  EXPECT_EQ(std::count(seen.begin(), seen.end(), 1), 200);
  const int bound = fab::clusterLowerBound(g, test, 30);
  EXPECT_LE(bound, int(p.clusters.size()));
  EXPECT_LT(p.clusters.size(), 200u / 2);
  std::cout << "greedy on 200 nodes: " << p.clusters.size() << " clusters, lower bound " << bound
            << "\n";
}

TEST(Merge, BoxLikeAcceptanceIsNotMonotone) {
  // A path 0-1-2 where only {0,1,2} and singletons are accepted (as with lattice boxes).
  fab::MergeGraph g;
  g.volume = {1, 1, 1};
  g.edges = {{0, 1, 1}, {1, 2, 1}};
  const fab::ClusterTest test = [](const std::vector<int>& n) {
    return fab::ClusterVerdict{true, n.size() != 2, 0};
  };
  EXPECT_EQ(fab::mergeBruteForce(g, test).clusters.size(), 1u);
  EXPECT_EQ(fab::mergeClusters(g, test).clusters.size(), 1u);
}

}  // namespace
