#pragma once
// The pixel storage of an Image: W x H pixels, all blank at first, allocated with calloc so that
// large buffers come straight from fresh (zero) pages. Nothing is written when a buffer is
// made, so a sparse subimage or a compositor's screen costs memory only where pixels are
// written; reading a never-written pixel reads the kernel's shared zero page.
#include "pixel.hpp"

#include <algorithm>
#include <cstddef>
#include <cstdlib>
#include <memory>
#include <new>

namespace sortlast {

class PixelBuffer {
public:
  PixelBuffer() = default;
  explicit PixelBuffer(std::size_t size) : data_(allocate(size)), size_(size) {}
  PixelBuffer(const PixelBuffer& other) : data_(allocate(other.size_)), size_(other.size_) {
    std::copy(other.begin(), other.end(), begin());
  }
  PixelBuffer& operator=(const PixelBuffer& other) {
    if (this != &other) *this = PixelBuffer(other);
    return *this;
  }
  PixelBuffer(PixelBuffer&&) noexcept = default;
  PixelBuffer& operator=(PixelBuffer&&) noexcept = default;

  std::size_t size() const { return size_; }
  Pixel* data() { return data_.get(); }
  const Pixel* data() const { return data_.get(); }
  Pixel* begin() { return data(); }
  Pixel* end() { return data() + size_; }
  const Pixel* begin() const { return data(); }
  const Pixel* end() const { return data() + size_; }
  Pixel& operator[](std::size_t i) { return data_[i]; }
  const Pixel& operator[](std::size_t i) const { return data_[i]; }

  friend bool operator==(const PixelBuffer& a, const PixelBuffer& b) {
    return a.size_ == b.size_ && std::equal(a.begin(), a.end(), b.begin());
  }

private:
  struct Free {
    void operator()(Pixel* p) const { std::free(p); }
  };
  static std::unique_ptr<Pixel[], Free> allocate(std::size_t size) {
    if (size == 0) return nullptr;
    // calloc's zero bytes are blank pixels (0.0f is all-zero bits); Pixel is trivial
    void* p = std::calloc(size, sizeof(Pixel));
    if (!p) throw std::bad_alloc();
    return std::unique_ptr<Pixel[], Free>(static_cast<Pixel*>(p));
  }

  std::unique_ptr<Pixel[], Free> data_;
  std::size_t size_ = 0;
};

} // namespace sortlast
