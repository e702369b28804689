#include "scene/transfer_function.hpp"

#include "compositing/near_names.hpp"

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
  if (phantom == "belly-v3" || phantom == "skull-v3")
    return transfer_function_preset("ct-vessels-bone");
  if (phantom == "belly" || phantom == "skull" || phantom == "belly-v2" || phantom == "skull-v2")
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

// Clinical presets in HU. Their shapes come from 3D Slicer's volume-rendering presets
// (Modules/Loadable/VolumeRendering/Resources/presets.xml in Slicer/Slicer: "scalarOpacity" and
// "colorTransfer", opacity per scalar-opacity unit distance), adapted to this renderer, which
// does emission-absorption without shading or gradient opacity: a ramp that Slicer starts in
// the soft-tissue range would fill the whole body here, so the bone-only ramp starts above the
// contrast-blood range and the soft-tissue opacities are scaled down to stay translucent.
//
// ct-bone, after Slicer "CT-Bone" (opacity -3024: 0, -16.4: 0, 641.4: 0.716, 3071: 0.706;
// colours -16.4: (0.73, 0.25, 0.30), 641.4: (0.91, 0.82, 0.55), 3071: white). Here the same
// linear ramp to a ~0.7 plateau and the same colours, moved to start at 350 HU, above contrast
// blood (~150-350 HU) and trabecular marrow:
//   HU     -1024  350   700   1500  3071
//   alpha   0     0     0.6   0.7   0.7
// ct-vessels-bone, after Slicer "CT-AAA" (the abdominal aortic aneurysm angio preset: opacity
// -3024: 0, 143.6: 0, 166.2: 0.686, 214.4: 0.696, 419.7: 0.833, 3071: 0.804); the same HU
// breakpoints and opacities, recoloured so vessels read red and bone ivory (Slicer's CT-AAA
// relies on shading and goes from brown to white):
//   HU     -1024  143.6  166.2  214.4  419.7  3071
//   alpha   0     0      0.686  0.696  0.833  0.804
// ct-soft-tissue: translucent skin and soft tissue over denser vessels and bone, the style of
// Slicer's "CT-Muscle" (opacity -3024: 0, -155.4: 0, 217.6: 0.676, 419.7: 0.833, 3071: 0.804;
// colours -155.4: (0.55, 0.25, 0.15), 217.6: (0.88, 0.60, 0.29), 419.7: (1, 0.94, 0.95)) and
// of OsiriX/Horos "soft tissue" CLUTs, with the opacities below 150 HU divided by ~100 so that a
// 30 cm path through skin, muscle and organs stays translucent (0.004 per mm: 70 %), fat nearly
// clear, contrast vessels and bone as in CT-Muscle:
//   HU     -1024  -160  -60     40     150   220   420   3071
//   alpha   0     0     0.0005  0.004  0.01  0.2   0.5   0.6
// ct-abdomen: the clinical abdominal look, soft tissue and organs with fat and gas transparent.
// Breakpoints from the published tissue ranges, not from any fit: gas at -1000 HU; adipose
// tissue -190 to -30 HU (the threshold of CT body-composition studies, e.g. Yoshizumi et al.,
// Radiology 211 (1999) 283); soft tissue and organs +20 to +80 HU (muscle ~40, liver ~55), the
// centre of the abdominal soft-tissue window W400/L40 (Radiopaedia, "Windowing (CT)");
// contrast-enhanced vessels 150-300 HU; bone above 300 HU. Alpha is zero up to -30 HU (fat and
// gas clear), the soft-tissue opacities are ct-soft-tissue's, vessels and bone as ct-soft-tissue:
//   HU     -1024  -30   20      60     150   300   700   3071
//   alpha   0     0     0.003   0.006  0.02  0.3   0.55  0.6
const std::vector<std::string>& transfer_function_preset_names() {
  static const std::vector<std::string> names{"ct-bone", "ct-vessels-bone", "ct-soft-tissue",
                                              "ct-abdomen"};
  return names;
}

TransferFunction transfer_function_preset(const std::string& name) {
  if (name == "ct-bone")
    return TransferFunction({{-1024.0f, 0, 0, 0, 0},
                             {350.0f, 0.73f, 0.25f, 0.30f, 0},
                             {700.0f, 0.91f, 0.82f, 0.55f, 0.6f},
                             {1500.0f, 1.0f, 0.97f, 0.9f, 0.7f},
                             {3071.0f, 1.0f, 1.0f, 1.0f, 0.7f}},
                            TfUnits::Value);
  if (name == "ct-vessels-bone")
    return TransferFunction({{-1024.0f, 0, 0, 0, 0},
                             {143.6f, 0.62f, 0.12f, 0.08f, 0},
                             {166.2f, 0.8f, 0.16f, 0.12f, 0.686f},
                             {214.4f, 0.9f, 0.25f, 0.2f, 0.696f},
                             {419.7f, 1.0f, 0.94f, 0.85f, 0.833f},
                             {3071.0f, 1.0f, 1.0f, 0.95f, 0.804f}},
                            TfUnits::Value);
  if (name == "ct-soft-tissue")
    return TransferFunction({{-1024.0f, 0, 0, 0, 0},
                             {-160.0f, 0.55f, 0.25f, 0.15f, 0},
                             {-60.0f, 0.75f, 0.45f, 0.25f, 0.0005f},
                             {40.0f, 0.88f, 0.60f, 0.45f, 0.004f},
                             {150.0f, 0.88f, 0.45f, 0.35f, 0.01f},
                             {220.0f, 0.9f, 0.2f, 0.15f, 0.2f},
                             {420.0f, 1.0f, 0.94f, 0.95f, 0.5f},
                             {3071.0f, 1.0f, 1.0f, 1.0f, 0.6f}},
                            TfUnits::Value);
  if (name == "ct-abdomen")
    return TransferFunction({{-1024.0f, 0, 0, 0, 0},
                             {-30.0f, 0.75f, 0.45f, 0.35f, 0},
                             {20.0f, 0.85f, 0.55f, 0.45f, 0.003f},
                             {60.0f, 0.88f, 0.50f, 0.40f, 0.006f},
                             {150.0f, 0.9f, 0.3f, 0.25f, 0.02f},
                             {300.0f, 0.95f, 0.2f, 0.15f, 0.3f},
                             {700.0f, 1.0f, 0.94f, 0.85f, 0.55f},
                             {3071.0f, 1.0f, 1.0f, 1.0f, 0.6f}},
                            TfUnits::Value);
  std::string valid;
  for (const std::string& n : transfer_function_preset_names())
    valid += (valid.empty() ? "" : ", ") + n;
  const std::string nearest = nearest_name(name, transfer_function_preset_names());
  throw std::invalid_argument(
      fmt::format("unknown transfer function preset '{}': {}expected one of {}", name,
                  nearest.empty() ? "" : fmt::format("did you mean {}? ", nearest), valid));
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
