#pragma once
// Piecewise-linear transfer function over the normalised voxel value [0, 1]: colour (r, g, b in
// [0, 1], not premultiplied) and opacity per voxel length. Classification after interpolation.
#include "pixel.hpp"

#include <string>
#include <vector>

namespace sortlast {

struct TfPoint {
  float value, r, g, b, alpha;
};

class TransferFunction {
public:
  // Throws std::invalid_argument (naming the point) unless there are >= 2 points with strictly
  // increasing values in [0, 1] and colours and opacities in [0, 1].
  explicit TransferFunction(std::vector<TfPoint> points);
  const std::vector<TfPoint>& points() const { return points_; }
  // Interpolated (r, g, b, alpha per voxel length) at a normalised value; clamped outside.
  TfPoint at(float value) const;

private:
  std::vector<TfPoint> points_;
};

// The default transfer function of a phantom (soft tissue faint, bone bright and dense).
TransferFunction default_transfer_function(const std::string& phantom);

// Classification table for one sampling step: entry i holds the premultiplied sample colour of
// normalised value i / (size - 1), with opacity corrected for the step length,
// alpha_step = 1 - (1 - alpha)^step. A prefix count of non-zero opacities answers "can any
// value in [lo, hi] be visible?" in O(1): that is what empty-space skipping asks per brick.
class ClassificationTable {
public:
  static constexpr int kSize = 4096;
  ClassificationTable(const TransferFunction& tf, float step);
  // Nearest entry for a normalised value (clamped to [0, 1]).
  int index_of(float normalised) const {
    const float f = normalised * (kSize - 1) + 0.5f;
    return f <= 0.0f ? 0 : (f >= kSize - 1 ? kSize - 1 : static_cast<int>(f));
  }
  const Pixel& lookup(float normalised) const {
    return table_[static_cast<std::size_t>(index_of(normalised))];
  }
  // Whether any entry with index in [lo, hi] has non-zero opacity.
  bool any_visible(int lo, int hi) const {
    return visible_prefix_[static_cast<std::size_t>(hi) + 1] -
               visible_prefix_[static_cast<std::size_t>(lo)] >
           0;
  }

private:
  std::vector<Pixel> table_;
  std::vector<int> visible_prefix_;
};

} // namespace sortlast
