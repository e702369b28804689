#pragma once
// Piecewise-linear transfer function: colour (r, g, b in [0, 1], not premultiplied) and opacity
// per unit length (a voxel for phantoms, a millimetre for CT with spacing in mm). Its points are
// either normalised voxel values in [0, 1] (stored / value_max, the original convention) or
// values in the volume's unit (Hounsfield units for CT and phantoms; see volume.hpp), so one
// HU transfer function means the same tissue on every volume. Classification after
// interpolation.
#include "compositing/pixel.hpp"
#include "scene/volume.hpp"

#include <string>
#include <vector>

namespace sortlast {

struct TfPoint {
  float value, r, g, b, alpha;
};

enum class TfUnits { Normalised, Value }; // [0, 1] of value_max, or the volume's value (HU)

class TransferFunction {
public:
  // Throws std::invalid_argument (naming the point) unless there are >= 2 points with strictly
  // increasing values (in [0, 1] when normalised, finite otherwise) and colours and opacities
  // in [0, 1].
  explicit TransferFunction(std::vector<TfPoint> points, TfUnits units = TfUnits::Normalised);
  const std::vector<TfPoint>& points() const { return points_; }
  TfUnits units() const { return units_; }
  // Interpolated (r, g, b, alpha per unit length) at a value in the function's units; clamped
  // outside.
  TfPoint at(float value) const;

private:
  std::vector<TfPoint> points_;
  TfUnits units_ = TfUnits::Normalised;
};

// The default transfer function of a phantom (soft tissue faint, bone bright and dense; the
// textured phantoms belly-v3 and skull-v3 default to the "ct-vessels-bone" preset).
TransferFunction default_transfer_function(const std::string& phantom);

// Named clinical volume-rendering presets, in Hounsfield units (alpha per unit length: per voxel
// for phantoms, per mm for CT with spacing in mm), so they apply to any volume with an HU value
// map. transfer_function.cpp gives each one's control points and where its shape comes from:
// - "ct-bone": bone only (cortical bone opaque; contrast blood, soft tissue and air clear);
// - "ct-vessels-bone": contrast-enhanced vessels (~150-500 HU) and bone, soft tissue clear;
// - "ct-soft-tissue": translucent skin and soft tissue, contrast vessels and bone denser;
// - "ct-abdomen": soft tissue and organs translucent with fat and gas fully transparent.
const std::vector<std::string>& transfer_function_preset_names();
// Throws std::invalid_argument for an unknown name (listing the valid ones).
TransferFunction transfer_function_preset(const std::string& name);

// Classification table for one sampling step: entry i holds the premultiplied sample colour of
// normalised value i / (size - 1), with opacity corrected for the step length,
// alpha_step = 1 - (1 - alpha)^step. A prefix count of non-zero opacities answers "can any
// value in [lo, hi] be visible?" in O(1): that is what empty-space skipping asks per brick.
// A function in value units is evaluated at each entry's value, to_value(n * value_max). The
// table has one entry per stored integer when value_max exceeds 4095 (so 16-bit data keeps
// its full resolution), else 4096 entries (exactly the original table for normalised points).
class ClassificationTable {
public:
  static constexpr int kSize = 4096; // the minimum size
  ClassificationTable(const TransferFunction& tf, float step, float value_max = 4095.0f,
                      const ValueMap& to_value = {});
  int size() const { return size_; }
  // Nearest entry for a normalised value (clamped to [0, 1]).
  int index_of(float normalised) const {
    const float f = normalised * (size_ - 1) + 0.5f;
    return f <= 0.0f ? 0 : (f >= size_ - 1 ? size_ - 1 : static_cast<int>(f));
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
  int size_ = kSize;
  std::vector<Pixel> table_;
  std::vector<int> visible_prefix_;
};

} // namespace sortlast
