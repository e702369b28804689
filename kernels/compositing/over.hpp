#pragma once
// The over operator on premultiplied pixels: out = front + (1 - front.a) * back.
// Inner loops are templated on which side is in front, so the branch is hoisted out of the
// loop and GCC/Clang vectorise the body (four lanes per pixel).
#include "compositing/pixel.hpp"

#include <cstddef>

namespace sortlast {

// Which side of an exchange lies nearer the eye.
enum class Depth { ReceivedInFront, ReceivedBehind };

inline Pixel over(const Pixel& front, const Pixel& back) {
  const float t = 1.0f - front.a;
  return {front.r + t * back.r, front.g + t * back.g, front.b + t * back.b, front.a + t * back.a};
}

// local[i] = received[i] over local[i]  (ReceivedInFront)
// local[i] = local[i] over received[i]  (ReceivedBehind)
template <Depth D>
inline void composite_span(Pixel* __restrict local, const Pixel* __restrict received,
                           std::size_t n) {
  for (std::size_t i = 0; i < n; ++i) {
    if constexpr (D == Depth::ReceivedInFront)
      local[i] = over(received[i], local[i]);
    else
      local[i] = over(local[i], received[i]);
  }
}

inline void composite_span(Pixel* local, const Pixel* received, std::size_t n, Depth depth) {
  if (depth == Depth::ReceivedInFront)
    composite_span<Depth::ReceivedInFront>(local, received, n);
  else
    composite_span<Depth::ReceivedBehind>(local, received, n);
}

// out[i] = front[i] over back[i]; out may alias neither input.
inline void over_span(const Pixel* __restrict front, const Pixel* __restrict back,
                      Pixel* __restrict out, std::size_t n) {
  for (std::size_t i = 0; i < n; ++i)
    out[i] = over(front[i], back[i]);
}

} // namespace sortlast
