#pragma once
// Segmented ray casting: each processor casts rays only through the screen footprint of its own
// sub-volume and samples only inside it, at the global sample positions t = k * step along each
// ray (k integer, t measured from the plane through the volume centre). Every global sample
// lies in exactly one sub-volume (boxes are half-open), so compositing the n segments in
// visibility order reproduces the whole-volume render up to rounding and early termination.
//
// Work left out, because the scene does not need it: bricks whose value range is invisible
// under the transfer function are skipped (exactly: their samples would add nothing), each
// sub-volume is shrunk to its visible bricks before rays are set up, rays that miss it are
// never cast, and a segment stops once its opacity reaches 1 - 2^-20 (early termination; the
// neglected light is below 2^-20 per segment).
#include "compositing/sparse_image.hpp"
#include "scene/camera.hpp"
#include "scene/decomposition.hpp"
#include "scene/transfer_function.hpp"
#include "scene/volume.hpp"

#include <cstdint>
#include <vector>

namespace sortlast {

struct RenderSettings {
  float step = 1.0f; // sample spacing along a ray, physical units (voxels for unit spacing)
  int brick = 16;    // empty-space skipping granularity, voxels
  // Segment opacity at which a ray stops. 1 stops only at exactly full opacity (exact); above 1
  // never (no early termination: bench/render_bench measures what termination saves).
  float termination = 1.0f - 1.0f / 1048576.0f;
  int threads = 0;        // 0: all cores
  bool skip_empty = true; // empty-space skipping (off only to test that it is exact)
};

struct RenderStats {
  std::uint64_t rays = 0;       // rays that entered a visible part of a sub-volume
  std::uint64_t samples = 0;    // classified samples
  std::uint64_t terminated = 0; // segments stopped early
};

class SegmentedRayCaster {
public:
  SegmentedRayCaster(const Volume& volume, const TransferFunction& tf,
                     const RenderSettings& settings);

  // One subimage per sub-volume of `decomposition`, rank order.
  std::vector<SparseSubimage> render(const Camera& camera, const KdDecomposition& decomposition,
                                     RenderStats* stats = nullptr) const;
  // The whole volume as one segment (the reference the composite is checked against).
  SparseSubimage render_whole(const Camera& camera, RenderStats* stats = nullptr) const;

  // `box` shrunk to the bricks that can be visible (empty if none).
  Box3 visible_part(const Box3& box) const;

private:
  bool brick_visible(int bx, int by, int bz) const {
    return visible_[(static_cast<std::size_t>(bz) * bricks_[1] + static_cast<std::size_t>(by)) *
                        bricks_[0] +
                    static_cast<std::size_t>(bx)] != 0;
  }
  void cast_row(const Camera& camera, const Box3& box, int y, int x0, int x1, Pixel* out,
                RenderStats& stats) const;

  const Volume& volume_;
  RenderSettings settings_;
  ClassificationTable table_;
  std::array<int, 3> bricks_{0, 0, 0};
  std::vector<std::uint8_t> visible_;
};

} // namespace sortlast
