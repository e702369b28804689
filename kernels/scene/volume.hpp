#pragma once
// A scalar volume on a regular grid. Voxel (i, j, k) has its centre at x = i + 0.5 etc. in
// voxel units, so the volume spans [0, nx) x [0, ny) x [0, nz) in voxel units; `spacing` gives
// the physical size of a voxel along each axis (millimetres for CT; 1 for phantoms), and every
// geometric consumer (camera fit, ray sample positions, sampling step) works in physical units
// p = voxel position * spacing. Boxes (Box3) stay in voxel indices.
//
// Value convention, shared by phantoms and real CT. Voxels are stored compactly as uint16 `s`.
// Two read-outs of a stored value exist:
// - value = slope * s + intercept (`to_value()`): Hounsfield units for CT. Phantoms store
//   HU + 1024, the usual CT storage convention (air 0, water 1024; see phantoms.hpp), so their
//   map is slope 1, intercept -1024. int16 files (signed HU) are stored as raw + 32768 with
//   intercept -32768: lossless. uint8 and uint16 files are stored as read, slope 1, intercept
//   0 ("value as in the file"); a scene's rescale composes with this map for data that is not
//   already in HU (e.g. 8-bit windowed CT). float32 files are quantised to 16 bits over their
//   own range [min, max]: s = round((f - min) / (max - min) * 65535), slope (max - min) / 65535,
//   intercept min (so the value is the float to within half a quantum).
// - normalised = s / value_max (`value_max()`), in [0, 1]: what transfer functions with
//   normalised points (the original convention) classify. value_max is 4095 for the 12-bit
//   phantoms, 255 or 65535 for unsigned files (or given), 65535 for int16 and float32.
#include <array>
#include <cstdint>
#include <string>
#include <vector>

namespace sortlast {

struct Box3 {
  std::array<int, 3> lo{0, 0, 0}, hi{0, 0, 0}; // [lo, hi) per axis, in voxel units
  bool empty() const { return hi[0] <= lo[0] || hi[1] <= lo[1] || hi[2] <= lo[2]; }
  long long voxels() const {
    return empty() ? 0 : 1LL * (hi[0] - lo[0]) * (hi[1] - lo[1]) * (hi[2] - lo[2]);
  }
};
inline bool operator==(const Box3& a, const Box3& b) {
  return a.lo == b.lo && a.hi == b.hi;
}

using Spacing = std::array<float, 3>;

// Affine map from stored values to the volume's value unit (HU for CT).
struct ValueMap {
  double slope = 1.0, intercept = 0.0;
  double operator()(double stored) const { return slope * stored + intercept; }
  // This map followed by `outer` (a scene's rescale of the file's values).
  ValueMap then(const ValueMap& outer) const {
    return {outer.slope * slope, outer.slope * intercept + outer.intercept};
  }
};
inline bool operator==(const ValueMap& a, const ValueMap& b) {
  return a.slope == b.slope && a.intercept == b.intercept;
}

// Phantoms and any data stored as HU + 1024.
constexpr ValueMap kCtStorageToHu{1.0, -1024.0};

class Volume {
public:
  Volume() = default;
  // Throws std::invalid_argument if a dimension is < 1 or the voxel count exceeds 2^31.
  Volume(int nx, int ny, int nz, float value_max, ValueMap to_value = {});

  int nx() const { return dims_[0]; }
  int ny() const { return dims_[1]; }
  int nz() const { return dims_[2]; }
  const std::array<int, 3>& dims() const { return dims_; }
  Box3 bounds() const { return {{0, 0, 0}, dims_}; }
  float value_max() const { return value_max_; }
  const ValueMap& to_value() const { return to_value_; }
  const Spacing& spacing() const { return spacing_; }
  std::size_t size() const { return data_.size(); }

  // Throws std::invalid_argument unless every component is finite and > 0.
  void set_spacing(const Spacing& spacing);
  // Throws std::invalid_argument for a zero or non-finite slope or intercept.
  void set_to_value(const ValueMap& map);

  std::uint16_t& at(int i, int j, int k) { return data_[index(i, j, k)]; }
  std::uint16_t at(int i, int j, int k) const { return data_[index(i, j, k)]; }
  std::vector<std::uint16_t>& data() { return data_; }
  const std::vector<std::uint16_t>& data() const { return data_; }
  std::size_t index(int i, int j, int k) const {
    return (static_cast<std::size_t>(k) * static_cast<std::size_t>(dims_[1]) +
            static_cast<std::size_t>(j)) *
               static_cast<std::size_t>(dims_[0]) +
           static_cast<std::size_t>(i);
  }

  // Trilinear interpolation at a continuous position (voxel units, centres at i + 0.5),
  // clamped at the borders; returns the stored (unnormalised) value.
  float sample(float x, float y, float z) const;

private:
  std::array<int, 3> dims_{0, 0, 0};
  float value_max_ = 1.0f;
  ValueMap to_value_;
  Spacing spacing_{1.0f, 1.0f, 1.0f};
  std::vector<std::uint16_t> data_;
};

} // namespace sortlast
