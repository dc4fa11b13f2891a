#include "rdogm/cluster/hdbscan.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <numeric>
#include <stdexcept>
#include <unordered_map>

#include <nanoflann.hpp>

namespace rdogm::cluster {

namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();

// ---------------------------------------------------------------------------------------------
// nanoflann adaptor over a vector of points.
struct PointCloudAdaptor {
  const std::vector<Point2>& pts;
  std::size_t kdtree_get_point_count() const { return pts.size(); }
  double kdtree_get_pt(std::size_t i, std::size_t dim) const {
    return dim == 0 ? pts[i].x : pts[i].y;
  }
  template <class BBox>
  bool kdtree_get_bbox(BBox& /*bb*/) const {
    return false;
  }
};
using NanoKdTree =
    nanoflann::KDTreeSingleIndexAdaptor<nanoflann::L2_Simple_Adaptor<double, PointCloudAdaptor>,
                                        PointCloudAdaptor, 2, std::uint32_t>;

// ---------------------------------------------------------------------------------------------
// Edge order: (weight, a, b) lexicographic, a < b. A strict total order → a unique MST.
struct EdgeKey {
  double w = kInf;
  std::uint32_t a = std::numeric_limits<std::uint32_t>::max();
  std::uint32_t b = std::numeric_limits<std::uint32_t>::max();
};
inline bool keyLess(const EdgeKey& x, const EdgeKey& y) {
  if (x.w != y.w) return x.w < y.w;
  if (x.a != y.a) return x.a < y.a;
  return x.b < y.b;
}
inline EdgeKey makeKey(double w, std::uint32_t i, std::uint32_t j) {
  return i < j ? EdgeKey{w, i, j} : EdgeKey{w, j, i};
}

struct UnionFind {
  std::vector<std::uint32_t> parent, rank;
  explicit UnionFind(std::size_t n) : parent(n), rank(n, 0) {
    std::iota(parent.begin(), parent.end(), 0u);
  }
  std::uint32_t find(std::uint32_t x) {
    while (parent[x] != x) {
      parent[x] = parent[parent[x]];
      x = parent[x];
    }
    return x;
  }
  // Returns false when already joined.
  bool unite(std::uint32_t a, std::uint32_t b) {
    a = find(a);
    b = find(b);
    if (a == b) return false;
    if (rank[a] < rank[b]) std::swap(a, b);
    parent[b] = a;
    if (rank[a] == rank[b]) ++rank[a];
    return true;
  }
};

inline double dist(const Point2& p, const Point2& q) { return std::hypot(p.x - q.x, p.y - q.y); }

// ---------------------------------------------------------------------------------------------
std::vector<MstEdge> primMst(const std::vector<Point2>& pts, const std::vector<double>& core) {
  const auto n = static_cast<std::uint32_t>(pts.size());
  std::vector<MstEdge> edges;
  if (n < 2) return edges;
  edges.reserve(n - 1);
  std::vector<char> in_tree(n, 0);
  std::vector<EdgeKey> best(n);
  std::uint32_t u = 0;
  in_tree[0] = 1;
  for (std::uint32_t step = 1; step < n; ++step) {
    std::uint32_t next = n;
    for (std::uint32_t v = 0; v < n; ++v) {
      if (in_tree[v]) continue;
      const double w = std::max({core[u], core[v], dist(pts[u], pts[v])});
      const EdgeKey k = makeKey(w, u, v);
      if (keyLess(k, best[v])) best[v] = k;
      if (next == n || keyLess(best[v], best[next])) next = v;
    }
    in_tree[next] = 1;
    edges.push_back(MstEdge{best[next].a, best[next].b, best[next].w});
    u = next;
  }
  return edges;
}

// ---------------------------------------------------------------------------------------------
// Borůvka: every round, each component finds its cheapest edge to another component with a
// KD-tree search that prunes subtrees lying entirely in the query's component, and subtrees whose
// lower bound max(core_q, min core in subtree, box distance) exceeds the component's best so far.
class BoruvkaKdTree {
 public:
  BoruvkaKdTree(const std::vector<Point2>& pts, const std::vector<double>& core)
      : n_(static_cast<std::uint32_t>(pts.size())), perm_(n_) {
    std::iota(perm_.begin(), perm_.end(), 0u);
    nodes_.reserve(2 * (n_ / kLeafSize + 1));
    xs_.resize(n_);
    ys_.resize(n_);
    cores_.resize(n_);
    pts_ = &pts;
    core_ = &core;
    build(0, n_);
    for (std::uint32_t k = 0; k < n_; ++k) {
      xs_[k] = pts[perm_[k]].x;
      ys_[k] = pts[perm_[k]].y;
      cores_[k] = core[perm_[k]];
    }
  }

