#pragma once
// The volume decomposition into one sub-volume per processor, following a compositing tree
// (compositing_tree.hpp): a node of level l splits its box on axis tree.axis(l) into slabs,
// one per child, as thick as the child's share of the node's leaves. For the binary tree of
// n = 2^s (binary swap) this is the k-d decomposition: the split at tree level l (root l = 0)
// is made on axis l mod 3 at the midpoint and separates the ranks that differ in bit s - 1 - l.
//
// Invariant (tested for every n up to 1024): the children of every node are convex and ordered
// along the node's axis, so which one is in front follows from the view direction and that
// axis alone (for an orthographic view, the sign of the direction's component along it).
//
// Boxes are in voxel indices. With voxel spacing the physical boxes are these scaled by a
// positive factor per axis: the split planes scale with them, and the sign of a direction's
// component along an axis is the same in voxel and physical space, so the front/back order
// does not depend on the spacing (the ray caster maps rays into voxel space by dividing by the
// spacing, which keeps every sign).
#include "compositing/compositing_tree.hpp"
#include "compositing/schedule.hpp"
#include "scene/volume.hpp"

#include <array>
#include <vector>

namespace sortlast {

class KdDecomposition {
public:
  // The binary tree of n; throws std::invalid_argument for n not a power of two.
  KdDecomposition(const Box3& volume, int n);
  KdDecomposition(const Box3& volume, CompositingTree tree);

  int processors() const { return static_cast<int>(leaves_.size()); }
  int stages() const { return tree_.depth(); }
  const CompositingTree& tree() const { return tree_; }
  const Box3& leaf(int rank) const { return leaves_.at(static_cast<std::size_t>(rank)); }
  // Binary trees: axis of the split that separates ranks differing in `bit`.
  int axis_of_bit(int bit) const { return tree_.axis(bit + 1); }
  // Box of the level-`level` node holding `rank` (level = stages(): the whole volume; 0: the
  // leaf). For the binary tree the node's ranks share all bits >= level.
  Box3 subtree(int rank, int level) const;
  // Per-level front/back flags for an orthographic view along `direction` (the way rays go).
  VisibilityOrder visibility(const std::array<float, 3>& direction) const;

private:
  Box3 volume_;
  CompositingTree tree_;
  std::vector<std::vector<Box3>> boxes_; // [level][node]
  std::vector<Box3> leaves_;
};

} // namespace sortlast
