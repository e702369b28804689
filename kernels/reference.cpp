#include "reference.hpp"

#include "over.hpp"

#include <algorithm>
#include <cmath>
#include <fmt/format.h>
#include <stdexcept>

namespace sortlast {

namespace {
void check_inputs(const std::vector<Image>& subimages, const std::vector<int>& order) {
  if (subimages.empty()) throw std::invalid_argument("reference compositor: no subimages");
  if (order.size() != subimages.size())
    throw std::invalid_argument(fmt::format("reference compositor: order lists {} of {} subimages",
                                            order.size(), subimages.size()));
  std::vector<bool> seen(subimages.size(), false);
  for (int i : order) {
    if (i < 0 || static_cast<std::size_t>(i) >= subimages.size() ||
        seen[static_cast<std::size_t>(i)])
      throw std::invalid_argument(
          fmt::format("reference compositor: order is not a permutation (entry {})", i));
    seen[static_cast<std::size_t>(i)] = true;
  }
  for (const Image& im : subimages)
    if (im.width() != subimages[0].width() || im.height() != subimages[0].height())
      throw std::invalid_argument("reference compositor: subimages differ in size");
}
} // namespace

Image composite_reference(const std::vector<Image>& subimages, const std::vector<int>& order) {
  check_inputs(subimages, order);
  Image out(subimages[0].width(), subimages[0].height());
  for (int i : order) {
    // out is in front of every later layer: out = out over layer
    composite_span<Depth::ReceivedBehind>(
        out.pixels().data(), subimages[static_cast<std::size_t>(i)].pixels().data(), out.area());
  }
  return out;
}

ImageD composite_reference_double(const std::vector<Image>& subimages,
                                  const std::vector<int>& order) {
  check_inputs(subimages, order);
  ImageD out{subimages[0].width(), subimages[0].height(),
             std::vector<PixelD>(subimages[0].area(), PixelD{0, 0, 0, 0})};
  for (int i : order) {
    const auto& layer = subimages[static_cast<std::size_t>(i)].pixels();
    for (std::size_t p = 0; p < out.pixels.size(); ++p) {
      PixelD& o = out.pixels[p];
      const double t = 1.0 - o[3];
      o[0] += t * layer[p].r;
      o[1] += t * layer[p].g;
      o[2] += t * layer[p].b;
      o[3] += t * layer[p].a;
    }
  }
  return out;
}

double max_abs_difference(const Image& a, const Image& b) {
  if (a.width() != b.width() || a.height() != b.height())
    throw std::invalid_argument("max_abs_difference: images differ in size");
  double m = 0;
  for (std::size_t p = 0; p < a.area(); ++p) {
    const Pixel &x = a.pixels()[p], &y = b.pixels()[p];
    m = std::max({m, std::fabs(double(x.r) - double(y.r)), std::fabs(double(x.g) - double(y.g)),
                  std::fabs(double(x.b) - double(y.b)), std::fabs(double(x.a) - double(y.a))});
  }
  return m;
}

double max_abs_difference(const Image& a, const ImageD& b) {
  if (a.width() != b.width || a.height() != b.height)
    throw std::invalid_argument("max_abs_difference: images differ in size");
  double m = 0;
  for (std::size_t p = 0; p < a.area(); ++p) {
    const Pixel& x = a.pixels()[p];
    const PixelD& y = b.pixels[p];
    m = std::max({m, std::fabs(double(x.r) - y[0]), std::fabs(double(x.g) - y[1]),
                  std::fabs(double(x.b) - y[2]), std::fabs(double(x.a) - y[3])});
  }
  return m;
}

double over_error_bound(long long layers) {
  const double u = std::ldexp(1.0, -24);
  const double k = 3.0 * static_cast<double>(layers) * u;
  return k / (1.0 - k);
}

} // namespace sortlast
