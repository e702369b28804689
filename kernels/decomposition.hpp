#pragma once
// Block (k-d) decomposition of a volume into n = 2^s sub-volumes for binary swap.
//
// Invariant (tested for every n up to 1024): the split at tree level l (root l = 0) is made on
// axis l mod 3 and separates the ranks that differ in bit b = s - 1 - l. Binary-swap stage k
// pairs ranks differing in bit k - 1, so at every stage the two partners hold the images of
// the two sibling halves of one split: which one is in front follows from the view direction
// and that split's axis alone (for an orthographic view, the sign of the direction's component
// along it).
//
// Boxes are in voxel indices. With voxel spacing the physical boxes are these scaled by a
// positive factor per axis: the midpoint split is the physical midpoint too, and the sign of
// a direction's component along an axis is the same in voxel and physical space, so the
// front/back order does not depend on the spacing (the ray caster maps rays into voxel space
// by dividing by the spacing, which keeps every sign).
#include "schedule.hpp"
#include "volume.hpp"

#include <array>
#include <vector>

namespace sortlast {

class KdDecomposition {
public:
  // Throws std::invalid_argument for n not a power of two.
  KdDecomposition(const Box3& volume, int n);

  int processors() const { return static_cast<int>(leaves_.size()); }
  int stages() const { return stages_; }
  const Box3& leaf(int rank) const { return leaves_.at(static_cast<std::size_t>(rank)); }
  // Axis of the split that separates ranks differing in `bit`.
  int axis_of_bit(int bit) const { return (stages_ - 1 - bit) % 3; }
  // Box of the subtree holding `rank` whose ranks share all bits >= `bit` (bit = stages(): the
  // whole volume; bit = 0: the leaf).
  Box3 subtree(int rank, int bit) const;
  // Per-level front/back flags for an orthographic view along `direction` (the way rays go).
  VisibilityOrder visibility(const std::array<float, 3>& direction) const;

private:
  Box3 volume_;
  int stages_;
  std::vector<Box3> leaves_;
};

// Splits `box` on `axis` at the midpoint (low half gets the smaller part for odd extents).
void split_box(const Box3& box, int axis, Box3& low, Box3& high);

} // namespace sortlast