  /// The MST, grown from `seed`: edges of the MST already known (e.g. its short edges) and `uf`
  /// holding their components.
  std::vector<MstEdge> run(std::vector<MstEdge> seed = {}, UnionFind* seeded = nullptr) {
    std::vector<MstEdge> edges = std::move(seed);
    if (n_ < 2) return edges;
    edges.reserve(n_ - 1);
    UnionFind own_uf(seeded ? 0 : n_);
    UnionFind& uf = seeded ? *seeded : own_uf;
    std::vector<std::uint32_t> comp(n_);  // by tree position
    std::vector<EdgeKey> best(n_);        // by component root (original index)
    // Per tree position: the point's cheapest edge to another component, when known. Components
    // only grow, so it stays the cheapest for as long as its other end is outside.
    std::vector<EdgeKey> own(n_);
    // Per tree position: no edge from the point to another component is cheaper than this (it
    // only grows: the other components only lose points).
    std::vector<double> lower(n_, 0.0);
    std::vector<std::uint32_t> pos(n_);  // tree position of an original index
    for (std::uint32_t k = 0; k < n_; ++k) pos[perm_[k]] = k;
    std::size_t components = n_ - edges.size();
    while (components > 1) {
      for (std::uint32_t k = 0; k < n_; ++k) comp[k] = uf.find(perm_[k]);
      labelNodes(comp);
      std::fill(best.begin(), best.end(), EdgeKey{});
      for (std::uint32_t k = 0; k < n_; ++k) {  // the still valid edges first: tight bounds
        if (own[k].w == kInf) continue;
        const std::uint32_t other = own[k].a == perm_[k] ? own[k].b : own[k].a;
        if (comp[pos[other]] == comp[k]) {
          lower[k] = std::max(lower[k], own[k].w);
          own[k] = EdgeKey{};
        } else if (keyLess(own[k], best[comp[k]])) {
          best[comp[k]] = own[k];
        }
      }
      for (std::uint32_t k = 0; k < n_; ++k) {
        if (own[k].w != kInf) continue;
        const std::uint32_t c = comp[k];
        // No edge from k can beat the component's best.
        if (cores_[k] > best[c].w || lower[k] > best[c].w) continue;
        // Searched below the component's best: what it finds is the point's own cheapest edge.
        EdgeKey found = best[c];
        search(k, c, comp, found);
        if (keyLess(found, best[c])) {
          own[k] = found;
          best[c] = found;
        } else {
          lower[k] = std::max(lower[k], best[c].w);
        }
      }
      std::size_t merged = 0;
      for (std::uint32_t c = 0; c < n_; ++c) {
        if (best[c].w == kInf) continue;  // not a root, or (impossible) isolated
        if (uf.unite(best[c].a, best[c].b)) {
          edges.push_back(MstEdge{best[c].a, best[c].b, best[c].w});
          ++merged;
        }
      }
      if (merged == 0) break;  // defensive: cannot happen for finite input
      components -= merged;
    }
    std::sort(edges.begin(), edges.end(), [](const MstEdge& x, const MstEdge& y) {
      return keyLess(EdgeKey{x.weight, x.a, x.b}, EdgeKey{y.weight, y.a, y.b});
    });
    return edges;
  }

 private:
  static constexpr std::uint32_t kLeafSize = 16;
  struct Node {
    std::uint32_t lo, hi;  // range in perm_
    std::int32_t left = -1, right = -1;
    double min_x, min_y, max_x, max_y;
    double min_core;
    std::uint32_t comp;  // component of all its points, or kMixed
  };
  static constexpr std::uint32_t kMixed = std::numeric_limits<std::uint32_t>::max();

  std::int32_t build(std::uint32_t lo, std::uint32_t hi) {
    Node nd;
    nd.lo = lo;
    nd.hi = hi;
    nd.min_x = nd.min_y = kInf;
    nd.max_x = nd.max_y = -kInf;
    nd.min_core = kInf;
    nd.comp = kMixed;
    for (std::uint32_t k = lo; k < hi; ++k) {
      const Point2& p = (*pts_)[perm_[k]];
      nd.min_x = std::min(nd.min_x, p.x);
      nd.max_x = std::max(nd.max_x, p.x);
      nd.min_y = std::min(nd.min_y, p.y);
      nd.max_y = std::max(nd.max_y, p.y);
      nd.min_core = std::min(nd.min_core, (*core_)[perm_[k]]);
    }
    const auto id = static_cast<std::int32_t>(nodes_.size());
    nodes_.push_back(nd);
    if (hi - lo > kLeafSize) {
      const bool split_x = (nd.max_x - nd.min_x) >= (nd.max_y - nd.min_y);
      const std::uint32_t mid = lo + (hi - lo) / 2;
      std::nth_element(perm_.begin() + lo, perm_.begin() + mid, perm_.begin() + hi,
                       [&](std::uint32_t a, std::uint32_t b) {
                         const Point2& pa = (*pts_)[a];
                         const Point2& pb = (*pts_)[b];
                         const double va = split_x ? pa.x : pa.y, vb = split_x ? pb.x : pb.y;
                         return va < vb || (va == vb && a < b);
                       });
      const std::int32_t l = build(lo, mid);
      const std::int32_t r = build(mid, hi);
      nodes_[id].left = l;
      nodes_[id].right = r;
    }
    return id;
  }

  // Children have larger ids than parents: one reverse sweep labels bottom-up.
  void labelNodes(const std::vector<std::uint32_t>& comp) {
    for (std::size_t i = nodes_.size(); i-- > 0;) {
      Node& nd = nodes_[i];
      if (nd.left < 0) {
        std::uint32_t c = comp[nd.lo];
        for (std::uint32_t k = nd.lo + 1; k < nd.hi && c != kMixed; ++k) {
          if (comp[k] != c) c = kMixed;
        }
        nd.comp = c;
      } else {
        const std::uint32_t cl = nodes_[nd.left].comp, cr = nodes_[nd.right].comp;
        nd.comp = (cl == cr) ? cl : kMixed;
      }
    }
  }

