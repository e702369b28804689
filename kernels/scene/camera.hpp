#pragma once
// Orthographic camera orbiting a volume. View v of a sweep of V views looks along azimuth
// 2 pi v / V around the volume's z axis, tilted down by the elevation; screen up is +z at zero
// elevation. The camera lives in physical space (voxel position * spacing, see volume.hpp):
// the scale (physical units per pixel; voxel units for unit spacing) is either given or fitted
// so that the whole volume stays on screen at every view of the sweep, hence constant over the
// sweep.
// (Perspective is not offered: with a perspective eye the front/back order of deeper k-d
// splits depends on where each split plane lies, not on the level alone.)
#include "scene/volume.hpp"

#include <array>

namespace sortlast {

using Vec3 = std::array<float, 3>;

struct Camera {
  int width = 0, height = 0;
  float pixel_size = 1.0f; // physical units per pixel
  Vec3 center{0, 0, 0};    // volume centre (physical units), on the screen's centre
  Vec3 direction{1, 0, 0}; // the way rays travel (unit)
  Vec3 right{0, 1, 0}, up{0, 0, 1};

  // Origin of the ray through pixel (px, py), on the plane through `center` normal to it.
  Vec3 ray_origin(int px, int py) const;
  // Continuous pixel coordinates of a point (x to the right, y downwards).
  void project(const Vec3& p, float& px, float& py) const;
};

// Orbit (the default): view v looks from azimuth 360 v / V + azimuth_offset_deg at a fixed
// elevation. Elevation: the azimuth stays at azimuth_offset_deg and the elevation runs from
// elevation_deg (view 0) to elevation_to_deg (view V - 1). Either way the camera may be rolled
// by tilt_deg about its viewing direction, which turns the picture on screen (axis-aligned
// bounding rectangles then fit it differently) without changing the depth order.
enum class ViewPath { Orbit, Elevation };
struct ViewSweep {
  int views = 1;
  float elevation_deg = 0.0f;
  float azimuth_offset_deg = 0.0f;
  ViewPath path = ViewPath::Orbit;
  float elevation_to_deg = 0.0f; // elevation path only
  float tilt_deg = 0.0f;
};

// pixel_size <= 0 means "fit the volume". `volume` is in voxel units, `spacing` the voxel size.
Camera orbit_camera(const Box3& volume, const ViewSweep& sweep, int view, int width, int height,
                    float pixel_size, const Spacing& spacing = {1.0f, 1.0f, 1.0f});

} // namespace sortlast
