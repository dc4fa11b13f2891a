// HDBSCAN* (rdogm_hdbscan) and the minimum-area oriented box.
#include <gtest/gtest.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdint>
#include <map>
#include <set>
#include <string>

#include "rdogm/cluster/hdbscan.hpp"
#include "rdogm/cluster/oriented_box.hpp"

namespace rdogm::cluster {
namespace {

constexpr double kTol = 1e-9;

// Portable deterministic random numbers (no dependence on <random> distributions).
class Rng {
 public:
  explicit Rng(std::uint64_t seed) : s_(seed * 0x9E3779B97F4A7C15ull + 1) {}
  double uniform() {  // [0, 1)
    s_ ^= s_ << 13;
    s_ ^= s_ >> 7;
    s_ ^= s_ << 17;
    return static_cast<double>(s_ >> 11) * (1.0 / 9007199254740992.0);
  }
  double normal() {
    const double u1 = std::max(uniform(), 1e-300), u2 = uniform();
    return std::sqrt(-2.0 * std::log(u1)) * std::cos(2.0 * M_PI * u2);
  }

 private:
  std::uint64_t s_;
};

void addBlob(std::vector<Point2>& pts, Rng& rng, double cx, double cy, double sigma, int n) {
  for (int i = 0; i < n; ++i) pts.push_back({cx + sigma * rng.normal(), cy + sigma * rng.normal()});
}

double mstWeight(const std::vector<MstEdge>& e) {
  double s = 0.0;
  for (const auto& x : e) s += x.weight;
  return s;
}

// The dominant label of points [lo, hi) and its share.
std::pair<int, double> dominant(const std::vector<int>& labels, std::size_t lo, std::size_t hi) {
  std::map<int, int> count;
  for (std::size_t i = lo; i < hi; ++i) ++count[labels[i]];
  int best = -1, best_n = -1;
  for (const auto& [l, c] : count) {
    if (l >= 0 && c > best_n) {
      best = l;
      best_n = c;
    }
  }
  return {best, static_cast<double>(std::max(best_n, 0)) / static_cast<double>(hi - lo)};
}

TEST(HdbscanHandExample, CoreDistancesAndMstOfALine) {
  // x = 0, 1, 2, 3, 10; min_samples = 2 (the point itself + its nearest neighbour).
  const std::vector<Point2> pts{{0, 0}, {1, 0}, {2, 0}, {3, 0}, {10, 0}};
  const auto core = coreDistances(pts, 2);
  ASSERT_EQ(core.size(), 5u);
  for (int i = 0; i < 4; ++i) EXPECT_NEAR(core[i], 1.0, kTol);
  EXPECT_NEAR(core[4], 7.0, kTol);
  const auto mst = mutualReachabilityMst(pts, core, MstAlgorithm::kPrim);
  ASSERT_EQ(mst.size(), 4u);
  EXPECT_NEAR(mstWeight(mst), 1 + 1 + 1 + 7, kTol);
  EXPECT_EQ(mst.back().a, 3u);
  EXPECT_EQ(mst.back().b, 4u);
  EXPECT_NEAR(mst.back().weight, 7.0, kTol);
}

TEST(HdbscanHandExample, OneDenseRunAndAnOutlier) {
  // Never splits into two groups of ≥ 2: only the root is a cluster candidate.
  const std::vector<Point2> pts{{0, 0}, {1, 0}, {2, 0}, {3, 0}, {10, 0}};
  HdbscanParams p;
  p.min_cluster_size = 2;
  p.min_samples = 2;
  auto r = hdbscan(pts, p);
  EXPECT_EQ(r.num_clusters, 0);  // the root is not allowed by default
  for (int l : r.labels) EXPECT_EQ(l, -1);
  p.allow_single_cluster = true;
  r = hdbscan(pts, p);
  ASSERT_EQ(r.num_clusters, 1);
  EXPECT_EQ(r.labels, (std::vector<int>{0, 0, 0, 0, -1}));  // 10 leaves the root at λ = 1/7 < 1
  // Root stability: 4 points at λ = 1 and one at λ = 1/7.
  EXPECT_NEAR(r.stabilities[0], 4.0 + 1.0 / 7.0, kTol);
  p.root_member_max_distance_m = 8.0;
  r = hdbscan(pts, p);
  EXPECT_EQ(r.labels, (std::vector<int>{0, 0, 0, 0, 0}));
}

TEST(HdbscanHandExample, TwoGroupsStabilitiesByHand) {
  // x = 0, 1 | 10, 11, 12; min_samples = 1 (single linkage), min_cluster_size = 2.
  // Root splits at d = 9 (λ = 1/9) into {0, 1} and {10, 11, 12}; all points leave at λ = 1.
  // Stabilities: 2 (1 − 1/9) = 16/9 and 3 (1 − 1/9) = 24/9; root 5/9 < 40/9.
  const std::vector<Point2> pts{{0, 0}, {1, 0}, {10, 0}, {11, 0}, {12, 0}};
  HdbscanParams p;
  p.min_cluster_size = 2;
  p.min_samples = 1;
  p.allow_single_cluster = true;  // the root still loses on stability
  const auto r = hdbscan(pts, p);
  ASSERT_EQ(r.num_clusters, 2);
  EXPECT_EQ(r.labels, (std::vector<int>{0, 0, 1, 1, 1}));
  EXPECT_NEAR(r.stabilities[0], 16.0 / 9.0, kTol);
  EXPECT_NEAR(r.stabilities[1], 24.0 / 9.0, kTol);
  for (double pr : r.probabilities) EXPECT_NEAR(pr, 1.0, kTol);

  const auto core = coreDistances(pts, 1);
  const auto tree = condensedTree(5, mutualReachabilityMst(pts, core), 2);
  int cluster_entries = 0;
  for (const auto& e : tree) {
    if (e.child_is_cluster) {
      ++cluster_entries;
      EXPECT_EQ(e.parent, 0);
      EXPECT_NEAR(e.lambda, 1.0 / 9.0, kTol);
    } else {
      EXPECT_NE(e.parent, 0);
      EXPECT_NEAR(e.lambda, 1.0, kTol);
    }
  }
  EXPECT_EQ(cluster_entries, 2);
  EXPECT_EQ(tree.size(), 7u);
}

TEST(Hdbscan, TwoSeparatedBlobsAndNoise) {
  Rng rng(1);
  std::vector<Point2> pts;
  addBlob(pts, rng, 0, 0, 0.5, 200);   // [0, 200)
  addBlob(pts, rng, 20, 0, 0.5, 150);  // [200, 350)
  while (pts.size() < 380) {           // [350, 380): sparse noise, away from the blobs
    const Point2 q{-20 + 60 * rng.uniform(), -20 + 40 * rng.uniform()};
    if (std::hypot(q.x, q.y) > 6 && std::hypot(q.x - 20, q.y) > 6) pts.push_back(q);
  }
  HdbscanParams p;
  p.min_cluster_size = 10;
  p.min_samples = 5;
  const auto r = hdbscan(pts, p);
  ASSERT_EQ(r.num_clusters, 2);
  const auto [la, sa] = dominant(r.labels, 0, 200);
  const auto [lb, sb] = dominant(r.labels, 200, 350);
  EXPECT_NE(la, lb);
  EXPECT_GE(sa, 0.95);
  EXPECT_GE(sb, 0.95);
  for (std::size_t i = 0; i < 200; ++i) EXPECT_NE(r.labels[i], lb);
  for (std::size_t i = 200; i < 350; ++i) EXPECT_NE(r.labels[i], la);
  // Scattered points are noise, or (HDBSCAN* semantics: a point that leaves a selected cluster is
  // its member) weak members far below the blob cores.
  int noise = 0;
  for (std::size_t i = 350; i < 380; ++i) {
    noise += r.labels[i] == -1;
    EXPECT_LT(r.probabilities[i], 0.3) << i;
  }
  EXPECT_GE(noise, 10);
  for (std::size_t i = 0; i < pts.size(); ++i) {
    EXPECT_GE(r.probabilities[i], 0.0);
    EXPECT_LE(r.probabilities[i], 1.0);
    if (r.labels[i] < 0) {
      EXPECT_EQ(r.probabilities[i], 0.0);
    }
  }
}

TEST(Hdbscan, SingleBlobIsOneClusterWhenTheRootIsAllowed) {
  Rng rng(2);
  std::vector<Point2> pts;
  addBlob(pts, rng, 5, -3, 0.8, 300);
  HdbscanParams p;
  p.min_cluster_size = 15;
  p.allow_single_cluster = true;
  p.root_member_max_distance_m = 1.0;
  const auto r = hdbscan(pts, p);
  ASSERT_EQ(r.num_clusters, 1);
  const auto [l, share] = dominant(r.labels, 0, 300);
  EXPECT_EQ(l, 0);
  EXPECT_GE(share, 0.95);  // the Gaussian's far tail leaves the root beyond 1 m: noise
}

TEST(Hdbscan, MinClusterSizeIsRespected) {
  Rng rng(3);
  std::vector<Point2> pts;
  addBlob(pts, rng, 0, 0, 0.3, 8);  // too small for min_cluster_size 10
  addBlob(pts, rng, 30, 0, 0.3, 40);
  addBlob(pts, rng, 0, 30, 0.3, 25);
  addBlob(pts, rng, 30, 30, 0.3, 12);
  HdbscanParams p;
  p.min_cluster_size = 10;
  p.min_samples = 4;
  const auto r = hdbscan(pts, p);
  std::map<int, int> sizes;
  for (int l : r.labels) {
    if (l >= 0) ++sizes[l];
  }
  EXPECT_EQ(static_cast<int>(sizes.size()), r.num_clusters);
  for (const auto& [l, s] : sizes) EXPECT_GE(s, 10) << "cluster " << l;
  // The 8-point blob is no cluster of its own: noise, or weak members of a bigger cluster.
  for (int i = 0; i < 8; ++i) {
    if (r.labels[i] >= 0) {
      EXPECT_GT(sizes[r.labels[i]], 8 + 10);
    }
  }
  EXPECT_EQ(r.num_clusters, 3);
}

TEST(Hdbscan, LeafSelectionGivesTheFinestClusters) {
  // Two pairs of close blobs: EOM may keep each pair, leaf returns all four.
  Rng rng(4);
  std::vector<Point2> pts;
  addBlob(pts, rng, 0, 0, 0.2, 40);
  addBlob(pts, rng, 2.5, 0, 0.2, 40);
  addBlob(pts, rng, 40, 0, 0.2, 40);
  addBlob(pts, rng, 42.5, 0, 0.2, 40);
  HdbscanParams p;
  p.min_cluster_size = 10;
  p.selection = ClusterSelection::kLeaf;
  const auto r = hdbscan(pts, p);
  EXPECT_EQ(r.num_clusters, 4);
  std::set<int> dom;
  for (int b = 0; b < 4; ++b) dom.insert(dominant(r.labels, 40 * b, 40 * b + 40).first);
  EXPECT_EQ(dom.size(), 4u);
}

TEST(Hdbscan, IsDeterministic) {
  Rng rng(5);
  std::vector<Point2> pts;
  for (int b = 0; b < 6; ++b) addBlob(pts, rng, 10.0 * b, 3.0 * (b % 2), 0.6, 120);
  HdbscanParams p;
  p.min_cluster_size = 12;
  const auto a = hdbscan(pts, p);
  const auto b = hdbscan(pts, p);
  EXPECT_EQ(a.labels, b.labels);
  EXPECT_EQ(a.probabilities, b.probabilities);
  EXPECT_EQ(a.stabilities, b.stabilities);
}

// Every MST algorithm returns Prim's tree, edge for edge, in the sorted order.
void expectPrimsTree(const std::vector<Point2>& pts, const std::vector<double>& core,
                     const std::string& what) {
  const auto prim = mutualReachabilityMst(pts, core, MstAlgorithm::kPrim);
  ASSERT_EQ(prim.size(), pts.empty() ? 0u : pts.size() - 1) << what;
  for (MstAlgorithm alg :
       {MstAlgorithm::kBoruvkaKdTree, MstAlgorithm::kShortEdgesBoruvka, MstAlgorithm::kAuto}) {
    const auto other = mutualReachabilityMst(pts, core, alg);
    ASSERT_EQ(other.size(), prim.size()) << what << ", algorithm " << static_cast<int>(alg);
    EXPECT_NEAR(mstWeight(prim), mstWeight(other), 1e-6);
    for (std::size_t i = 0; i < prim.size(); ++i) {
      ASSERT_EQ(prim[i].a, other[i].a)
          << what << ", algorithm " << static_cast<int>(alg) << ", edge " << i;
      ASSERT_EQ(prim[i].b, other[i].b);
      ASSERT_EQ(prim[i].weight, other[i].weight);
    }
  }
}

TEST(Hdbscan, EveryMstAlgorithmBuildsPrimsTreeEvenWithTies) {
  // Integer grid points with duplicates: many equal mutual-reachability distances.
  Rng rng(6);
  std::vector<Point2> pts;
  for (int i = 0; i < 1500; ++i) {
    pts.push_back({std::floor(40 * rng.uniform()), std::floor(40 * rng.uniform())});
  }
  for (int k : {1, 3, 7}) {
    expectPrimsTree(pts, coreDistances(pts, k), "ties, k=" + std::to_string(k));
  }
}

// The short-edge levels on what stops them early or never starts them: blobs 100 m apart (the
// coarse levels' pairs exceed the bound, Borůvka joins the blobs), points on one line (a zero
// area bounding box), coincident points, two points, and the spacing of a dense blob next to a
// sparse spread (many levels).
TEST(Hdbscan, ShortEdgeLevelsKeepPrimsTreeWhereTheyStopEarly) {
  Rng rng(11);
  std::vector<Point2> far;
  for (int b = 0; b < 3; ++b) addBlob(far, rng, 100.0 * b, 37.0 * (b % 2), 0.8, 400);
  for (int k : {1, 5}) expectPrimsTree(far, coreDistances(far, k), "far blobs");

  std::vector<Point2> line;
  for (int i = 0; i < 300; ++i) line.push_back({-3.0 + 0.37 * i + 0.01 * rng.uniform(), 2.5});
  expectPrimsTree(line, coreDistances(line, 3), "line");

  std::vector<Point2> same(200, Point2{4.2, -1.3});
  expectPrimsTree(same, coreDistances(same, 4), "coincident");

  const std::vector<Point2> two{{0.0, 0.0}, {3.0, 4.0}};
  expectPrimsTree(two, coreDistances(two, 1), "two points");

  std::vector<Point2> mixed;
  addBlob(mixed, rng, 0.0, 0.0, 0.05, 600);
  for (int i = 0; i < 300; ++i) mixed.push_back({200.0 * rng.uniform(), 150.0 * rng.uniform()});
  for (int k : {1, 10}) expectPrimsTree(mixed, coreDistances(mixed, k), "dense and sparse");
}

// Duplicate points on a coarse lattice, blobs up to a thousand lattice steps apart, far from the
// origin: many edges of exactly the same weight, which only the index order separates. A KD-tree
// box distance (sqrt of a sum of squares) may round a hair above the hypot of the points inside
// it; the search must not prune a subtree for that.
TEST(Hdbscan, EveryMstAlgorithmBuildsPrimsTreeOnFarDuplicates) {
  Rng rng(23);
  for (int it = 0; it < 120; ++it) {
    const double off = std::pow(10.0, 4.0 + 3.0 * rng.uniform());
    const double scale = std::pow(10.0, 3.0 * rng.uniform());
    const int blobs = 2 + static_cast<int>(4.0 * rng.uniform());
    const int n = 60 + static_cast<int>(200.0 * rng.uniform());
    std::vector<Point2> pts;
    for (int i = 0; i < n; ++i) {
      const int b = i % blobs;
      const double cx = off + b * scale * (b % 2 ? 1000.0 : 10.0), cy = 0.5 * off + 3.0 * b * scale;
      pts.push_back({cx + std::floor(5.0 * rng.uniform()) * scale,
                     cy + std::floor(5.0 * rng.uniform()) * scale});
    }
    expectPrimsTree(pts, coreDistances(pts, 1), "far duplicates " + std::to_string(it));
  }
}

// The cells of the objects extractor: 0.2 m cell centres (not exact in binary), weights 1-31, so
// most core distances are 0 and most edges one cell long (the short-edge levels take them); the
// tree must still be Prim's, edge for edge.
TEST(Hdbscan, EveryMstAlgorithmAgreesOnWeightedGridCells) {
  Rng rng(8);
  std::vector<Point2> pts;
  std::vector<std::uint32_t> w;
  for (int b = 0; b < 4; ++b) {
    for (int i = -12; i <= 12; ++i) {
      for (int j = -6; j <= 6; ++j) {
        if (rng.uniform() < 0.15) continue;
        pts.push_back({10.0 * b + 0.2 * i + 0.1, 3.0 * b + 0.2 * j + 0.1});
        w.push_back(1u + static_cast<std::uint32_t>(31.0 * rng.uniform()));
      }
    }
  }
  for (int k : {3, 10}) {
    expectPrimsTree(pts, coreDistances(pts, w, k), "grid cells, k=" + std::to_string(k));
  }
}

TEST(Hdbscan, DuplicatePointsStayFinite) {
  std::vector<Point2> pts(30, Point2{1, 1});
  for (int i = 0; i < 30; ++i) pts.push_back({10.0 + 0.1 * i, 0});
  HdbscanParams p;
  p.min_cluster_size = 5;
  const auto r = hdbscan(pts, p);
  EXPECT_EQ(r.num_clusters, 2);
  for (double s : r.stabilities) EXPECT_TRUE(std::isfinite(s));
  EXPECT_EQ(dominant(r.labels, 0, 30).second, 1.0);
}

TEST(Hdbscan, DistanceFloorKeepsGridQuantisedPointsTogether) {
  // One blob of points snapped to 0.2 m cell centres: many exact duplicates. With the default
  // floor every stack of duplicates looks infinitely dense and becomes a tiny cluster; a floor of
  // one cell restores the one object.
  Rng rng(12);
  std::vector<Point2> pts;
  for (int i = 0; i < 3000; ++i) {
    pts.push_back({0.2 * std::round(5 * rng.normal()), 0.2 * std::round(5 * rng.normal())});
  }
  HdbscanParams p;
  p.min_cluster_size = 20;
  p.min_samples = 10;
  p.allow_single_cluster = true;
  p.root_member_max_distance_m = 1.0;
  EXPECT_GT(hdbscan(pts, p).num_clusters, 5);
  p.distance_floor_m = 0.2;
  const auto r = hdbscan(pts, p);
  EXPECT_EQ(r.num_clusters, 1);
  EXPECT_GE(dominant(r.labels, 0, pts.size()).second, 0.95);
}

TEST(Hdbscan, DegenerateInputs) {
  HdbscanParams p;
  EXPECT_EQ(hdbscan({}, p).num_clusters, 0);
  const auto one = hdbscan({{1, 2}}, p);
  EXPECT_EQ(one.labels, std::vector<int>{-1});
  const auto few = hdbscan({{0, 0}, {0.1, 0}, {0.2, 0}}, p);  // fewer than min_cluster_size
  EXPECT_EQ(few.labels, (std::vector<int>{-1, -1, -1}));
  p.min_cluster_size = 1;
  EXPECT_THROW(hdbscan({{0, 0}}, p), std::invalid_argument);
  p.min_cluster_size = 5;
  EXPECT_THROW(hdbscan({{0, std::nan("")}}, p), std::invalid_argument);
}

TEST(Hdbscan, SubsamplingCapsTheTreeAndKeepsMembership) {
  Rng rng(7);
  std::vector<Point2> pts;
  addBlob(pts, rng, 0, 0, 1.0, 12000);
  addBlob(pts, rng, 15, 5, 1.0, 8000);
  HdbscanParams p;
  p.min_cluster_size = 50;
  p.max_points = 3000;
  const auto r = hdbscan(pts, p);
  EXPECT_EQ(r.clustered_points, 3000u);
  ASSERT_EQ(r.num_clusters, 2);
  const auto [la, sa] = dominant(r.labels, 0, 12000);
  const auto [lb, sb] = dominant(r.labels, 12000, 20000);
  EXPECT_NE(la, lb);
  EXPECT_GE(sa, 0.9);
  EXPECT_GE(sb, 0.9);
}

// A DOGM-like frame: objects as dense particle blobs of different sizes, plus scattered particles.
std::vector<Point2> dogmLikeParticles(std::size_t n, std::uint64_t seed) {
  Rng rng(seed);
  std::vector<Point2> pts;
  const std::size_t objects = 12;
  const std::size_t per = (n * 9 / 10) / objects;
  for (std::size_t o = 0; o < objects; ++o) {
    const double cx = -40 + 80 * rng.uniform(), cy = -40 + 80 * rng.uniform();
    const double len = 0.5 + 4.0 * rng.uniform(), wid = 0.5 + 1.5 * rng.uniform();
    for (std::size_t i = 0; i < per; ++i) {
      pts.push_back({cx + len * (rng.uniform() - 0.5), cy + wid * (rng.uniform() - 0.5)});
    }
  }
  while (pts.size() < n) pts.push_back({-50 + 100 * rng.uniform(), -50 + 100 * rng.uniform()});
  return pts;
}

TEST(HdbscanTiming, OneToTenThousandPoints) {
  HdbscanParams p;
  p.min_cluster_size = 20;
  p.min_samples = 10;
  for (std::size_t n : {1000u, 5000u, 10000u}) {
    const auto pts = dogmLikeParticles(n, 11 + n);
    const auto t0 = std::chrono::steady_clock::now();
    const auto r = hdbscan(pts, p);
    const double ms =
        std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count();
    std::printf("hdbscan n=%zu: %.1f ms, %d clusters\n", n, ms, r.num_clusters);
    EXPECT_GE(r.num_clusters, 8);
    EXPECT_LT(ms, 5000.0);  // generous: a guard against an O(n²) regression on a busy machine
  }
}

// ---------------------------------------------------------------------------------------------
double bruteMinArea(const std::vector<Point2>& pts) {
  const auto h = convexHull(pts);
  double best = std::numeric_limits<double>::infinity();
  for (std::size_t i = 0; i < h.size(); ++i) {
    const Point2 a = h[i], b = h[(i + 1) % h.size()];
    const double len = std::hypot(b.x - a.x, b.y - a.y);
    const double ux = (b.x - a.x) / len, uy = (b.y - a.y) / len;
    double umin = 1e300, umax = -1e300, vmin = 1e300, vmax = -1e300;
    for (const auto& q : h) {
      const double u = ux * q.x + uy * q.y, v = -uy * q.x + ux * q.y;
      umin = std::min(umin, u);
      umax = std::max(umax, u);
      vmin = std::min(vmin, v);
      vmax = std::max(vmax, v);
    }
    best = std::min(best, (umax - umin) * (vmax - vmin));
  }
  return best;
}

// Weighted points: point i with weight w_i must cluster like w_i copies of it.
struct WeightedScene {
  std::vector<Point2> pts;
  std::vector<std::uint32_t> w;
  std::vector<Point2> repeated;         // every point w_i times, in order
  std::vector<std::size_t> first_copy;  // index of point i's first copy in `repeated`
};

WeightedScene weightedScene(std::uint64_t seed) {
  Rng rng(seed);
  WeightedScene s;
  // Four objects of different density and some sparse clutter, like the cells of a dynamic grid.
  addBlob(s.pts, rng, 0.0, 0.0, 0.6, 60);
  addBlob(s.pts, rng, 6.0, 1.0, 0.4, 40);
  addBlob(s.pts, rng, 3.0, 9.0, 1.0, 70);
  addBlob(s.pts, rng, 14.0, -3.0, 0.3, 15);
  for (int i = 0; i < 40; ++i)
    s.pts.push_back({-10 + 35 * rng.uniform(), -10 + 30 * rng.uniform()});
  for (std::size_t i = 0; i < s.pts.size(); ++i) {
    s.w.push_back(1u + static_cast<std::uint32_t>(6 * rng.uniform()));
    s.first_copy.push_back(s.repeated.size());
    for (std::uint32_t c = 0; c < s.w.back(); ++c) s.repeated.push_back(s.pts[i]);
  }
  return s;
}

TEST(Hdbscan, WeightedCoreDistancesEqualThoseOfRepeatedPoints) {
  const WeightedScene s = weightedScene(21);
  for (int k : {1, 2, 5, 10, 20}) {
    const auto weighted = coreDistances(s.pts, s.w, k);
    const auto repeated = coreDistances(s.repeated, k);
    ASSERT_EQ(weighted.size(), s.pts.size());
    for (std::size_t i = 0; i < s.pts.size(); ++i) {
      ASSERT_EQ(weighted[i], repeated[s.first_copy[i]]) << "k=" << k << " point " << i;
      if (s.w[i] >= static_cast<std::uint32_t>(k)) {
        EXPECT_EQ(weighted[i], 0.0);
      }
    }
  }
  EXPECT_THROW(coreDistances(s.pts, std::vector<std::uint32_t>(3, 1), 5), std::invalid_argument);
}

TEST(Hdbscan, WeightedPointsClusterLikeTheirRepeatedCopies) {
  for (std::uint64_t seed : {21u, 22u, 23u}) {
    const WeightedScene s = weightedScene(seed);
    for (const bool leaf : {false, true}) {
      HdbscanParams p;
      p.min_cluster_size = 20;
      p.min_samples = 10;
      p.distance_floor_m = 0.2;
      p.selection = leaf ? ClusterSelection::kLeaf : ClusterSelection::kExcessOfMass;
      const HdbscanResult a = hdbscan(s.pts, s.w, p);
      const HdbscanResult b = hdbscan(s.repeated, p);
      ASSERT_EQ(a.num_clusters, b.num_clusters) << "seed " << seed << " leaf " << leaf;
      EXPECT_GE(a.num_clusters, 3);
      // Same partition: a one-to-one map between the labels, every copy with its point's label.
      std::map<int, int> a_to_b, b_to_a;
      for (std::size_t i = 0; i < s.pts.size(); ++i) {
        for (std::uint32_t c = 0; c < s.w[i]; ++c) {
          const int la = a.labels[i], lb = b.labels[s.first_copy[i] + c];
          ASSERT_EQ(la < 0, lb < 0) << "seed " << seed << " point " << i;
          if (la < 0) continue;
          ASSERT_EQ(a_to_b.emplace(la, lb).first->second, lb);
          ASSERT_EQ(b_to_a.emplace(lb, la).first->second, la);
          EXPECT_NEAR(a.probabilities[i], b.probabilities[s.first_copy[i] + c], 1e-12);
        }
      }
      for (const auto& [la, lb] : a_to_b) {
        EXPECT_NEAR(a.stabilities[la], b.stabilities[lb], 1e-9 * (1.0 + b.stabilities[lb]));
      }
    }
  }
}

TEST(Hdbscan, AHeavyPointIsAClusterOfItsOwn) {
  // Two cells 5 m apart holding 30 particles each, one with 3 on a third cell: with
  // min_cluster_size 20 each heavy point is an object; its copies part at the distance floor.
  const std::vector<Point2> pts = {{0, 0}, {5, 0}, {5.2, 0}};
  const std::vector<std::uint32_t> w = {30, 30, 3};
  HdbscanParams p;
  p.min_cluster_size = 20;
  p.min_samples = 10;
  p.distance_floor_m = 0.2;
  const HdbscanResult r = hdbscan(pts, w, p);
  ASSERT_EQ(r.num_clusters, 2);
  EXPECT_NE(r.labels[0], r.labels[1]);
  EXPECT_EQ(r.labels[2], r.labels[1]);
  // λ from birth 1/5 m to 1/0.2 m for the 30 copies of the first point.
  EXPECT_NEAR(r.stabilities[r.labels[0]], 30 * (1 / 0.2 - 1 / 5.0), 1e-9);
  const std::vector<Point2> repeated = [&] {
    std::vector<Point2> v;
    for (std::size_t i = 0; i < pts.size(); ++i) v.insert(v.end(), w[i], pts[i]);
    return v;
  }();
  EXPECT_EQ(hdbscan(repeated, p).num_clusters, 2);
}

TEST(Hdbscan, WeightsAreChecked) {
  HdbscanParams p;
  p.min_cluster_size = 2;
  const std::vector<Point2> pts = {{0, 0}, {1, 0}};
  EXPECT_THROW(hdbscan(pts, std::vector<std::uint32_t>{1}, p), std::invalid_argument);
  EXPECT_THROW(hdbscan(pts, std::vector<std::uint32_t>{1, 0}, p), std::invalid_argument);
  EXPECT_EQ(hdbscan(pts, std::vector<std::uint32_t>{1, 1}, p).labels, hdbscan(pts, p).labels);
}

TEST(Hdbscan, WeightedSubsampleKeepsWellSeparatedObjects) {
  Rng rng(9);
  std::vector<Point2> pts;
  for (int b = 0; b < 4; ++b) addBlob(pts, rng, 15.0 * b, 0.0, 0.5, 400);
  std::vector<std::uint32_t> w;
  for (std::size_t i = 0; i < pts.size(); ++i) w.push_back(1u + static_cast<std::uint32_t>(i % 5));
  HdbscanParams p;
  p.min_cluster_size = 20;
  p.min_samples = 10;
  p.distance_floor_m = 0.2;
  const HdbscanResult full = hdbscan(pts, w, p);
  p.max_points = 400;
  const HdbscanResult sub = hdbscan(pts, w, p);
  EXPECT_EQ(sub.clustered_points, 400u);
  ASSERT_EQ(full.num_clusters, 4);
  ASSERT_EQ(sub.num_clusters, 4);
  std::set<int> seen;
  for (int b = 0; b < 4; ++b) {
    const auto [label, share] = dominant(sub.labels, 400 * b, 400 * (b + 1));
    EXPECT_GE(share, 0.85) << "blob " << b;  // the blob's sparse tail may be noise
    seen.insert(label);
  }
  EXPECT_EQ(seen.size(), 4u);
}

TEST(OrientedBox, RecoversARotatedRectangle) {
  const double yaw = 0.5, c = std::cos(yaw), s = std::sin(yaw);
  std::vector<Point2> pts;
  Rng rng(8);
  for (const auto& corner :
       {Point2{2, 0.75}, Point2{-2, 0.75}, Point2{-2, -0.75}, Point2{2, -0.75}}) {
    pts.push_back({10 + c * corner.x - s * corner.y, 5 + s * corner.x + c * corner.y});
  }
  for (int i = 0; i < 50; ++i) {
    const double u = 4 * (rng.uniform() - 0.5), v = 1.5 * (rng.uniform() - 0.5);
    pts.push_back({10 + c * u - s * v, 5 + s * u + c * v});
  }
  const auto b = minAreaRect(pts);
  EXPECT_NEAR(b.length_m, 4.0, 1e-9);
  EXPECT_NEAR(b.width_m, 1.5, 1e-9);
  EXPECT_NEAR(b.yaw_rad, yaw, 1e-9);
  EXPECT_NEAR(b.cx_m, 10.0, 1e-9);
  EXPECT_NEAR(b.cy_m, 5.0, 1e-9);
}

TEST(OrientedBox, MatchesBruteForceOnRandomSets) {
  Rng rng(9);
  for (int trial = 0; trial < 200; ++trial) {
    std::vector<Point2> pts;
    const int n = 3 + trial % 40;
    for (int i = 0; i < n; ++i) pts.push_back({10 * rng.normal(), 3 * rng.normal()});
    const auto b = minAreaRect(pts);
    EXPECT_NEAR(b.length_m * b.width_m, bruteMinArea(pts), 1e-9 * (1 + bruteMinArea(pts)));
    EXPECT_GE(b.length_m, b.width_m);
    EXPECT_GT(b.yaw_rad, -M_PI / 2);
    EXPECT_LE(b.yaw_rad, M_PI / 2);
    // Every point inside the box (with a tolerance).
    const double c = std::cos(b.yaw_rad), s = std::sin(b.yaw_rad);
    for (const auto& q : pts) {
      const double u = c * (q.x - b.cx_m) + s * (q.y - b.cy_m);
      const double v = -s * (q.x - b.cx_m) + c * (q.y - b.cy_m);
      EXPECT_LE(std::abs(u), b.length_m / 2 + 1e-9);
      EXPECT_LE(std::abs(v), b.width_m / 2 + 1e-9);
    }
  }
}

TEST(OrientedBox, DegenerateInputs) {
  EXPECT_EQ(minAreaRect({}).length_m, 0.0);
  auto b = minAreaRect({{3, 4}, {3, 4}});
  EXPECT_EQ(b.length_m, 0.0);
  EXPECT_EQ(b.cx_m, 3.0);
  b = minAreaRect({{0, 0}, {1, 1}, {2, 2}, {3, 3}});  // collinear
  EXPECT_NEAR(b.length_m, std::sqrt(18.0), kTol);
  EXPECT_NEAR(b.width_m, 0.0, kTol);
  EXPECT_NEAR(b.yaw_rad, M_PI / 4, kTol);
  EXPECT_NEAR(b.cx_m, 1.5, kTol);
  EXPECT_EQ(convexHull({{0, 0}, {1, 0}, {2, 0}, {1, 1}}).size(), 3u);  // collinear point dropped
}

}  // namespace
}  // namespace rdogm::cluster