  double boxDist(const Node& nd, double x, double y) const {
    const double dx = std::max({nd.min_x - x, 0.0, x - nd.max_x});
    const double dy = std::max({nd.min_y - y, 0.0, y - nd.max_y});
    return std::sqrt(dx * dx + dy * dy);
  }

  void search(std::uint32_t k, std::uint32_t c, const std::vector<std::uint32_t>& comp,
              EdgeKey& best) {
    const double qx = xs_[k], qy = ys_[k], qc = cores_[k];
    const std::uint32_t qi = perm_[k];
    stack_.clear();
    stack_.push_back(0);
    while (!stack_.empty()) {
      const Node& nd = nodes_[static_cast<std::size_t>(stack_.back())];
      stack_.pop_back();
      if (nd.comp == c) continue;
      // The box distance (sqrt of a sum of squares) can round above the hypot of a point in the
      // box: a margin far above that rounding keeps a subtree with an edge of the same weight
      // and a lower key (duplicate points) in the search.
      const double lb = std::max({qc, nd.min_core, boxDist(nd, qx, qy)});
      if (lb > best.w * (1.0 + 1e-12)) continue;
      if (nd.left < 0) {
        // The exact distance (hypot) only for points that the squared distance cannot rule out
        // (with a margin far above the rounding of either): the same edges, fewer hypot calls.
        const double bound2 = best.w * best.w * (1.0 + 1e-9);
        for (std::uint32_t j = nd.lo; j < nd.hi; ++j) {
          if (comp[j] == c || cores_[j] > best.w) continue;
          const double dx = qx - xs_[j], dy = qy - ys_[j];
          if (dx * dx + dy * dy > bound2) continue;
          const double w = std::max({qc, cores_[j], std::hypot(dx, dy)});
          if (w > best.w) continue;
          const EdgeKey key = makeKey(w, qi, perm_[j]);
          if (keyLess(key, best)) best = key;
        }
        continue;
      }
      const Node& l = nodes_[static_cast<std::size_t>(nd.left)];
      const Node& r = nodes_[static_cast<std::size_t>(nd.right)];
      // Visit the nearer child first: push it last.
      if (boxDist(l, qx, qy) <= boxDist(r, qx, qy)) {
        stack_.push_back(nd.right);
        stack_.push_back(nd.left);
      } else {
        stack_.push_back(nd.left);
        stack_.push_back(nd.right);
      }
    }
  }

  std::uint32_t n_;
  std::vector<std::uint32_t> perm_;
  std::vector<Node> nodes_;
  std::vector<double> xs_, ys_, cores_;
  const std::vector<Point2>* pts_ = nullptr;
  const std::vector<double>* core_ = nullptr;
  std::vector<std::int32_t> stack_;
};

// ---------------------------------------------------------------------------------------------
// The MST's short edges, level by level: at level L, the pairs of points in different components
// closer than r_L, found with a bucket grid of side r_L (r_{L+1} = 2 r_L), and Kruskal over the
// cheapest pair of each two components. Every edge of mutual-reachability weight ≤ r_L joins
// two points closer than r_L, i.e. points in the same or adjacent buckets; those of weight
// ≤ r_{L−1} lie inside components already, and of the edges between two components only the
// cheapest can be in the MST (any other closes a cycle on which it is the heaviest). So each
// level's Kruskal takes exactly the MST's edges of weight in (r_{L−1}, r_L] (the tie-broken order
// makes the MST unique). A level whose bucket pairs across components would exceed
// kPairsPerPoint per point is not run, and Borůvka joins what is left.
constexpr std::size_t kPairsPerPoint = 64;

class ShortEdgeLevels {
 public:
  ShortEdgeLevels(const std::vector<Point2>& pts, const std::vector<double>& core)
      : pts_(pts), core_(core), n_(pts.size()) {}

  /// The MST edges it takes (sorted), their components joined in `uf`.
  std::vector<MstEdge> run(UnionFind& uf) {
    std::vector<MstEdge> out;
    if (n_ < 2) return out;
    double min_x = kInf, min_y = kInf, max_x = -kInf, max_y = -kInf;
    for (const Point2& p : pts_) {
      min_x = std::min(min_x, p.x);
      min_y = std::min(min_y, p.y);
      max_x = std::max(max_x, p.x);
      max_y = std::max(max_y, p.y);
    }
    // The base side: 1/64 of the bounding box's mean spacing (buckets far finer than the densest
    // spot's spacing are cheap: each level costs O(n)), at least 2^-24 of its longer extent.
    const double extent = std::max(max_x - min_x, max_y - min_y);
    double side =
        std::max(std::sqrt((max_x - min_x) * (max_y - min_y) / static_cast<double>(n_)) / 64.0,
                 extent * 0x1p-24);
    if (!(side > 0.0) || !std::isfinite(side)) return out;  // coincident points: Borůvka alone
    comp_.resize(n_);
    for (std::uint32_t i = 0; i < n_; ++i) comp_[i] = i;
    baseBuckets(min_x, min_y, side);
    out.reserve(n_ - 1);
    std::size_t components = n_;
    for (int level = 0; components > 1 && level < 31; ++level, side *= 2.0) {
      if (level > 0) {
        for (std::uint32_t i = 0; i < n_; ++i) comp_[i] = uf.find(i);
        coarsen();
      }
      indexBuckets();
      if (pairBound() > kPairsPerPoint * n_) break;
      components -= kruskal(side * (1.0 - 1e-6), uf, out);
      if (key_.size() == 1) break;  // one bucket: every pair was a candidate
    }
    return out;
  }

