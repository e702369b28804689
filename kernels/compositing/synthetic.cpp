#include "synthetic.hpp"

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

std::vector<Image> random_blob_scene(int width, int height, int n, std::uint64_t seed) {
  std::vector<Image> out;
  out.reserve(static_cast<std::size_t>(n));
  SplitMix64 rng(seed);
  for (int k = 0; k < n; ++k) {
    Image im(width, height);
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
      for (int y = y0; y < y1; ++y)
        for (int x = x0; x < x1; ++x) {
          const float dx = (x + 0.5f - cx) / rx, dy = (y + 0.5f - cy) / ry;
          if (dx * dx + dy * dy <= 1.0f && is_blank(im.at(x, y)))
            im.at(x, y) = random_pixel(rng, alpha);
        }
    }
    out.push_back(std::move(im));
  }
  return out;
}

} // namespace sortlast
