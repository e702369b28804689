#include "tools/store/png_writer.hpp"

#include "tools/store/atomic_file.hpp"

#include <algorithm>
#include <cmath>
#include <fmt/format.h>
#include <png.h>
#include <stdexcept>
#include <vector>

namespace sortlast::app {

void write_png(const std::string& path, const Image& image,
               const std::array<float, 3>& background) {
  std::vector<png_byte> rgb(image.area() * 3);
  for (std::size_t i = 0; i < image.area(); ++i) {
    const Pixel& p = image.pixels()[i];
    const float c[3] = {p.r, p.g, p.b};
    for (std::size_t k = 0; k < 3; ++k) {
      const float v = c[k] + (1.0f - p.a) * background[k];
      rgb[3 * i + k] = static_cast<png_byte>(std::lround(std::clamp(v, 0.0f, 1.0f) * 255.0f));
    }
  }
  write_atomically_via_path(path, [&](const std::string& tmp) {
    png_image img{};
    img.version = PNG_IMAGE_VERSION;
    img.width = static_cast<png_uint_32>(image.width());
    img.height = static_cast<png_uint_32>(image.height());
    img.format = PNG_FORMAT_RGB;
    if (!png_image_write_to_file(&img, tmp.c_str(), 0, rgb.data(), 0, nullptr))
      throw std::runtime_error(fmt::format("{}: cannot write PNG: {}", path, img.message));
  });
}

} // namespace sortlast::app