 private:
  static constexpr std::uint32_t kMixed = std::numeric_limits<std::uint32_t>::max();

  // Each point's bucket at level 0 (below 2^25 a side), the points sorted by bucket.
  void baseBuckets(double min_x, double min_y, double side) {
    keyed_.resize(n_);
    for (std::uint32_t i = 0; i < n_; ++i) {
      const auto bx = static_cast<std::uint64_t>(std::floor((pts_[i].x - min_x) / side));
      const auto by = static_cast<std::uint64_t>(std::floor((pts_[i].y - min_y) / side));
      keyed_[i] = {bx << 32 | by, i};
    }
    std::sort(keyed_.begin(), keyed_.end());
  }

  // The next level's buckets (twice the side: floor(q / 2) = floor(floor(q) / 2)): the keys
  // shifted, each pair of columns 2m, 2m + 1 merged by row, so the order stays sorted in O(n).
  void coarsen() {
    for (auto& e : keyed_) {
      e.first = (e.first >> 33) << 32 | ((e.first & 0xffffffffu) >> 1);
    }
    merged_.resize(n_);
    std::size_t i = 0, o = 0;
    while (i < n_) {
      // One coarse column: the run of the old even column, then the run of the odd one, each
      // sorted by row.
      const std::uint64_t col = keyed_[i].first >> 32;
      std::size_t j = i;
      while (j < n_ && (keyed_[j].first >> 32) == col) ++j;
      std::size_t mid = i + 1;
      while (mid < j && keyed_[mid - 1].first <= keyed_[mid].first) ++mid;
      std::merge(keyed_.begin() + static_cast<std::ptrdiff_t>(i),
                 keyed_.begin() + static_cast<std::ptrdiff_t>(mid),
                 keyed_.begin() + static_cast<std::ptrdiff_t>(mid),
                 keyed_.begin() + static_cast<std::ptrdiff_t>(j),
                 merged_.begin() + static_cast<std::ptrdiff_t>(o),
                 [](const auto& x, const auto& y) { return x.first < y.first; });
      o += j - i;
      i = j;
    }
    keyed_.swap(merged_);
  }

  // The buckets of the sorted points, each with its points and their component when they
  // share one.
  void indexBuckets() {
    key_.clear();
    start_.clear();
    uniform_.clear();
    order_.resize(n_);
    for (std::size_t i = 0; i < n_; ++i) {
      const std::uint32_t c = comp_[keyed_[i].second];
      if (i == 0 || keyed_[i].first != keyed_[i - 1].first) {
        key_.push_back(keyed_[i].first);
        start_.push_back(static_cast<std::uint32_t>(i));
        uniform_.push_back(c);
      } else if (uniform_.back() != c) {
        uniform_.back() = kMixed;
      }
      order_[i] = keyed_[i].second;
    }
    start_.push_back(static_cast<std::uint32_t>(n_));
    // The points' data in bucket order: the pair loops read it in sequence.
    xs_.resize(n_);
    ys_.resize(n_);
    cs_.resize(n_);
    cp_.resize(n_);
    for (std::size_t i = 0; i < n_; ++i) {
      const std::uint32_t v = order_[i];
      xs_[i] = pts_[v].x;
      ys_[i] = pts_[v].y;
      cs_[i] = core_[v];
      cp_[i] = comp_[v];
    }
  }

  // f(a, b) for every bucket (a == b) and each occupied neighbour after it, leaving out pairs
  // whose points all share one component. The neighbours in the next column are found with a
  // pointer that only moves forward (the keys are sorted by column, then row).
  template <class F>
  void forBucketPairs(F&& f) const {
    const std::size_t m = key_.size();
    std::size_t p = 0;
    const auto visit = [&](std::size_t a, std::size_t b) {
      if (uniform_[a] == kMixed || uniform_[a] != uniform_[b]) f(a, b);
    };
    for (std::size_t a = 0; a < m; ++a) {
      if (uniform_[a] == kMixed) f(a, a);
      const std::uint64_t bx = key_[a] >> 32, by = key_[a] & 0xffffffffu;
      if (a + 1 < m && key_[a + 1] == (bx << 32 | (by + 1))) visit(a, a + 1);
      const std::uint64_t lo = (bx + 1) << 32 | (by > 0 ? by - 1 : 0);
      const std::uint64_t hi = (bx + 1) << 32 | (by + 1);
      p = std::max(p, a + 1);
      while (p < m && key_[p] < lo) ++p;
      for (std::size_t q = p; q < m && key_[q] <= hi; ++q) visit(a, q);
    }
  }

  std::size_t pairBound() const {
    std::size_t pairs = 0;
    forBucketPairs([&](std::size_t a, std::size_t b) {
      const std::size_t na = start_[a + 1] - start_[a], nb = start_[b + 1] - start_[b];
      pairs += a == b ? na * (na - 1) / 2 : na * nb;
    });
    return pairs;
  }

