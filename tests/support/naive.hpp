#pragma once
// Plain, obviously correct implementations the kernels are tested against, and seeded helpers.
#include "compositing/codecs/rle.hpp"
#include "compositing/footprint.hpp"
#include "compositing/image.hpp"
#include "compositing/reference.hpp"
#include "compositing/synthetic.hpp"

#include <vector>

namespace sortlast::naive {

inline PixelD over_d(const PixelD& f, const PixelD& b) {
  const double t = 1.0 - f[3];
  return {f[0] + t * b[0], f[1] + t * b[1], f[2] + t * b[2], f[3] + t * b[3]};
}
inline PixelD to_d(const Pixel& p) {
  return {p.r, p.g, p.b, p.a};
}

// Every pixel of the footprint, in walking order, as (x, y).
inline std::vector<std::pair<int, int>> expand(const Footprint& f) {
  std::vector<std::pair<int, int>> xy;
  for (const RowSegment& s : f.segments)
    for (int x = s.x0; x < s.x1; ++x)
      xy.emplace_back(x, s.y);
  return xy;
}

// Bounding rectangle by looking at every pixel of the region.
inline Rect br(const Image& im, const Region& r) {
  Rect out = Rect::empty_rect();
  for (int j = 0; j < r.rows; ++j)
    for (int x = r.x0; x < r.x1; ++x)
      if (!is_blank(im.at(x, r.row_y(j))))
        out = unite(out, Rect{x, r.row_y(j), x + 1, r.row_y(j) + 1});
  return out;
}

// A random region inside a w x h screen, with a random row step.
inline Region random_region(SplitMix64& rng, int w, int h) {
  Region r;
  r.x0 = static_cast<int>(rng.next() % static_cast<std::uint64_t>(w));
  r.x1 = r.x0 + 1 + static_cast<int>(rng.next() % static_cast<std::uint64_t>(w - r.x0));
  r.y_step = 1 << (rng.next() % 4);
  r.y_first = static_cast<int>(rng.next() % static_cast<std::uint64_t>(h));
  const int max_rows = (h - 1 - r.y_first) / r.y_step + 1;
  r.rows = 1 + static_cast<int>(rng.next() % static_cast<std::uint64_t>(max_rows));
  return r;
}

} // namespace sortlast::naive
