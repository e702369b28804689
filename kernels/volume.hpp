#pragma once
// A scalar volume on a regular grid, voxel (i, j, k) at x = i + 0.5 etc., so the volume spans
// [0, nx) x [0, ny) x [0, nz) in voxel units. Values are stored as uint16 and read normalised
// to [0, 1] by `value_max` (4095 for the 12-bit CT-like phantoms, 255 or 65535 for raw data).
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

class Volume {
public:
  Volume() = default;
  // Throws std::invalid_argument if a dimension is < 1 or the voxel count exceeds 2^31.
  Volume(int nx, int ny, int nz, float value_max);

  int nx() const { return dims_[0]; }
  int ny() const { return dims_[1]; }
  int nz() const { return dims_[2]; }
  const std::array<int, 3>& dims() const { return dims_; }
  Box3 bounds() const { return {{0, 0, 0}, dims_}; }
  float value_max() const { return value_max_; }
  std::size_t size() const { return data_.size(); }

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
  // clamped at the borders; returns the raw (unnormalised) value.
  float sample(float x, float y, float z) const;

private:
  std::array<int, 3> dims_{0, 0, 0};
  float value_max_ = 1.0f;
  std::vector<std::uint16_t> data_;
};

} // namespace sortlast