  // Kruskal over the cheapest pair of weight ≤ r of each two components; returns the edges it
  // added to `out` (which stays sorted: this level's weights exceed the earlier levels').
  std::size_t kruskal(double r, UnionFind& uf, std::vector<MstEdge>& out) {
    best_.clear();
    const double r2 = r * r * (1.0 + 1e-9);
    forBucketPairs([&](std::size_t a, std::size_t b) {
      for (std::uint32_t s = start_[a]; s < start_[a + 1]; ++s) {
        const double xi = xs_[s], yi = ys_[s], ci = cs_[s];
        const std::uint32_t pi = cp_[s];
        if (ci > r) continue;
        for (std::uint32_t t = (a == b ? s + 1 : start_[b]); t < start_[b + 1]; ++t) {
          const double dx = xi - xs_[t], dy = yi - ys_[t];
          if (dx * dx + dy * dy > r2 || cp_[t] == pi || cs_[t] > r) continue;
          const double w = std::max({ci, cs_[t], std::hypot(dx, dy)});
          if (w > r) continue;
          const std::uint64_t lo = std::min(pi, cp_[t]), hi = std::max(pi, cp_[t]);
          const EdgeKey key = makeKey(w, order_[s], order_[t]);
          const auto [it, inserted] = best_.try_emplace(lo << 32 | hi, key);
          if (!inserted && keyLess(key, it->second)) it->second = key;
        }
      }
    });
    cand_.clear();
    for (const auto& [pair, key] : best_) cand_.push_back(key);
    std::sort(cand_.begin(), cand_.end(), keyLess);
    std::size_t added = 0;
    for (const EdgeKey& e : cand_) {
      if (uf.unite(e.a, e.b)) {
        out.push_back(MstEdge{e.a, e.b, e.w});
        ++added;
      }
    }
    return added;
  }

