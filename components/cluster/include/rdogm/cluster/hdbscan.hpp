// HDBSCAN* (Campello, Moulavi, Sander 2013; McInnes, Healy, Astels 2017) for 2-D points, e.g. the
// particles of a DOGM's dynamic cells.
//
// Steps: core distances (k-NN on a nanoflann KD-tree) → minimum spanning tree of the mutual-
// reachability graph (its short edges by Kruskal over bucket-grid pairs, the rest by KD-tree
// Borůvka; Prim O(n²) for small n) → single-linkage dendrogram → condensed tree
// (min_cluster_size) → excess-of-mass (or leaf) selection → labels.
// Deterministic: ties between equal edge weights are broken by point index everywhere, so the MST
// is unique and every MST algorithm returns the same tree.
//
// Weighted points: point i may stand for weights[i] ≥ 1 coincident points (e.g. a grid cell and
// the count of its particles). Core distances count weights (the distance at which the summed
// weight within reach, the point itself included, first reaches min_samples), cluster sizes and
// stabilities are summed weights, and a point of weight ≥ min_cluster_size that stays in a
// cluster to the end leaves it at λ = 1/max(its core distance, distance_floor_m), where its
// copies would separate. For integer weights this is HDBSCAN* over the points repeated
// weights[i] times, up to the order of equal-weight merges.
#pragma once

#include <cstddef>
#include <cstdint>
#include <vector>

#include "rdogm/cluster/oriented_box.hpp"

namespace rdogm::cluster {

enum class ClusterSelection {
  kExcessOfMass,  ///< EOM: maximise total stability (the HDBSCAN* default)
  kLeaf,          ///< the leaves of the condensed tree: smallest, most homogeneous clusters
};

enum class MstAlgorithm {
  kAuto,           ///< Prim below 128 points, else kShortEdgesBoruvka
  kPrim,           ///< O(n²) time, O(n) memory, no tree
  kBoruvkaKdTree,  ///< Borůvka with a KD-tree nearest-other-component search, ~O(n log² n)
  /// Kruskal level by level over the pairs of points closer than a bucket grid's side (the side
  /// doubling each level), then KD-tree Borůvka between the components left when a level's
  /// pairs would exceed 64 per point
  kShortEdgesBoruvka,
};

struct HdbscanParams {
  int min_cluster_size = 5;  ///< ≥ 2: smallest group of points that is a cluster
  /// k of the core distance: distance to the k-th nearest neighbour counting the point itself
  /// (Campello et al.; scikit-learn). 0 → min_cluster_size. 1 → plain single linkage. (The Python
  /// `hdbscan` package does not count the point itself: its min_samples = m is our m + 1.)
  int min_samples = 0;
  ClusterSelection selection = ClusterSelection::kExcessOfMass;
  /// Lets the root (all points) be selected as the one cluster. Off by default as in the
  /// reference implementations; a DOGM scene with a single object needs it on.
  bool allow_single_cluster = false;
  /// With the root selected: points that leave the root at a mutual-reachability distance ≤ this
  /// are members. 0 → the reference rule (members only if they leave at the largest λ of the root).
  double root_member_max_distance_m = 0.0;
  /// Mutual-reachability distances below this are taken as this (λ = 1/d stays finite for
  /// duplicate points, e.g. resampled particle copies). Must be > 0.
  double distance_floor_m = 1e-9;
  /// > 0: above this many points, cluster a deterministic subsample (every (n/max_points)-th point
  /// in input order; min_cluster_size and min_samples scaled by max_points/n, at least 2 and 1),
  /// then give each left-out point the label of its nearest sampled point when that point is in a
  /// cluster and within its (subsample) core distance, else noise. 0: no cap.
  std::size_t max_points = 0;
  MstAlgorithm mst = MstAlgorithm::kAuto;
};

struct HdbscanResult {
  std::vector<int> labels;            ///< per input point: −1 noise, else 0..num_clusters−1
  std::vector<double> probabilities;  ///< membership strength in [0, 1] (0 for noise)
  int num_clusters = 0;
  std::vector<double> stabilities;   ///< per cluster label: its excess of mass
  std::size_t clustered_points = 0;  ///< points that went through the tree (< n if subsampled)
};

/// One MST edge; a < b are point indices.
struct MstEdge {
  std::uint32_t a = 0;
  std::uint32_t b = 0;
  double weight = 0.0;  ///< mutual-reachability distance
};

/// One condensed-tree entry: `child` (a point, or a cluster when child_is_cluster) leaves cluster
/// `parent` at λ = 1/distance with `size` points. Cluster 0 is the root; children have larger ids.
struct CondensedEntry {
  int parent = 0;
  int child = 0;
  bool child_is_cluster = false;
  double lambda = 0.0;
  std::size_t size = 1;  ///< points (summed weight) that leave
};

/// Core distance of every point for k = min_samples (counting the point itself; k capped at n).
std::vector<double> coreDistances(const std::vector<Point2>& points, int min_samples);
/// Weighted: the distance at which the summed weight of the points within it (the point's own
/// included) first reaches min_samples (capped at the total weight). weights: one ≥ 1 per point.
std::vector<double> coreDistances(const std::vector<Point2>& points,
                                  const std::vector<std::uint32_t>& weights, int min_samples);

/// MST of the mutual-reachability graph, edges in the order of the tie-broken total order
/// (weight, a, b). n − 1 edges (none for n < 2).
std::vector<MstEdge> mutualReachabilityMst(const std::vector<Point2>& points,
                                           const std::vector<double>& core_distances,
                                           MstAlgorithm algorithm = MstAlgorithm::kAuto);

/// The condensed tree of an MST (edges sorted as mutualReachabilityMst returns them).
std::vector<CondensedEntry> condensedTree(std::size_t num_points,
                                          const std::vector<MstEdge>& mst_sorted,
                                          int min_cluster_size, double distance_floor_m = 1e-9);
/// Weighted (sizes are summed weights; see the file comment); core_distances gives the λ of a
/// point that is still in a cluster when the tree reaches it.
std::vector<CondensedEntry> condensedTree(const std::vector<std::uint32_t>& weights,
                                          const std::vector<double>& core_distances,
                                          const std::vector<MstEdge>& mst_sorted,
                                          int min_cluster_size, double distance_floor_m = 1e-9);

/// The whole pipeline. Throws std::invalid_argument for min_cluster_size < 2, min_samples < 0,
/// distance_floor_m ≤ 0 or non-finite coordinates.
HdbscanResult hdbscan(const std::vector<Point2>& points, const HdbscanParams& params);
/// Over weighted points (one weight ≥ 1 per point; see the file comment). min_cluster_size and
/// min_samples are in units of weight. With max_points: the subsample rule of HdbscanParams, the
/// two sizes scaled by the subsample's share of the total weight, a left-out point's reach at
/// least distance_floor_m. Also throws for a weights
/// vector of another length or a zero weight.
HdbscanResult hdbscan(const std::vector<Point2>& points, const std::vector<std::uint32_t>& weights,
                      const HdbscanParams& params);

}  // namespace rdogm::cluster
