#pragma once
// The serial reference: all n subimages composited one after another, nearest first, in float
// (what a single processor would compute) or in wider arithmetic (to measure error), and the
// rounding-error bounds of the code as written (derivation: docs/numerics.md).
//
// kernels/compositing/over.hpp computes, per channel, t = fl(1 - A_front), out = fl(front + fl(t *
// back)): three roundings, and t inherits the absolute error of the accumulated front alpha (with
// cancellation as A -> 1). With unit roundoff u = 2^-24, inputs exact and premultiplied
// (colour <= alpha <= 1), the first-order analysis gives, per pixel, relative to the exact
// final opacity A of that pixel:
//   linear (front to back, n layers):  |alpha error| <= (n + 2) u A,   |colour error| <= 2 (n + 2)
//   u A tree (binary swap, n = 2^d):       |alpha error| <= 3 d u A,       |colour error| <= 1.5 d
//   (d+1) u A
// (the tree's colour bound carries the cross term: front alpha error times back colour). The
// second-order terms are absorbed by writing k u as gamma_k = k u / (1 - k u). Where values
// underflow into float's subnormal range relative error is no longer bounded by u: each rounding
// then adds at most 2^-150 absolute, so both bounds add 6 n 2^-150.
#include "compositing/image.hpp"
#include "compositing/sparse_image.hpp"

#include <array>
#include <vector>

namespace sortlast {

template <class T> struct WideImage {
  int width = 0, height = 0;
  std::vector<std::array<T, 4>> pixels; // r, g, b, a
  const std::array<T, 4>& at(int x, int y) const {
    return pixels[static_cast<std::size_t>(y) * static_cast<std::size_t>(width) +
                  static_cast<std::size_t>(x)];
  }
};
using PixelD = std::array<double, 4>;
using ImageD = WideImage<double>;       // error (n + 2) 2^-53: negligible beside float's
using ImageLD = WideImage<long double>; // x87 extended: the "exact" result of the tests

// `front_to_back` lists subimage indices, nearest first; all images share one size.
Image composite_reference(const std::vector<Image>& subimages,
                          const std::vector<int>& front_to_back);
// The same from sparse subimages, streaming: memory is one screen, not n dense images (pixels
// outside the spans are blank, which adds exactly +0 to every channel: the same result).
Image composite_reference(const std::vector<SparseSubimage>& subimages,
                          const std::vector<int>& front_to_back);
ImageD composite_reference_double(const std::vector<SparseSubimage>& subimages,
                                  const std::vector<int>& front_to_back);
ImageD composite_reference_double(const std::vector<Image>& subimages,
                                  const std::vector<int>& front_to_back);
ImageLD composite_reference_long_double(const std::vector<Image>& subimages,
                                        const std::vector<int>& front_to_back);

double max_abs_difference(const Image& a, const Image& b);
double max_abs_difference(const Image& a, const ImageD& b);

// Per channel: |computed - exact| <= alpha (or colour) x A_exact + absolute.
struct ErrorBound {
  double alpha = 0;
  double colour = 0;
  double absolute = 0;
  double max_abs() const { return (colour > alpha ? colour : alpha) + absolute; } // (A <= 1)
};
ErrorBound linear_composite_bound(long long layers);
ErrorBound tree_composite_bound(long long layers); // layers = 2^d: depth d = log2(layers)
// Any schedule: `depth` over operations at most on the way from a layer to the final pixel
// (Schedule::over_depth(); the tree bound's recursion needs only the depth, not the balance).
ErrorBound over_depth_bound(int depth, long long layers);

// Largest measured error / bound over every pixel and channel of `computed` against `exact`.
double error_to_bound_ratio(const Image& computed, const ImageLD& exact, const ErrorBound& bound);

} // namespace sortlast