  const std::vector<Point2>& pts_;
  const std::vector<double>& core_;
  std::size_t n_;
  std::vector<std::uint32_t> comp_, start_, uniform_, order_, cp_;
  std::vector<double> xs_, ys_, cs_;
  std::vector<std::uint64_t> key_;
  std::vector<std::pair<std::uint64_t, std::uint32_t>> keyed_, merged_;
  std::unordered_map<std::uint64_t, EdgeKey> best_;
  std::vector<EdgeKey> cand_;
};

// ---------------------------------------------------------------------------------------------
// Single-linkage dendrogram: leaves 0..n−1, merge m is node n + m.
struct Dendrogram {
  std::vector<std::uint32_t> left, right, size;
  std::vector<double> distance;
};

Dendrogram singleLinkage(std::size_t n, const std::vector<MstEdge>& mst_sorted,
                         const std::uint32_t* weights) {
  Dendrogram d;
  const std::size_t m = mst_sorted.size();
  d.left.resize(m);
  d.right.resize(m);
  d.size.resize(m);
  d.distance.resize(m);
  UnionFind uf(n);
  std::vector<std::uint32_t> node_of_root(n);
  std::iota(node_of_root.begin(), node_of_root.end(), 0u);
  auto node_size = [&](std::uint32_t node) {
    return node < n ? (weights ? weights[node] : 1u) : d.size[node - n];
  };
  for (std::size_t i = 0; i < m; ++i) {
    const auto& e = mst_sorted[i];
    const std::uint32_t ra = uf.find(e.a), rb = uf.find(e.b);
    const std::uint32_t na = node_of_root[ra], nb = node_of_root[rb];
    d.left[i] = na;
    d.right[i] = nb;
    d.distance[i] = e.weight;
    d.size[i] = node_size(na) + node_size(nb);
    uf.unite(ra, rb);
    node_of_root[uf.find(ra)] = static_cast<std::uint32_t>(n + i);
  }
  return d;
}

// Core distances; weights == nullptr: every point weighs 1.
std::vector<double> coreDistancesImpl(const std::vector<Point2>& points,
                                      const std::uint32_t* weights, int min_samples) {
  const std::size_t n = points.size();
  std::vector<double> core(n, 0.0);
  if (n == 0) return core;
  std::uint64_t total = n;
  if (weights) total = std::accumulate(weights, weights + n, std::uint64_t{0});
  const auto k = static_cast<std::size_t>(
      std::min<std::uint64_t>(static_cast<std::uint64_t>(std::max(min_samples, 1)), total));
  if (k == 1) return core;  // the point itself
  // Every weight is >= 1: the k-th unit of weight lies among the k nearest points.
  const std::size_t kn = std::min(k, n);
  PointCloudAdaptor adaptor{points};
  NanoKdTree tree(2, adaptor, nanoflann::KDTreeSingleIndexAdaptorParams(16));
  std::vector<std::uint32_t> idx(kn);
  std::vector<double> d2(kn);
  for (std::size_t i = 0; i < n; ++i) {
    if (weights && weights[i] >= k) continue;  // its own copies reach k: 0
    const double q[2] = {points[i].x, points[i].y};
    const std::size_t found = tree.knnSearch(q, kn, idx.data(), d2.data());
    if (!weights) {
      core[i] = std::sqrt(d2[found - 1]);
      continue;
    }
    std::uint64_t acc = 0;
    std::size_t j = 0;
    for (; j + 1 < found; ++j) {  // the point at which the summed weight first reaches k
      acc += weights[idx[j]];
      if (acc >= k) break;
    }
    core[i] = std::sqrt(d2[j]);
  }
  return core;
}

// The condensed tree; weights == nullptr: every point weighs 1; core == nullptr: a point still
// in a cluster when the walk reaches it leaves at λ = ∞.
std::vector<CondensedEntry> condensedTreeImpl(std::size_t n, const std::vector<MstEdge>& mst_sorted,
                                              int min_cluster_size, double distance_floor_m,
                                              const std::uint32_t* weights, const double* core) {
  std::vector<CondensedEntry> out;
  if (n < 2 || mst_sorted.size() + 1 != n) return out;
  const Dendrogram d = singleLinkage(n, mst_sorted, weights);
  const auto mcs = static_cast<std::uint32_t>(min_cluster_size);
  auto point_weight = [&](std::uint32_t v) { return weights ? weights[v] : 1u; };
  auto size_of = [&](std::uint32_t node) {
    return node < n ? point_weight(node) : d.size[node - n];
  };
  auto lambda_of = [&](std::uint32_t node) {
    return 1.0 / std::max(d.distance[node - n], distance_floor_m);
  };
  // Every point under `node` leaves `cluster` at `lambda`.
  std::vector<std::uint32_t> leaf_stack;
  auto fall_out = [&](std::uint32_t node, int cluster, double lambda) {
    leaf_stack.assign(1, node);
    while (!leaf_stack.empty()) {
      const std::uint32_t v = leaf_stack.back();
      leaf_stack.pop_back();
      if (v < n) {
        out.push_back(CondensedEntry{cluster, static_cast<int>(v), false, lambda, point_weight(v)});
      } else {
        leaf_stack.push_back(d.right[v - n]);
        leaf_stack.push_back(d.left[v - n]);
      }
    }
  };
  int next_cluster = 1;
  struct Work {
    std::uint32_t node;
    int cluster;
  };
  std::vector<Work> work{{static_cast<std::uint32_t>(2 * n - 2), 0}};
  while (!work.empty()) {
    const Work w = work.back();
    work.pop_back();
    std::uint32_t node = w.node;
    while (true) {
      if (node < n) {  // a point still in the cluster: alone it weighs >= min_cluster_size
        const double lambda = core ? 1.0 / std::max(core[node], distance_floor_m) : kInf;
        out.push_back(
            CondensedEntry{w.cluster, static_cast<int>(node), false, lambda, point_weight(node)});
        break;
      }
      const std::uint32_t l = d.left[node - n], r = d.right[node - n];
      const double lambda = lambda_of(node);
      const std::uint32_t sl = size_of(l), sr = size_of(r);
      if (sl >= mcs && sr >= mcs) {
        const int cl = next_cluster++, cr = next_cluster++;
        out.push_back(CondensedEntry{w.cluster, cl, true, lambda, sl});
        out.push_back(CondensedEntry{w.cluster, cr, true, lambda, sr});
        work.push_back(Work{r, cr});
        work.push_back(Work{l, cl});
        break;
      }
      if (sl < mcs && sr < mcs) {
        fall_out(l, w.cluster, lambda);
        fall_out(r, w.cluster, lambda);
        break;
      }
      // One side too small: its points leave, the cluster carries on in the other side.
      if (sl >= mcs) {
        fall_out(r, w.cluster, lambda);
        node = l;
      } else {
        fall_out(l, w.cluster, lambda);
        node = r;
      }
    }
  }
  return out;
}

}  // namespace

// ---------------------------------------------------------------------------------------------
std::vector<double> coreDistances(const std::vector<Point2>& points, int min_samples) {
  return coreDistancesImpl(points, nullptr, min_samples);
}

std::vector<double> coreDistances(const std::vector<Point2>& points,
                                  const std::vector<std::uint32_t>& weights, int min_samples) {
  if (weights.size() != points.size()) {
    throw std::invalid_argument("coreDistances: one weight per point");
  }
  return coreDistancesImpl(points, weights.data(), min_samples);
}

std::vector<MstEdge> mutualReachabilityMst(const std::vector<Point2>& points,
                                           const std::vector<double>& core_distances,
                                           MstAlgorithm algorithm) {
  if (core_distances.size() != points.size()) {
    throw std::invalid_argument("mutualReachabilityMst: one core distance per point");
  }
  if (algorithm == MstAlgorithm::kAuto) {
    algorithm = points.size() < 128 ? MstAlgorithm::kPrim : MstAlgorithm::kShortEdgesBoruvka;
  }
  std::vector<MstEdge> edges;
  if (algorithm == MstAlgorithm::kPrim) {
    edges = primMst(points, core_distances);
    std::sort(edges.begin(), edges.end(), [](const MstEdge& x, const MstEdge& y) {
      return keyLess(EdgeKey{x.weight, x.a, x.b}, EdgeKey{y.weight, y.a, y.b});
    });
  } else if (algorithm == MstAlgorithm::kBoruvkaKdTree) {
    edges = BoruvkaKdTree(points, core_distances).run();
  } else {
    UnionFind uf(points.size());
    std::vector<MstEdge> short_edges = ShortEdgeLevels(points, core_distances).run(uf);
    if (short_edges.size() + 1 < points.size()) {  // Borůvka joins the rest and sorts
      edges = BoruvkaKdTree(points, core_distances).run(std::move(short_edges), &uf);
    } else {  // Kruskal's order is the sorted order
      edges = std::move(short_edges);
    }
  }
  return edges;
}

