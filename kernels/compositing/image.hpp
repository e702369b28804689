#pragma once
// A W x H row-major image of premultiplied pixels, any size from 1 x 1 to 16384 x 16384.
// A new image is blank and costs memory only where pixels are later written.
#include "compositing/pixel_buffer.hpp"
#include "compositing/region.hpp"

#include <cstddef>
#include <cstdint>
#include <string>
#include <vector>

namespace sortlast {

constexpr int kMaxImageSide = 16384;

class Image {
public:
  Image() = default;
  // Throws std::invalid_argument if a side is outside [1, kMaxImageSide].
  Image(int width, int height);

  int width() const { return width_; }
  int height() const { return height_; }
  std::size_t area() const { return pixels_.size(); }

  Pixel& at(int x, int y) { return pixels_[index(x, y)]; }
  const Pixel& at(int x, int y) const { return pixels_[index(x, y)]; }
  Pixel* row(int y) { return pixels_.data() + index(0, y); }
  const Pixel* row(int y) const { return pixels_.data() + index(0, y); }
  PixelBuffer& pixels() { return pixels_; }
  const PixelBuffer& pixels() const { return pixels_; }

  std::size_t count_nonblank() const;
  // Gives back the memory of the whole pages that hold no pixel of `keep` (they read as blank
  // afterwards); returns the bytes given back. A compositor calls it when its region shrinks.
  std::size_t discard_outside(const Region& keep);
  // The same, told which rows may hold written pixels (`written`: a flag a row, kept by the
  // caller, who sets it wherever it writes): only a gap's written stretch, widened to whole
  // pages, is given back, so a gap with no flagged row costs no system call; rows given back
  // whole are cleared. The resident memory given back is the same (pages of unwritten rows are
  // not resident), except written stretches under discard()'s minimum, and except where
  // transparent huge pages are always on (one write makes 2 MiB resident, flagged or not). A
  // 1024-processor frame calls this about a million times, mostly on gaps with nothing in them
  // (docs/performance.md).
  std::size_t discard_outside(const Region& keep, std::vector<std::uint8_t>& written);

private:
  std::size_t index(int x, int y) const {
    return static_cast<std::size_t>(y) * static_cast<std::size_t>(width_) +
           static_cast<std::size_t>(x);
  }
  int width_ = 0;
  int height_ = 0;
  PixelBuffer pixels_; // blank until written (see pixel_buffer.hpp)
};

// Checks that every pixel is finite, has opacity in [0, 1] and premultiplied colour in
// [0, alpha] (a relative slack of kPremultipliedSlack absorbs rounding of earlier composites).
// Throws std::invalid_argument naming `what`, the pixel and the violated rule.
void validate_image(const Image& image, const std::string& what);
// The rule a pixel breaks, or nullptr if it is a valid premultiplied pixel.
const char* pixel_problem(const Pixel& p);
constexpr float kPremultipliedSlack = 1e-5f;

} // namespace sortlast
