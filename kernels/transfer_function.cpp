#include "transfer_function.hpp"

#include <algorithm>
#include <cmath>
#include <fmt/format.h>
#include <stdexcept>

namespace sortlast {

TransferFunction::TransferFunction(std::vector<TfPoint> points) : points_(std::move(points)) {
  if (points_.size() < 2) throw std::invalid_argument("transfer function: needs at least 2 points");
  for (std::size_t i = 0; i < points_.size(); ++i) {
    const TfPoint& p = points_[i];
    auto in01 = [](float v) { return v >= 0.0f && v <= 1.0f; };
    if (!in01(p.value) || !in01(p.r) || !in01(p.g) || !in01(p.b) || !in01(p.alpha))
      throw std::invalid_argument(fmt::format(
          "transfer function point {}: value, r, g, b and alpha must all be in [0, 1]", i));
    if (i > 0 && !(p.value > points_[i - 1].value))
      throw std::invalid_argument(
          fmt::format("transfer function point {}: values must increase strictly", i));
  }
}

TfPoint TransferFunction::at(float value) const {
  if (value <= points_.front().value) return points_.front();
  if (value >= points_.back().value) return points_.back();
  const auto hi = std::upper_bound(points_.begin(), points_.end(), value,
                                   [](float v, const TfPoint& p) { return v < p.value; });
  const TfPoint& b = *hi;
  const TfPoint& a = *(hi - 1);
  const float t = (value - a.value) / (b.value - a.value);
  auto mix = [t](float x, float y) { return x + t * (y - x); };
  return {value, mix(a.r, b.r), mix(a.g, b.g), mix(a.b, b.b), mix(a.alpha, b.alpha)};
}

TransferFunction default_transfer_function(const std::string& phantom) {
  // Normalised CT values (value / 4095): air < 0.19, fat ~0.226, soft tissue 0.254-0.266,
  // contrast ~0.29-0.3, bone > 0.4.
  if (phantom == "belly" || phantom == "skull")
    return TransferFunction({{0.0f, 0, 0, 0, 0},
                             {0.19f, 0, 0, 0, 0},
                             {0.2256f, 0.9f, 0.75f, 0.45f, 0.004f},
                             {0.245f, 0.85f, 0.5f, 0.35f, 0.006f},
                             {0.26f, 0.8f, 0.3f, 0.25f, 0.012f},
                             {0.295f, 0.9f, 0.2f, 0.2f, 0.05f},
                             {0.36f, 0.95f, 0.9f, 0.85f, 0.1f},
                             {0.42f, 1.0f, 1.0f, 0.95f, 0.3f},
                             {1.0f, 1.0f, 1.0f, 1.0f, 0.4f}});
  // synthetic scenes and the cube: anything above air is a faint, value-coloured medium
  return TransferFunction({{0.0f, 0, 0, 0, 0},
                           {0.19f, 0, 0, 0, 0},
                           {0.2f, 0.2f, 0.5f, 0.9f, 0.02f},
                           {0.5f, 0.9f, 0.8f, 0.3f, 0.04f},
                           {1.0f, 1.0f, 0.3f, 0.2f, 0.06f}});
}

ClassificationTable::ClassificationTable(const TransferFunction& tf, float step)
    : table_(kSize), visible_prefix_(kSize + 1, 0) {
  if (!(step > 0.0f)) throw std::invalid_argument("sampling step must be > 0");
  for (int i = 0; i < kSize; ++i) {
    const TfPoint p = tf.at(static_cast<float>(i) / (kSize - 1));
    const float a = p.alpha >= 1.0f ? 1.0f : 1.0f - std::pow(1.0f - p.alpha, step);
    table_[static_cast<std::size_t>(i)] = {p.r * a, p.g * a, p.b * a, a};
    visible_prefix_[static_cast<std::size_t>(i) + 1] =
        visible_prefix_[static_cast<std::size_t>(i)] + (a > 0.0f ? 1 : 0);
  }
}

} // namespace sortlast
