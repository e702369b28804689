#include "compositing/synthetic.hpp"

#include <algorithm>
#include <cmath>

namespace sortlast {

Pixel random_pixel(SplitMix64& rng, float a) {
  return {rng.uniform() * a, rng.uniform() * a, rng.uniform() * a, a};
}

Image random_sparse(int width, int height, double density, std::uint64_t seed, float alpha_lo,
                    float alpha_hi) {
  Image im(width, height);
  SplitMix64 rng(seed);
  const auto threshold = static_cast<float>(density);
  for (Pixel& p : im.pixels())
    if (rng.uniform() < threshold) p = random_pixel(rng, rng.uniform(alpha_lo, alpha_hi));
  return im;
}

namespace {
// The k-th subimage of the blob scene, drawing from the scene's one generator (so the dense and
// the sparse scene of one seed are the same pixels). `touched` becomes the rectangle of every
// pixel read or written. `im` must be blank.
void draw_blobs(Image& im, SplitMix64& rng, Rect& touched) {
  const int width = im.width(), height = im.height();
  touched = Rect::empty_rect();
  const int blobs = 1 + static_cast<int>(rng.next() % 3);
  for (int b = 0; b < blobs; ++b) {
    // centres in the middle 60 % of the screen, radii 5-25 % of a side
    const float cx = width * rng.uniform(0.2f, 0.8f), cy = height * rng.uniform(0.2f, 0.8f);
    const float rx = std::max(1.0f, width * rng.uniform(0.05f, 0.25f));
    const float ry = std::max(1.0f, height * rng.uniform(0.05f, 0.25f));
    const float alpha = rng.uniform(0.05f, 0.6f);
    const int y0 = std::max(0, static_cast<int>(cy - ry)),
              y1 = std::min(height, static_cast<int>(cy + ry) + 1);
    const int x0 = std::max(0, static_cast<int>(cx - rx)),
              x1 = std::min(width, static_cast<int>(cx + rx) + 1);
    if (x0 < x1 && y0 < y1) touched = unite(touched, Rect{x0, y0, x1, y1});
    for (int y = y0; y < y1; ++y)
      for (int x = x0; x < x1; ++x) {
        const float dx = (x + 0.5f - cx) / rx, dy = (y + 0.5f - cy) / ry;
        if (dx * dx + dy * dy <= 1.0f && is_blank(im.at(x, y)))
          im.at(x, y) = random_pixel(rng, alpha);
      }
  }
}
} // namespace

std::vector<Image> random_blob_scene(int width, int height, int n, std::uint64_t seed) {
  std::vector<Image> out;
  out.reserve(static_cast<std::size_t>(n));
  SplitMix64 rng(seed);
  Rect touched;
  for (int k = 0; k < n; ++k) {
    Image im(width, height);
    draw_blobs(im, rng, touched);
    out.push_back(std::move(im));
  }
  return out;
}

std::vector<SparseSubimage> random_blob_sparse_scene(int width, int height, int n,
                                                     std::uint64_t seed) {
  std::vector<SparseSubimage> out;
  out.reserve(static_cast<std::size_t>(n));
  SplitMix64 rng(seed);
  // one dense screen, drawn on, read where the blobs were and blanked again for the next: its
  // pages fault in once, not once per subimage (37 s of a 64-screen 4096^2 scene, half of it
  // in the kernel, on the VMs this was measured on)
  Image screen(width, height);
  std::vector<Pixel> inside; // reused too
  for (int k = 0; k < n; ++k) {
    Rect r;
    draw_blobs(screen, rng, r);
    inside.clear();
    inside.reserve(static_cast<std::size_t>(r.area()));
    for (int y = r.y0; y < r.y1; ++y) {
      inside.insert(inside.end(), screen.row(y) + r.x0, screen.row(y) + r.x1);
      std::fill(screen.row(y) + r.x0, screen.row(y) + r.x1, Pixel{});
    }
    out.push_back(SparseSubimage::from_rect(width, height, r, inside));
  }
  return out;
}

} // namespace sortlast
