#pragma once
// The serial reference: all n subimages composited one after another, nearest first, in float
// (what a single processor would compute) or with double accumulation (to measure error).
//
// Error bound used by the tests (derivation): front-to-back over is a Horner-like recurrence
// C <- C + T c_i, T <- T (1 - a_i), and each step rounds three times (1 - a, the product, the
// sum). With all partial results bounded by 1 (premultiplied colour <= alpha <= 1), the
// standard Horner analysis gives |computed - exact| <= gamma_{3n} * sum_i T_i a_i <= gamma_{3n}
// ~= 3 n u, u = 2^-24. A tree association (binary swap) rounds each term at most three times
// per tree level, i.e. 3 log2(n) <= 3 n times, so the same bound holds for it.
#include "image.hpp"

#include <array>
#include <vector>

namespace sortlast {

using PixelD = std::array<double, 4>; // r, g, b, a

struct ImageD {
  int width = 0, height = 0;
  std::vector<PixelD> pixels;
  const PixelD& at(int x, int y) const {
    return pixels[static_cast<std::size_t>(y) * static_cast<std::size_t>(width) +
                  static_cast<std::size_t>(x)];
  }
};

// `front_to_back` lists subimage indices, nearest first; all images share one size.
Image composite_reference(const std::vector<Image>& subimages,
                          const std::vector<int>& front_to_back);
ImageD composite_reference_double(const std::vector<Image>& subimages,
                                  const std::vector<int>& front_to_back);

double max_abs_difference(const Image& a, const Image& b);
double max_abs_difference(const Image& a, const ImageD& b);

// gamma_{3n} = 3 n u / (1 - 3 n u), u = 2^-24: the bound above for n layers.
double over_error_bound(long long layers);

} // namespace sortlast
