#pragma once
// The pixel storage of an Image: W x H pixels, all blank at first. Large buffers are anonymous
// mappings of their own (mmap), small ones come from calloc. A mapping's pages are the kernel's
// zero page until written, so a sparse subimage or a compositor's screen costs memory only
// where pixels are written, and nothing is zeroed by hand (calloc would memset a large block
// that glibc's allocator serves from memory it reuses, touching every page of it).
#include "compositing/pixel.hpp"

#include <algorithm>
#include <cstddef>
#include <cstdint>
#include <cstdlib>
#include <limits>
#include <memory>
#include <new>
#include <sys/mman.h>
#include <unistd.h>

namespace sortlast {

namespace detail {
struct PixelFree {
  std::size_t bytes = 0; // of the mapping; 0: from calloc
  void operator()(Pixel* p) const {
    if (bytes)
      ::munmap(p, bytes);
    else
      std::free(p);
  }
};
} // namespace detail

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

  // Gives the whole pages inside pixels [first, last) back to the kernel (a mapped buffer only):
  // they read as blank again and cost no memory until written. Returns the bytes given back.
  std::size_t discard(std::size_t first, std::size_t last) {
    if (data_.get_deleter().bytes == 0 || last <= first) return 0;
    const auto page = static_cast<std::uintptr_t>(page_bytes());
    const auto lo = reinterpret_cast<std::uintptr_t>(data_.get() + first);
    const auto hi = reinterpret_cast<std::uintptr_t>(data_.get() + std::min(last, size_));
    const std::uintptr_t a = (lo + page - 1) / page * page, b = hi / page * page;
    if (b < a + kMinDiscardBytes) return 0; // a system call per small gap costs more than it saves
    // the page-aligned address inside the buffer: an offset from its own pointer, not a cast
    // from an integer
    ::madvise(reinterpret_cast<char*>(data_.get()) +
                  (a - reinterpret_cast<std::uintptr_t>(data_.get())),
              b - a, MADV_DONTNEED);
    return b - a;
  }

  // Writes every page of a mapped buffer (each page's first byte, to its own value), so that
  // none is the kernel's zero page any more and no later write faults: the memory of a frame a
  // renderer has drawn. Costs the whole buffer in memory. Nothing for a buffer from calloc.
  void make_resident() {
    if (data_.get_deleter().bytes == 0) return;
    volatile unsigned char* p = reinterpret_cast<unsigned char*>(data_.get());
    const std::size_t bytes = size_ * sizeof(Pixel), page = page_bytes();
    for (std::size_t i = 0; i < bytes; i += page)
      p[i] = p[i];
  }

  // Pixels a page, for a buffer whose pages discard() can give back (a mapping, page-aligned);
  // 0 for one from calloc.
  std::size_t page_pixels() const {
    if (data_.get_deleter().bytes == 0) return 0;
    return page_bytes() / sizeof(Pixel);
  }
  friend bool operator==(const PixelBuffer& a, const PixelBuffer& b) {
    return a.size_ == b.size_ && std::equal(a.begin(), a.end(), b.begin());
  }

private:
  static std::size_t page_bytes() { return static_cast<std::size_t>(::sysconf(_SC_PAGESIZE)); }
  static constexpr std::size_t kMapBytes = std::size_t{1} << 20; // mmap from 1 MiB up
  using Free = detail::PixelFree;
  static constexpr std::uintptr_t kMinDiscardBytes = std::uintptr_t{64} * 1024;
  static std::unique_ptr<Pixel[], Free> allocate(std::size_t size) {
    if (size == 0) return std::unique_ptr<Pixel[], Free>(nullptr, Free{0});
    if (size > std::numeric_limits<std::size_t>::max() / sizeof(Pixel)) throw std::bad_alloc();
    const std::size_t bytes = size * sizeof(Pixel);
    // zero bytes are blank pixels (0.0f is all-zero bits); Pixel is trivial
    if (bytes >= kMapBytes) {
      void* p = ::mmap(nullptr, bytes, PROT_READ | PROT_WRITE, MAP_PRIVATE | MAP_ANONYMOUS, -1, 0);
      if (p == MAP_FAILED) throw std::bad_alloc();
      return std::unique_ptr<Pixel[], Free>(static_cast<Pixel*>(p), Free{bytes});
    }
    void* p = std::calloc(size, sizeof(Pixel));
    if (!p) throw std::bad_alloc();
    return std::unique_ptr<Pixel[], Free>(static_cast<Pixel*>(p), Free{0});
  }

  std::unique_ptr<Pixel[], Free> data_;
  std::size_t size_ = 0;
};

} // namespace sortlast
