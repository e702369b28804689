#include "compositing/image.hpp"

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

namespace {
// Calls gap(from, to) for each maximal run [from, to) of pixel indices outside `keep`: the
// gaps between consecutive rows' pieces of the region are contiguous in memory.
template <class Gap>
std::size_t for_each_gap(const Region& keep, std::size_t width, std::size_t area, Gap&& gap) {
  std::size_t given = 0, from = 0;
  for (int j = 0; j < keep.rows && !keep.empty(); ++j) {
    const std::size_t start =
        static_cast<std::size_t>(keep.row_y(j)) * width + static_cast<std::size_t>(keep.x0);
    given += gap(from, start);
    from = start + static_cast<std::size_t>(keep.width());
  }
  return given + gap(from, area);
}
} // namespace

std::size_t Image::discard_outside(const Region& keep) {
  return for_each_gap(keep, static_cast<std::size_t>(width_), area(),
                      [&](std::size_t from, std::size_t to) { return pixels_.discard(from, to); });
}

std::size_t Image::discard_outside(const Region& keep, std::vector<std::uint8_t>& written) {
  if (written.size() != static_cast<std::size_t>(height_))
    throw std::invalid_argument(
        fmt::format("discard_outside: {} row flags for {} rows", written.size(), height_));
  const auto w = static_cast<std::size_t>(width_);
  const std::size_t page = pixels_.page_pixels(); // 0: a buffer that gives nothing back
  if (page == 0) return 0;
  const auto down = [page](std::size_t i) { return i / page * page; };
  const auto up = [page](std::size_t i) { return (i + page - 1) / page * page; };
  return for_each_gap(keep, w, area(), [&](std::size_t from, std::size_t to) -> std::size_t {
    if (to <= from) return 0;
    std::size_t y0 = from / w, y1 = (to - 1) / w; // the rows the gap touches
    while (y0 <= y1 && !written[y0])
      ++y0;
    if (y0 > y1) return 0; // nothing written there since it was last given back
    while (!written[y1])
      --y1;
    // The written rows' stretch of the gap, widened to whole pages within the gap: the pages
    // given back are those the plain form gives back, less pages holding unwritten rows only.
    const std::size_t a = std::max(from, down(y0 * w)), b = std::min(to, up((y1 + 1) * w));
    const std::size_t given = pixels_.discard(a, b);
    if (given == 0) return 0;
    const std::size_t lo = up(a), hi = down(b); // the pages the buffer gave back
    for (std::size_t y = y0; y <= y1; ++y)
      if (y * w >= lo && (y + 1) * w <= hi) written[y] = 0;
    return given;
  });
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
