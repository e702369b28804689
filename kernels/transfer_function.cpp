#include "transfer_function.hpp"

#include <algorithm>
#include <cmath>
#include <fmt/format.h>
#include <stdexcept>

namespace sortlast {

TransferFunction::TransferFunction(std::vector<TfPoint> points, TfUnits units)
    : points_(std::move(points)), units_(units) {
  if (points_.size() < 2) throw std::invalid_argument("transfer function: needs at least 2 points");
  for (std::size_t i = 0; i < points_.size(); ++i) {
    const TfPoint& p = points_[i];
    auto in01 = [](float v) { return v >= 0.0f && v <= 1.0f; };
    if (units_ == TfUnits::Normalised && !in01(p.value))
      throw std::invalid_argument(
          fmt::format("transfer function point {}: a normalised value must be in [0, 1]", i));
    if (!std::isfinite(p.value))
      throw std::invalid_argument(fmt::format("transfer function point {}: value not finite", i));
    if (!in01(p.r) || !in01(p.g) || !in01(p.b) || !in01(p.alpha))
      throw std::invalid_argument(
          fmt::format("transfer function point {}: r, g, b and alpha must all be in [0, 1]", i));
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

namespace {
int table_size(float value_max) {
  if (!(value_max > 0.0f && std::isfinite(value_max)))
    throw std::invalid_argument(fmt::format("classification: value_max {} must be > 0", value_max));
  // stored values are uint16: more than 65536 entries could never be told apart
  return static_cast<int>(
      std::clamp(std::ceil(double(value_max)) + 1.0, double(ClassificationTable::kSize), 65536.0));
}
} // namespace

ClassificationTable::ClassificationTable(const TransferFunction& tf, float step, float value_max,
                                         const ValueMap& to_value)
    : size_(table_size(value_max)), table_(static_cast<std::size_t>(size_)),
      visible_prefix_(static_cast<std::size_t>(size_) + 1, 0) {
  if (!(step > 0.0f)) throw std::invalid_argument("sampling step must be > 0");
  for (int i = 0; i < size_; ++i) {
    const float normalised = static_cast<float>(i) / (size_ - 1);
    const TfPoint p =
        tf.units() == TfUnits::Normalised
            ? tf.at(normalised)
            : tf.at(static_cast<float>(to_value(double(i) * double(value_max) / (size_ - 1))));
    const float a = p.alpha >= 1.0f ? 1.0f : 1.0f - std::pow(1.0f - p.alpha, step);
    table_[static_cast<std::size_t>(i)] = {p.r * a, p.g * a, p.b * a, a};
    visible_prefix_[static_cast<std::size_t>(i) + 1] =
        visible_prefix_[static_cast<std::size_t>(i)] + (a > 0.0f ? 1 : 0);
  }
}

} // namespace sortlast
