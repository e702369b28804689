#include "scene/raycast.hpp"

#include "scene/parallel.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>

namespace sortlast {

SegmentedRayCaster::SegmentedRayCaster(const Volume& volume, const TransferFunction& tf,
                                       const RenderSettings& settings)
    : volume_(volume), settings_(settings),
      table_(tf, settings.step, volume.value_max(), volume.to_value()) {
  if (settings_.brick < 1) throw std::invalid_argument("render: brick size must be >= 1");
  if (!(settings_.termination > 0.0f)) // (above 1: never reached, no early termination)
    throw std::invalid_argument("render: termination opacity must be > 0");
  const int B = settings_.brick;
  for (std::size_t a = 0; a < 3; ++a)
    bricks_[a] = (volume.dims()[a] + B - 1) / B;
  visible_.assign(static_cast<std::size_t>(bricks_[0]) * bricks_[1] * bricks_[2], 0);
  const float inv_max = 1.0f / volume.value_max();
  parallel_for(
      bricks_[2], settings_.threads > 0 ? settings_.threads : default_threads(), [&](int bz) {
        for (int by = 0; by < bricks_[1]; ++by)
          for (int bx = 0; bx < bricks_[0]; ++bx) {
            // A sample inside the brick interpolates voxels up to one beyond it on each side.
            std::uint16_t lo = 0xFFFF, hi = 0;
            const int b[3] = {bx, by, bz};
            int from[3], to[3];
            for (int a = 0; a < 3; ++a) {
              from[a] = std::max(0, b[a] * B - 1);
              to[a] = std::min(volume.dims()[static_cast<std::size_t>(a)], (b[a] + 1) * B + 1);
            }
            for (int k = from[2]; k < to[2]; ++k)
              for (int j = from[1]; j < to[1]; ++j) {
                const std::uint16_t* row = &volume.data()[volume.index(0, j, k)];
                for (int i = from[0]; i < to[0]; ++i) {
                  lo = std::min(lo, row[i]);
                  hi = std::max(hi, row[i]);
                }
              }
            const bool vis =
                !settings_.skip_empty ||
                table_.any_visible(table_.index_of(lo * inv_max), table_.index_of(hi * inv_max));
            visible_[(static_cast<std::size_t>(bz) * bricks_[1] + by) * bricks_[0] + bx] =
                vis ? 1 : 0;
          }
      });
}

Box3 SegmentedRayCaster::visible_part(const Box3& box) const {
  if (box.empty()) return Box3{};
  const int B = settings_.brick;
  Box3 out{{1 << 30, 1 << 30, 1 << 30}, {-(1 << 30), -(1 << 30), -(1 << 30)}};
  bool any = false;
  for (int bz = box.lo[2] / B; bz * B < box.hi[2]; ++bz)
    for (int by = box.lo[1] / B; by * B < box.hi[1]; ++by)
      for (int bx = box.lo[0] / B; bx * B < box.hi[0]; ++bx) {
        if (!brick_visible(bx, by, bz)) continue;
        any = true;
        const int b[3] = {bx, by, bz};
        for (std::size_t a = 0; a < 3; ++a) {
          out.lo[a] = std::min(out.lo[a], std::max(box.lo[a], b[a] * B));
          out.hi[a] = std::max(out.hi[a], std::min(box.hi[a], (b[a] + 1) * B));
        }
      }
  return any ? out : Box3{};
}

void SegmentedRayCaster::cast_row(const Camera& camera, const Box3& box, int y, int x0, int x1,
                                  Pixel* out, RenderStats& stats) const {
  // Rays live in physical space (p = voxel position * spacing); each is mapped to voxel space
  // (origin / spacing, direction / spacing) keeping its parameter t, so samples stay at
  // t = k * step in physical units while boxes, bricks and interpolation stay in voxels. With
  // unit spacing both divisions are exact and the ray is the one in voxel space.
  const Vec3& s = volume_.spacing();
  const Vec3 d{camera.direction[0] / s[0], camera.direction[1] / s[1], camera.direction[2] / s[2]};
  const float step = settings_.step;
  const int B = settings_.brick;
  const float inv_max = 1.0f / volume_.value_max();
  float lo[3], hi[3];
  for (std::size_t a = 0; a < 3; ++a) {
    lo[a] = float(box.lo[a]);
    hi[a] = float(box.hi[a]);
  }
  for (int x = x0; x < x1; ++x) {
    const Vec3 po = camera.ray_origin(x, y);
    const Vec3 o{po[0] / s[0], po[1] / s[1], po[2] / s[2]};
    // slab test: the parameter range where the ray is inside the box
    double t0 = -1e30, t1 = 1e30;
    bool miss = false;
    for (std::size_t a = 0; a < 3 && !miss; ++a) {
      if (d[a] == 0.0f) {
        miss = o[a] < lo[a] || o[a] >= hi[a];
      } else {
        double ta = (lo[a] - o[a]) / double(d[a]), tb = (hi[a] - o[a]) / double(d[a]);
        if (ta > tb) std::swap(ta, tb);
        t0 = std::max(t0, ta);
        t1 = std::min(t1, tb);
      }
    }
    if (miss || t0 > t1) continue;
    ++stats.rays;
    // one sample of slack each side; the half-open position test below decides ownership
    const auto k_first = static_cast<long long>(std::ceil(t0 / step)) - 1;
    const auto k_last = static_cast<long long>(std::floor(t1 / step)) + 1;
    Pixel acc{};
    for (long long k = k_first; k <= k_last; ++k) {
      const float t = float(k) * step;
      const float p[3] = {o[0] + t * d[0], o[1] + t * d[1], o[2] + t * d[2]};
      if (p[0] < lo[0] || p[0] >= hi[0] || p[1] < lo[1] || p[1] >= hi[1] || p[2] < lo[2] ||
          p[2] >= hi[2])
        continue;
      const int bx = int(p[0]) / B, by = int(p[1]) / B, bz = int(p[2]) / B;
      if (!brick_visible(bx, by, bz)) {
        // jump to the last sample still inside this brick: all its samples add nothing
        double exit = 1e30;
        const int b[3] = {bx, by, bz};
        for (std::size_t a = 0; a < 3; ++a)
          if (d[a] != 0.0f) {
            const double face = d[a] > 0 ? double((b[a] + 1) * B) : double(b[a] * B);
            exit = std::min(exit, (face - o[a]) / double(d[a]));
          }
        k = std::max(k, static_cast<long long>(std::floor(exit / step)) - 1);
        continue;
      }
      ++stats.samples;
      const Pixel& s = table_.lookup(volume_.sample(p[0], p[1], p[2]) * inv_max);
      if (s.a == 0.0f) continue;
      const float tr = 1.0f - acc.a;
      acc.r += tr * s.r;
      acc.g += tr * s.g;
      acc.b += tr * s.b;
      acc.a += tr * s.a;
      if (acc.a >= settings_.termination) {
        ++stats.terminated;
        break;
      }
    }
    out[x - x0] = acc;
  }
}

std::vector<SparseSubimage> SegmentedRayCaster::render(const Camera& camera,
                                                       const KdDecomposition& decomposition,
                                                       RenderStats* stats) const {
  const int n = decomposition.processors();
  struct Job {
    Box3 box;
    Rect rect;
    std::vector<Pixel> pixels;
  };
  std::vector<Job> jobs(static_cast<std::size_t>(n));
  struct Task {
    int job, y0, y1;
  };
  std::vector<Task> tasks;
  constexpr int kBand = 8;
  for (int r = 0; r < n; ++r) {
    Job& j = jobs[static_cast<std::size_t>(r)];
    j.box = visible_part(decomposition.leaf(r));
    if (j.box.empty()) continue;
    float px0 = 1e30f, py0 = 1e30f, px1 = -1e30f, py1 = -1e30f;
    const Vec3& s = volume_.spacing();
    for (int c = 0; c < 8; ++c) { // the box's corners, in physical units
      const Vec3 q{float((c & 1) ? j.box.hi[0] : j.box.lo[0]) * s[0],
                   float((c & 2) ? j.box.hi[1] : j.box.lo[1]) * s[1],
                   float((c & 4) ? j.box.hi[2] : j.box.lo[2]) * s[2]};
      float px, py;
      camera.project(q, px, py);
      px0 = std::min(px0, px);
      px1 = std::max(px1, px);
      py0 = std::min(py0, py);
      py1 = std::max(py1, py);
    }
    j.rect = intersect(Rect{int(std::floor(px0)) - 1, int(std::floor(py0)) - 1,
                            int(std::ceil(px1)) + 1, int(std::ceil(py1)) + 1},
                       Rect{0, 0, camera.width, camera.height});
  }
  // The processors' rectangles are rendered dense, then kept sparse. Zoomed in on a large screen
  // they overlap a lot (n = 1024 at 2048^2 and zoom 4 summed to more than this machine's 24
  // GiB), so they are rendered in batches of at most kBatchPixels dense pixels (1 GiB), each
  // batch made sparse before the next: the same pixels, in bounded memory.
  constexpr std::int64_t kBatchPixels = std::int64_t(1) << 26;
  const int threads = settings_.threads > 0 ? settings_.threads : default_threads();
  std::vector<SparseSubimage> out(static_cast<std::size_t>(n));
  std::vector<RenderStats> task_stats;
  int first = 0;
  while (first < n) {
    int last = first; // the batch [first, last)
    std::int64_t pixels = 0;
    tasks.clear();
    while (last < n) {
      Job& j = jobs[static_cast<std::size_t>(last)];
      const std::int64_t area = j.box.empty() || j.rect.empty() ? 0 : j.rect.area();
      if (last > first && pixels + area > kBatchPixels) break;
      pixels += area;
      if (area > 0) {
        j.pixels.assign(static_cast<std::size_t>(area), Pixel{});
        for (int y = j.rect.y0; y < j.rect.y1; y += kBand)
          tasks.push_back({last, y, std::min(y + kBand, j.rect.y1)});
      }
      ++last;
    }
    std::vector<RenderStats> batch_stats(tasks.size());
    parallel_for(static_cast<int>(tasks.size()), threads, [&](int i) {
      const Task& t = tasks[static_cast<std::size_t>(i)];
      Job& j = jobs[static_cast<std::size_t>(t.job)];
      const int w = j.rect.x1 - j.rect.x0;
      for (int y = t.y0; y < t.y1; ++y)
        cast_row(camera, j.box, y, j.rect.x0, j.rect.x1,
                 j.pixels.data() + static_cast<std::size_t>(y - j.rect.y0) * w,
                 batch_stats[static_cast<std::size_t>(i)]);
    });
    task_stats.insert(task_stats.end(), batch_stats.begin(), batch_stats.end());
    parallel_for(last - first, threads, [&](int i) {
      const int r = first + i;
      Job& j = jobs[static_cast<std::size_t>(r)];
      out[static_cast<std::size_t>(r)] =
          SparseSubimage::from_rect(camera.width, camera.height, j.rect, j.pixels);
      std::vector<Pixel>().swap(j.pixels);
    });
    first = last;
  }
  if (stats)
    for (const RenderStats& s : task_stats) {
      stats->rays += s.rays;
      stats->samples += s.samples;
      stats->terminated += s.terminated;
    }
  return out;
}

SparseSubimage SegmentedRayCaster::render_whole(const Camera& camera, RenderStats* stats) const {
  return std::move(render(camera, KdDecomposition(volume_.bounds(), 1), stats)[0]);
}

} // namespace sortlast
