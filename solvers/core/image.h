// Float images: linear-light RGB (or any channel count) in row-major order, row 0 at the
// top. Written as PNG for viewing (8-bit, display transform applied by the caller) and as
// PFM (Portable Float Map, 32-bit) for exact comparisons.
#pragma once
#include <cstddef>
#include <cstdlib>
#include <filesystem>
#include <string>
#include <utility>
#include <vector>

#if defined(__linux__)
#include <sys/mman.h>
#endif

namespace lumiflow {

// std::allocator that default-initialises: a resize leaves new floats unset instead of
// zero-filling them, so an image's pages are first touched where its pixels are written.
// Large buffers are also backed by transparent huge pages where the system offers them
// (madvise): a 500×500 RGB frame is 3 MB, and its 4 KiB page faults, taken serially by the
// zero-filling constructor, were a quarter of a one-thread ray-cast frame on the development
// machine (a virtual machine, where a fault costs about 5 µs).
template <class T>
struct DefaultInitAllocator : std::allocator<T> {
  template <class U>
  struct rebind {
    using other = DefaultInitAllocator<U>;
  };
  DefaultInitAllocator() = default;
  template <class U>
  DefaultInitAllocator(const DefaultInitAllocator<U>&) noexcept {}

  static constexpr std::size_t kHuge = std::size_t{2} << 20;  // x86-64 huge page
  T* allocate(std::size_t n) {
    const std::size_t bytes = n * sizeof(T);
    if (bytes < kHuge / 2) return std::allocator<T>::allocate(n);
    const std::size_t rounded = (bytes + kHuge - 1) / kHuge * kHuge;
    void* p = std::aligned_alloc(kHuge, rounded);
    if (p == nullptr) throw std::bad_alloc();
#if defined(MADV_HUGEPAGE)
    madvise(p, rounded, MADV_HUGEPAGE);  // advice only: without huge pages nothing changes
#endif
    return static_cast<T*>(p);
  }
  void deallocate(T* p, std::size_t n) noexcept {
    if (n * sizeof(T) < kHuge / 2) std::allocator<T>::deallocate(p, n);
    else std::free(p);
  }
  template <class U, class... Args>
  void construct(U* p, Args&&... args) {
    if constexpr (sizeof...(Args) == 0) ::new (static_cast<void*>(p)) U;
    else ::new (static_cast<void*>(p)) U(std::forward<Args>(args)...);
  }
};
template <class T, class U>
bool operator==(const DefaultInitAllocator<T>&, const DefaultInitAllocator<U>&) noexcept { return true; }

class Image {
 public:
  using Storage = std::vector<float, DefaultInitAllocator<float>>;
  struct Uninitialized {};

  Image() = default;
  Image(int width, int height, int channels = 3, float fill = 0.0f);
  // Values left unset: for a caller that writes every value (in parallel, so that the pages
  // are first touched by the threads that fill them).
  Image(int width, int height, int channels, Uninitialized);

  int width() const { return width_; }
  int height() const { return height_; }
  int channels() const { return channels_; }
  std::size_t size() const { return data_.size(); }
  bool empty() const { return data_.empty(); }

  float& at(int x, int y, int c = 0) { return data_[index(x, y, c)]; }
  float at(int x, int y, int c = 0) const { return data_[index(x, y, c)]; }
  float* data() { return data_.data(); }
  const float* data() const { return data_.data(); }
  const Storage& values() const { return data_; }
  Storage& values() { return data_; }

  bool same_shape(const Image& o) const {
    return width_ == o.width_ && height_ == o.height_ && channels_ == o.channels_;
  }

 private:
  std::size_t index(int x, int y, int c) const {
    return (static_cast<std::size_t>(y) * static_cast<std::size_t>(width_) + static_cast<std::size_t>(x)) *
               static_cast<std::size_t>(channels_) + static_cast<std::size_t>(c);
  }
  int width_ = 0, height_ = 0, channels_ = 0;
  Storage data_;
};

// Encodings (in memory, so that callers can write them atomically).
// PNG: values are clamped to [0, 1] and quantised to 8 bits; no transfer curve is applied.
std::string encode_png(const Image& image);
// PFM: 1 or 3 channels, little-endian, rows bottom-to-top as the format requires.
std::string encode_pfm(const Image& image);
// Throws std::runtime_error naming the file on a malformed PFM.
Image read_pfm(const std::filesystem::path& path);

}  // namespace lumiflow
