#pragma once
#include "compositing/image.hpp"

#include <array>
#include <string>

namespace sortlast::app {

// Writes the premultiplied image over an opaque background as 8-bit RGB PNG (atomically).
void write_png(const std::string& path, const Image& image, const std::array<float, 3>& background);

} // namespace sortlast::app
