#pragma once
// The grouping every compositing schedule and the volume decomposition share: processors are
// the leaves 0..n-1 of a tree whose nodes are contiguous rank intervals, all leaves at the same
// depth. Level 0 holds the leaves, level depth() the root [0, n). A node of level l splits the
// box of its sub-volume into slabs, one per child, along axis (depth() - l) mod 3 (the root on
// x), with slab thicknesses proportional to the children's leaf counts; so every node is a
// convex sub-volume, the children of a node are ordered along one axis, and any view orders
// them front to back by the sign of its direction along that axis (see VisibilityOrder).
//
// Binary swap needs the binary tree (n = 2^s; level b + 1 separates ranks differing in bit b).
// Other schedules group differently (radix-k: k-ary levels; 2-3 swap: nodes of 2 or 3), but
// a k-ary level with k = 2^a is refined into a binary levels, so for a power-of-two n every
// schedule whose groups are powers of two composites the same subimages.
#include <string>
#include <vector>

namespace sortlast {

class CompositingTree {
public:
  CompositingTree() = default;
  // levels[l - 1] lists, for level l, how many level-(l - 1) nodes each node groups (left to
  // right). Throws std::invalid_argument unless the counts nest exactly into one root.
  CompositingTree(int leaves, std::vector<std::vector<int>> levels);

  static CompositingTree binary(int n);                            // n = 2^s (throws otherwise)
  static CompositingTree uniform(const std::vector<int>& arities); // leaf level first
  // Any n >= 1: groups of 2 (and one group of 3 where a level has an odd count); for n = 2^s
  // this is the binary tree.
  static CompositingTree two_three(int n);
  // The tree a schedule uses unless it needs its own: two_three(n).
  static CompositingTree standard(int n) { return two_three(n); }

  int leaves() const { return leaves_; }
  int depth() const { return static_cast<int>(starts_.size()) - 1; }
  // [first, last) of the level-l node holding `rank`.
  int node_first(int rank, int level) const;
  int node_last(int rank, int level) const;
  // Index of the level-l node holding rank, and the level's node starts (n appended).
  int node_index(int rank, int level) const;
  const std::vector<int>& starts(int level) const;
  // Axis (0 = x, 1 = y, 2 = z) along which the level's nodes split their box.
  int axis(int level) const { return (depth() - level) % 3; }
  bool is_binary() const;
  // How many level-(l - 1) nodes each level-l node groups, left to right.
  std::vector<int> child_counts(int level) const;
  // The shape as text (for cache keys): per level, how many nodes below each node groups,
  // e.g. "2,3|2" for n = 5.
  std::string shape() const;

private:
  int leaves_ = 0;
  std::vector<std::vector<int>> starts_;  // [level] node starts, leaves_ appended
  std::vector<std::vector<int>> node_of_; // [level][rank] node index
};

} // namespace sortlast
