#pragma once
/// @file merge.h
/// @brief Merge adjacent parts into as few clusters as possible, each acceptable to a test (for
///        the plan: the union fits the printer): a set partition problem over the adjacency graph.

#include <functional>
#include <vector>

namespace polyfab::fabrication {

/// @brief The adjacency graph of the parts to merge.
struct MergeGraph {
  struct Edge {
    int a = 0, b = 0;  ///< node ids, a < b, each pair once
    double area = 0;   ///< interface area between them
  };
  std::vector<double> volume;  ///< per node
  std::vector<Edge> edges;
  std::size_t size() const { return volume.size(); }
};

/// @brief What a ClusterTest says about a set of nodes.
struct ClusterVerdict {
  /// The set can lie inside one cluster. Must be monotone: false for a set means false for every
  /// superset (true of "fits the printer"), which is what lets the searches prune.
  bool fits = false;
  /// The set may be a cluster by itself (fits, plus e.g. "is a lattice box"; need not be monotone).
  bool accept = false;
  double cost = 0;  ///< compactness cost of the cluster (the plan: its oriented box volume)
};

/// @brief Judges a sorted set of node ids. Singletons are always allowed as clusters. Called
///        from several threads at once (mergeGreedy() runs its starts concurrently): it must be
///        thread-safe and a pure function of the set.
using ClusterTest = std::function<ClusterVerdict(const std::vector<int>& nodes)>;

/// @brief A partition and its objective: (count, compactness cost, cut area), lexicographic.
struct Partition {
  std::vector<std::vector<int>> clusters;  ///< sorted nodes; clusters ordered by smallest node
  double cost = 0;                         ///< sum of cluster costs
  double cutArea = 0;                      ///< area of edges between different clusters
  bool exact = false;                      ///< proven optimal by mergeExact()
  /// Lexicographic objective with a relative tolerance on the real-valued parts.
  bool betterThan(const Partition& other) const;
};

/// @brief Options of mergeClusters().
struct MergeOptions {
  int exactLimit = 16;         ///< graphs (components) up to this size get mergeExact()
  long exactBudget = 2000000;  ///< search nodes before mergeExact() gives up
  double capacity = 0;         ///< max cluster volume (0 = unknown): the count bound
  /// Every cluster's cost is at least the sum of its nodes' volumes (the plan: a piece's box
  /// holds the piece), so the rest of a partial partition costs at least the rest's volume: a
  /// bound that lets mergeExact() drop partial partitions that cannot beat the best one.
  bool costCoversVolume = false;
  /// No partition has fewer clusters (e.g. clusterLowerBound()): a greedy start that reaches
  /// it stops trying to merge or empty clusters, which could only fail.
  int lowerBound = 0;
};

/// @brief Recompute cost and cut area of @a clusters and order them canonically.
Partition makePartition(const MergeGraph& graph, const ClusterTest& test,
                        std::vector<std::vector<int>> clusters);

/// @brief Greedy agglomeration: clusters start as the nodes; adjacent pairs are merged in order
///        of shared area over the smaller one's volume^(2/3), each union merged if the test
///        accepts it (tested when popped; a cluster's pairs are queued again when it grows).
/// @return per node index, the members of the cluster kept there (empty where it was merged
///         into another), each sorted
std::vector<std::vector<int>> agglomerate(const MergeGraph& graph, const ClusterTest& test,
                                          int lowerBound = 0);

/// @brief Four starts, run concurrently: greedy agglomeration (pairs by shared area over the
///        smaller part's volume^(2/3), tested when popped) and region growing from the largest
///        node, from a peripheral node and from the leaves (fewest neighbours first); each then
///        improved by local moves that empty a cluster into its neighbours. The best in start
///        order wins. A start with @a lowerBound clusters (MergeOptions) is not improved further.
Partition mergeGreedy(const MergeGraph& graph, const ClusterTest& test, int lowerBound = 0);

/// @brief Branch and bound over connected clusters containing the lowest unassigned node, started
///        from @a start (an upper bound, e.g. mergeGreedy()); bounds: clusters so far plus the
///        remaining volume over @c capacity, and the costs (plus, with @c costCoversVolume, the
///        remaining volume) and cut so far. A set with a subset one node smaller that does not
///        fit is not tested (fits is monotone).
/// @return the optimum with exact = true, or the best found with exact = false when the budget
///         ran out
Partition mergeExact(const MergeGraph& graph, const ClusterTest& test, const Partition& start,
                     const MergeOptions& options = {});

/// @brief Every set partition of the nodes (restricted growth strings), each block connected and
///        accepted: the brute-force twin of mergeExact(), for graphs of at most 12 nodes.
Partition mergeBruteForce(const MergeGraph& graph, const ClusterTest& test);

/// @brief mergeGreedy(), then mergeExact() per connected component of at most @c exactLimit nodes.
Partition mergeClusters(const MergeGraph& graph, const ClusterTest& test,
                        const MergeOptions& options = {});

/// @brief A lower bound on the clusters of any partition: the largest of ceil(total volume /
///        capacity), a set of nodes no two of which fit together (greedy, largest first, over
///        at most @a candidates nodes), the connected components, and 2 when all the nodes
///        together do not fit.
int clusterLowerBound(const MergeGraph& graph, const ClusterTest& test, double capacity,
                      int candidates = 40);

}  // namespace polyfab::fabrication
