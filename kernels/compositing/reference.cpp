#include "compositing/reference.hpp"

#include "compositing/over.hpp"

#include <algorithm>
#include <cmath>
#include <fmt/format.h>
#include <stdexcept>

namespace sortlast {

namespace {
// Dense or sparse subimages: non-empty, one size, and `order` a permutation of them.
template <class Subimage>
void check_inputs(const std::vector<Subimage>& subimages, const std::vector<int>& order) {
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
  for (const Subimage& im : subimages)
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

Image composite_reference(const std::vector<SparseSubimage>& subimages,
                          const std::vector<int>& order) {
  check_inputs(subimages, order);
  Image out(subimages[0].width(), subimages[0].height());
  for (int i : order) {
    const SparseSubimage& layer = subimages[static_cast<std::size_t>(i)];
    for (int y = layer.br().y0; y < layer.br().y1; ++y) {
      const Span sp = layer.span(y);
      if (sp.empty()) continue;
      composite_span<Depth::ReceivedBehind>(
          out.pixels().data() + static_cast<std::size_t>(y) * std::size_t(out.width()) +
              static_cast<std::size_t>(sp.x0),
          layer.span_pixels(y), static_cast<std::size_t>(sp.x1 - sp.x0));
    }
  }
  return out;
}

namespace {
template <class T>
WideImage<T> composite_wide(const std::vector<Image>& subimages, const std::vector<int>& order) {
  check_inputs(subimages, order);
  WideImage<T> out{
      subimages[0].width(), subimages[0].height(),
      std::vector<std::array<T, 4>>(subimages[0].area(), std::array<T, 4>{0, 0, 0, 0})};
  for (int i : order) {
    const auto& layer = subimages[static_cast<std::size_t>(i)].pixels();
    for (std::size_t p = 0; p < out.pixels.size(); ++p) {
      std::array<T, 4>& o = out.pixels[p];
      const T t = T(1) - o[3];
      o[0] += t * T(layer[p].r);
      o[1] += t * T(layer[p].g);
      o[2] += t * T(layer[p].b);
      o[3] += t * T(layer[p].a);
    }
  }
  return out;
}

double gamma(double k) {
  const double ku = k * std::ldexp(1.0, -24);
  return ku / (1.0 - ku);
}
} // namespace

ImageD composite_reference_double(const std::vector<SparseSubimage>& subimages,
                                  const std::vector<int>& order) {
  check_inputs(subimages, order);
  const int w = subimages[0].width(), h = subimages[0].height();
  ImageD out{w, h,
             std::vector<PixelD>(static_cast<std::size_t>(w) * static_cast<std::size_t>(h),
                                 PixelD{0, 0, 0, 0})};
  for (int i : order) {
    const SparseSubimage& layer = subimages[static_cast<std::size_t>(i)];
    for (int y = layer.br().y0; y < layer.br().y1; ++y) {
      const Span sp = layer.span(y);
      const Pixel* px = layer.span_pixels(y);
      for (int x = sp.x0; x < sp.x1; ++x, ++px) {
        PixelD& o = out.pixels[static_cast<std::size_t>(y) * static_cast<std::size_t>(w) +
                               static_cast<std::size_t>(x)];
        const double t = 1.0 - o[3];
        o[0] += t * double(px->r);
        o[1] += t * double(px->g);
        o[2] += t * double(px->b);
        o[3] += t * double(px->a);
      }
    }
  }
  return out;
}

ImageD composite_reference_double(const std::vector<Image>& subimages,
                                  const std::vector<int>& order) {
  return composite_wide<double>(subimages, order);
}

ImageLD composite_reference_long_double(const std::vector<Image>& subimages,
                                        const std::vector<int>& order) {
  return composite_wide<long double>(subimages, order);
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

ErrorBound linear_composite_bound(long long layers) {
  const double n = static_cast<double>(layers);
  return {gamma(n + 2), gamma(2 * (n + 2)), 6 * n * std::ldexp(1.0, -150)};
}

ErrorBound tree_composite_bound(long long layers) {
  return over_depth_bound(
      static_cast<int>(std::ceil(std::log2(static_cast<double>(std::max(1LL, layers))))), layers);
}

ErrorBound over_depth_bound(int depth, long long layers) {
  const double d = depth;
  return {gamma(3 * d), gamma(1.5 * d * (d + 1)),
          6 * static_cast<double>(layers) * std::ldexp(1.0, -150)};
}

double error_to_bound_ratio(const Image& computed, const ImageLD& exact, const ErrorBound& bound) {
  if (computed.width() != exact.width || computed.height() != exact.height)
    throw std::invalid_argument("error_to_bound_ratio: images differ in size");
  double worst = 0;
  for (std::size_t p = 0; p < computed.area(); ++p) {
    const Pixel& c = computed.pixels()[p];
    const auto& e = exact.pixels[p];
    const double a = static_cast<double>(e[3]);
    const double got[4] = {c.r, c.g, c.b, c.a};
    for (int ch = 0; ch < 4; ++ch) {
      const double limit = (ch == 3 ? bound.alpha : bound.colour) * a + bound.absolute;
      const double err = static_cast<double>(std::fabs(static_cast<long double>(got[ch]) - e[ch]));
      if (err > 0) worst = std::max(worst, limit > 0 ? err / limit : HUGE_VAL);
    }
  }
  return worst;
}

} // namespace sortlast
