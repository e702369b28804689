#include "image.hpp"

#include <algorithm>
#include <cmath>
#include <fmt/format.h>
#include <stdexcept>

namespace sortlast {

namespace {
std::size_t checked_area(int width, int height) {
  if (width < 1 || width > kMaxImageSide || height < 1 || height > kMaxImageSide)
    throw std::invalid_argument(fmt::format("image size {} x {}: each side must be in [1, {}]",
                                            width, height, kMaxImageSide));
  return static_cast<std::size_t>(width) * static_cast<std::size_t>(height);
}
} // namespace

Image::Image(int width, int height)
    : width_(width), height_(height), pixels_(checked_area(width, height)) {}

std::size_t Image::count_nonblank() const {
  return static_cast<std::size_t>(
      std::count_if(pixels_.begin(), pixels_.end(), [](const Pixel& p) { return !is_blank(p); }));
}

const char* pixel_problem(const Pixel& p) {
  if (!std::isfinite(p.r) || !std::isfinite(p.g) || !std::isfinite(p.b) || !std::isfinite(p.a))
    return "a component is NaN or infinite";
  if (p.a < 0.0f || p.a > 1.0f) return "alpha is outside [0, 1]";
  if (p.r < 0.0f || p.g < 0.0f || p.b < 0.0f) return "a colour component is negative";
  const float limit = p.a * (1.0f + kPremultipliedSlack);
  if (p.r > limit || p.g > limit || p.b > limit)
    return "colour exceeds alpha (pixel is not premultiplied)";
  return nullptr;
}

std::size_t Image::discard_outside(const Region& keep) {
  // the gaps between consecutive rows' pieces of the region are contiguous in memory
  std::size_t given = 0, from = 0;
  for (int j = 0; j < keep.rows && !keep.empty(); ++j) {
    const std::size_t start = index(keep.x0, keep.row_y(j));
    given += pixels_.discard(from, start);
    from = start + static_cast<std::size_t>(keep.width());
  }
  return given + pixels_.discard(from, area());
}

void validate_image(const Image& image, const std::string& what) {
  for (int y = 0; y < image.height(); ++y) {
    const Pixel* row = image.row(y);
    for (int x = 0; x < image.width(); ++x) {
      if (const char* problem = pixel_problem(row[x]))
        throw std::invalid_argument(fmt::format("{}: pixel ({}, {}) = ({}, {}, {}, {}): {}", what,
                                                x, y, row[x].r, row[x].g, row[x].b, row[x].a,
                                                problem));
    }
  }
}

} // namespace sortlast
