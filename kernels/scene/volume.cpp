#include "scene/volume.hpp"

#include <algorithm>
#include <cmath>
#include <fmt/format.h>
#include <stdexcept>

namespace sortlast {

Volume::Volume(int nx, int ny, int nz, float value_max, ValueMap to_value)
    : dims_{nx, ny, nz}, value_max_(value_max) {
  if (nx < 1 || ny < 1 || nz < 1)
    throw std::invalid_argument(
        fmt::format("volume dimensions {} x {} x {}: each must be >= 1", nx, ny, nz));
  if (1LL * nx * ny * nz > (1LL << 31))
    throw std::invalid_argument(
        fmt::format("volume {} x {} x {} has more than 2^31 voxels", nx, ny, nz));
  if (!(value_max > 0.0f))
    throw std::invalid_argument(fmt::format("volume value_max {} must be > 0", value_max));
  set_to_value(to_value);
  data_.assign(static_cast<std::size_t>(nx) * ny * nz, 0);
}

void Volume::set_spacing(const Spacing& spacing) {
  for (float s : spacing)
    if (!(std::isfinite(s) && s > 0.0f))
      throw std::invalid_argument(fmt::format("voxel spacing {} x {} x {}: each must be > 0",
                                              spacing[0], spacing[1], spacing[2]));
  spacing_ = spacing;
}

void Volume::set_to_value(const ValueMap& map) {
  if (!(std::isfinite(map.slope) && map.slope != 0.0 && std::isfinite(map.intercept)))
    throw std::invalid_argument(fmt::format(
        "value map slope {}, intercept {}: expected a finite non-zero slope and a finite "
        "intercept",
        map.slope, map.intercept));
  to_value_ = map;
}

float Volume::sample(float x, float y, float z) const {
  // voxel centres sit at i + 0.5: shift, clamp, split into cell and fraction
  auto cell = [](float p, int n, int& i0, int& i1, float& f) {
    p = std::clamp(p - 0.5f, 0.0f, static_cast<float>(n - 1));
    i0 = std::min(static_cast<int>(p), n - 1);
    i1 = std::min(i0 + 1, n - 1);
    f = p - static_cast<float>(i0);
  };
  int x0, x1, y0, y1, z0, z1;
  float fx, fy, fz;
  cell(x, dims_[0], x0, x1, fx);
  cell(y, dims_[1], y0, y1, fy);
  cell(z, dims_[2], z0, z1, fz);
  auto v = [&](int i, int j, int k) { return static_cast<float>(data_[index(i, j, k)]); };
  const float c00 = v(x0, y0, z0) + fx * (v(x1, y0, z0) - v(x0, y0, z0));
  const float c10 = v(x0, y1, z0) + fx * (v(x1, y1, z0) - v(x0, y1, z0));
  const float c01 = v(x0, y0, z1) + fx * (v(x1, y0, z1) - v(x0, y0, z1));
  const float c11 = v(x0, y1, z1) + fx * (v(x1, y1, z1) - v(x0, y1, z1));
  const float c0 = c00 + fy * (c10 - c00);
  const float c1 = c01 + fy * (c11 - c01);
  return c0 + fz * (c1 - c0);
}

} // namespace sortlast
