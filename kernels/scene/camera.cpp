#include "scene/camera.hpp"

#include <algorithm>
#include <cmath>
#include <fmt/format.h>
#include <stdexcept>

namespace sortlast {

namespace {
float dot(const Vec3& a, const Vec3& b) {
  return a[0] * b[0] + a[1] * b[1] + a[2] * b[2];
}

Camera oriented(const Box3& volume, const ViewSweep& sweep, int view, int width, int height,
                const Spacing& spacing) {
  Camera c;
  c.width = width;
  c.height = height;
  for (std::size_t a = 0; a < 3; ++a)
    c.center[a] = 0.5f * float(volume.lo[a] + volume.hi[a]) * spacing[a];
  const double pi = 3.14159265358979323846, deg = pi / 180.0;
  const bool orbit = sweep.path == ViewPath::Orbit;
  const double theta =
      (orbit ? 2.0 * pi * view / sweep.views : 0.0) + sweep.azimuth_offset_deg * deg;
  const double elevation =
      orbit || sweep.views == 1
          ? sweep.elevation_deg
          : sweep.elevation_deg + (sweep.elevation_to_deg - sweep.elevation_deg) * double(view) /
                                      double(sweep.views - 1);
  const double phi = elevation * deg;
  c.direction = {float(std::cos(phi) * std::cos(theta)), float(std::cos(phi) * std::sin(theta)),
                 float(-std::sin(phi))};
  c.right = {float(-std::sin(theta)), float(std::cos(theta)), 0.0f};
  // up = direction x right: +z at zero elevation
  const Vec3& d = c.direction;
  const Vec3& r = c.right;
  c.up = {d[1] * r[2] - d[2] * r[1], d[2] * r[0] - d[0] * r[2], d[0] * r[1] - d[1] * r[0]};
  if (sweep.tilt_deg != 0.0f) { // roll right and up about the viewing direction
    const float ct = float(std::cos(sweep.tilt_deg * deg)),
                st = float(std::sin(sweep.tilt_deg * deg));
    const Vec3 r0 = c.right, u0 = c.up;
    for (std::size_t a = 0; a < 3; ++a) {
      c.right[a] = ct * r0[a] + st * u0[a];
      c.up[a] = -st * r0[a] + ct * u0[a];
    }
  }
  return c;
}
} // namespace

Vec3 Camera::ray_origin(int px, int py) const {
  const float dx = (float(px) + 0.5f - 0.5f * float(width)) * pixel_size;
  const float dy = (0.5f * float(height) - (float(py) + 0.5f)) * pixel_size;
  return {center[0] + dx * right[0] + dy * up[0], center[1] + dx * right[1] + dy * up[1],
          center[2] + dx * right[2] + dy * up[2]};
}

void Camera::project(const Vec3& p, float& px, float& py) const {
  const Vec3 q{p[0] - center[0], p[1] - center[1], p[2] - center[2]};
  px = dot(q, right) / pixel_size + 0.5f * float(width);
  py = 0.5f * float(height) - dot(q, up) / pixel_size;
}

Camera orbit_camera(const Box3& volume, const ViewSweep& sweep, int view, int width, int height,
                    float pixel_size, const Spacing& spacing) {
  if (sweep.views < 1) throw std::invalid_argument("view sweep: views must be >= 1");
  if (view < 0 || view >= sweep.views)
    throw std::invalid_argument(
        fmt::format("view {} outside the sweep's [0, {})", view, sweep.views));
  if (width < 1 || height < 1) throw std::invalid_argument("camera: empty screen");
  for (float s : spacing)
    if (!(s > 0.0f)) throw std::invalid_argument("camera: voxel spacing must be > 0");
  Camera c = oriented(volume, sweep, view, width, height, spacing);
  if (pixel_size > 0.0f) {
    c.pixel_size = pixel_size;
    return c;
  }
  // Fit: the largest half-extent of the projected corners over the whole sweep, 2 % margin.
  float need = 0.0f;
  for (int v = 0; v < sweep.views; ++v) {
    const Camera o = oriented(volume, sweep, v, width, height, spacing);
    for (int corner = 0; corner < 8; ++corner) {
      Vec3 q;
      for (std::size_t a = 0; a < 3; ++a)
        q[a] = float((corner >> a) & 1 ? volume.hi[a] : volume.lo[a]) * spacing[a] - o.center[a];
      need = std::max({need, std::fabs(dot(q, o.right)) / (0.5f * float(width)),
                       std::fabs(dot(q, o.up)) / (0.5f * float(height))});
    }
  }
  c.pixel_size = need * 1.02f;
  return c;
}

} // namespace sortlast