std::vector<CondensedEntry> condensedTree(std::size_t n, const std::vector<MstEdge>& mst_sorted,
                                          int min_cluster_size, double distance_floor_m) {
  return condensedTreeImpl(n, mst_sorted, min_cluster_size, distance_floor_m, nullptr, nullptr);
}

std::vector<CondensedEntry> condensedTree(const std::vector<std::uint32_t>& weights,
                                          const std::vector<double>& core_distances,
                                          const std::vector<MstEdge>& mst_sorted,
                                          int min_cluster_size, double distance_floor_m) {
  if (core_distances.size() != weights.size()) {
    throw std::invalid_argument("condensedTree: one core distance per weight");
  }
  return condensedTreeImpl(weights.size(), mst_sorted, min_cluster_size, distance_floor_m,
                           weights.data(), core_distances.data());
}

namespace {

// Labels from a condensed tree. Fills labels/probabilities/stabilities/num_clusters.
void selectAndLabel(std::size_t n, const std::vector<CondensedEntry>& tree, const HdbscanParams& p,
                    HdbscanResult& res) {
  res.labels.assign(n, -1);
  res.probabilities.assign(n, 0.0);
  res.stabilities.clear();
  res.num_clusters = 0;
  if (tree.empty()) return;
  int num_c = 1;
  for (const auto& e : tree) {
    if (e.child_is_cluster) num_c = std::max(num_c, e.child + 1);
  }
  std::vector<int> parent(num_c, -1);
  std::vector<double> birth(num_c, 0.0), stability(num_c, 0.0);
  std::vector<std::vector<int>> children(num_c);
  std::vector<int> fell_from(n, -1);
  std::vector<double> point_lambda(n, 0.0);
  for (const auto& e : tree) {
    if (e.child_is_cluster) {
      parent[e.child] = e.parent;
      birth[e.child] = e.lambda;
      children[e.parent].push_back(e.child);
    } else {
      fell_from[e.child] = e.parent;
      point_lambda[e.child] = e.lambda;
    }
  }
  for (const auto& e : tree) {
    stability[e.parent] += (e.lambda - birth[e.parent]) * static_cast<double>(e.size);
  }

  std::vector<char> selected(num_c, 0);
  const int first = p.allow_single_cluster ? 0 : 1;
  if (p.selection == ClusterSelection::kLeaf) {
    for (int c = first; c < num_c; ++c) selected[c] = children[c].empty() ? 1 : 0;
  } else {
    std::vector<double> value = stability;
    for (int c = num_c - 1; c >= first; --c) {
      if (children[c].empty()) {
        selected[c] = 1;
        continue;
      }
      double sub = 0.0;
      for (int ch : children[c]) sub += value[ch];
      if (sub > stability[c]) {
        value[c] = sub;
      } else {
        selected[c] = 1;
      }
    }
  }
  // Top-down: a cluster is final when selected and no ancestor is; sel_anc = its final cluster.
  std::vector<int> sel_anc(num_c, -1);
  for (int c = 0; c < num_c; ++c) {  // parents have smaller ids
    const int up = c == 0 ? -1 : sel_anc[parent[c]];
    sel_anc[c] = up >= 0 ? up : (selected[c] ? c : -1);
  }
  std::vector<int> label_of(num_c, -1);
  for (int c = 0; c < num_c; ++c) {
    if (sel_anc[c] == c) {
      label_of[c] = res.num_clusters++;
      res.stabilities.push_back(stability[c]);
    }
  }
  double root_max_lambda = 0.0;
  for (const auto& e : tree) {
    if (e.parent == 0) root_max_lambda = std::max(root_max_lambda, e.lambda);
  }
  std::vector<double> max_lambda(static_cast<std::size_t>(res.num_clusters), 0.0);
  for (std::size_t i = 0; i < n; ++i) {
    if (fell_from[i] < 0) continue;
    const int s = sel_anc[fell_from[i]];
    if (s < 0) continue;
    if (s == 0 && fell_from[i] == 0) {  // left the root directly, the root being the cluster
      const bool member = p.root_member_max_distance_m > 0.0
                              ? point_lambda[i] >= 1.0 / p.root_member_max_distance_m
                              : point_lambda[i] >= root_max_lambda;
      if (!member) continue;
    }
    const int lab = label_of[s];
    res.labels[i] = lab;
    max_lambda[lab] = std::max(max_lambda[lab], point_lambda[i]);
  }
  for (std::size_t i = 0; i < n; ++i) {
    const int lab = res.labels[i];
    if (lab < 0) continue;
    const double ml = max_lambda[lab];
    res.probabilities[i] = (std::isinf(ml) || ml <= 0.0) ? 1.0 : std::min(point_lambda[i], ml) / ml;
  }
}

HdbscanResult clusterAll(const std::vector<Point2>& pts, const std::vector<std::uint32_t>* weights,
                         int mcs, int ms, const HdbscanParams& p, std::vector<double>* core_out) {
  HdbscanResult res;
  const std::size_t n = pts.size();
  res.clustered_points = n;
  res.labels.assign(n, -1);
  res.probabilities.assign(n, 0.0);
  const std::uint32_t* w = weights ? weights->data() : nullptr;
  std::vector<double> core = coreDistancesImpl(pts, w, ms);
  const std::uint64_t total =
      w ? std::accumulate(w, w + n, std::uint64_t{0}) : static_cast<std::uint64_t>(n);
  if (n >= 2 && total >= static_cast<std::uint64_t>(mcs)) {
    const auto mst = mutualReachabilityMst(pts, core, p.mst);
    const auto tree =
        condensedTreeImpl(n, mst, mcs, p.distance_floor_m, w, w ? core.data() : nullptr);
    selectAndLabel(n, tree, p, res);
  }
  if (core_out) *core_out = std::move(core);
  return res;
}

HdbscanResult run(const std::vector<Point2>& points, const std::vector<std::uint32_t>* weights,
                  const HdbscanParams& params) {
  if (params.min_cluster_size < 2) {
    throw std::invalid_argument("hdbscan: min_cluster_size must be >= 2");
  }
  if (params.min_samples < 0) throw std::invalid_argument("hdbscan: min_samples must be >= 0");
  if (!(params.distance_floor_m > 0.0)) {
    throw std::invalid_argument("hdbscan: distance_floor_m must be > 0");
  }
  for (const auto& pt : points) {
    if (!std::isfinite(pt.x) || !std::isfinite(pt.y)) {
      throw std::invalid_argument("hdbscan: non-finite point");
    }
  }
  if (weights) {
    if (weights->size() != points.size()) {
      throw std::invalid_argument("hdbscan: one weight per point");
    }
    if (std::find(weights->begin(), weights->end(), 0u) != weights->end()) {
      throw std::invalid_argument("hdbscan: weights must be >= 1");
    }
  }
  const int mcs = params.min_cluster_size;
  const int ms = params.min_samples == 0 ? mcs : params.min_samples;
  const std::size_t n = points.size();
  if (params.max_points == 0 || n <= params.max_points) {
    return clusterAll(points, weights, mcs, ms, params, nullptr);
  }

  // Deterministic subsample: every (n/m)-th point in input order.
  const std::size_t m = std::max<std::size_t>(params.max_points, 2);
  std::vector<Point2> sample(m);
  std::vector<std::uint32_t> sample_w;
  std::vector<char> is_sampled(n, 0);
  std::vector<std::size_t> sample_index(m);
  std::uint64_t total = 0, sampled = 0;
  for (std::size_t k = 0; k < m; ++k) {
    const std::size_t i = k * n / m;  // strictly increasing since n > m
    sample[k] = points[i];
    sample_index[k] = i;
    is_sampled[i] = 1;
    if (weights) {
      sample_w.push_back((*weights)[i]);
      sampled += (*weights)[i];
    }
  }
  if (weights) total = std::accumulate(weights->begin(), weights->end(), std::uint64_t{0});
  const double ratio = weights ? static_cast<double>(sampled) / static_cast<double>(total)
                               : static_cast<double>(m) / static_cast<double>(n);
  const int mcs_s = std::max(2, static_cast<int>(std::lround(mcs * ratio)));
  const int ms_s = std::max(1, static_cast<int>(std::lround(ms * ratio)));
  std::vector<double> core_s;
  const HdbscanResult sub =
      clusterAll(sample, weights ? &sample_w : nullptr, mcs_s, ms_s, params, &core_s);

  HdbscanResult res;
  res.clustered_points = m;
  res.num_clusters = sub.num_clusters;
  res.stabilities = sub.stabilities;
  res.labels.assign(n, -1);
  res.probabilities.assign(n, 0.0);
  for (std::size_t k = 0; k < m; ++k) {
    res.labels[sample_index[k]] = sub.labels[k];
    res.probabilities[sample_index[k]] = sub.probabilities[k];
  }
  PointCloudAdaptor adaptor{sample};
  NanoKdTree tree(2, adaptor, nanoflann::KDTreeSingleIndexAdaptorParams(16));
  for (std::size_t i = 0; i < n; ++i) {
    if (is_sampled[i]) continue;
    const double q[2] = {points[i].x, points[i].y};
    std::uint32_t j = 0;
    double d2 = 0.0;
    tree.knnSearch(q, 1, &j, &d2);
    // Weighted: a heavy sampled point has core distance 0; its cell-sized reach is the floor.
    const double reach = weights ? std::max(core_s[j], params.distance_floor_m) : core_s[j];
    if (sub.labels[j] >= 0 && std::sqrt(d2) <= reach) {
      res.labels[i] = sub.labels[j];
      res.probabilities[i] = sub.probabilities[j];
    }
  }
  return res;
}

}  // namespace

HdbscanResult hdbscan(const std::vector<Point2>& points, const HdbscanParams& params) {
  return run(points, nullptr, params);
}

HdbscanResult hdbscan(const std::vector<Point2>& points, const std::vector<std::uint32_t>& weights,
                      const HdbscanParams& params) {
  return run(points, &weights, params);
}

}  // namespace rdogm::cluster
