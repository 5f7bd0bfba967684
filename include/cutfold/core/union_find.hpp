// Union-find over 0..n-1, with path halving: the one disjoint-set forest
// of the library (faces glued into a surface, seams joined into a tree of
// loops, a drawing's pieces grouped into regions). Cost: amortized
// O(log n) per call (path halving without union by rank).
#pragma once

#include <cstdint>
#include <numeric>
#include <vector>

namespace cutfold {

class UnionFind {
 public:
  explicit UnionFind(std::size_t n) : parent_(n) { std::iota(parent_.begin(), parent_.end(), std::uint32_t{0}); }
  // The representative of x's set.
  std::uint32_t find(std::uint32_t x) {
    while (parent_[x] != x) x = parent_[x] = parent_[parent_[x]];
    return x;
  }
  // Joins the sets of a and b, a's root under b's; false when they were one set.
  bool unite(std::uint32_t a, std::uint32_t b) {
    a = find(a);
    b = find(b);
    if (a == b) return false;
    parent_[a] = b;
    return true;
  }

 private:
  std::vector<std::uint32_t> parent_;
};

}  // namespace cutfold
