// Float images: linear-light RGB (or any channel count) in row-major order, row 0 at the
// top. Written as PNG for viewing (8-bit, display transform applied by the caller) and as
// PFM (Portable Float Map, 32-bit) for exact comparisons.
#pragma once
#include <cstddef>
#include <filesystem>
#include <string>
#include <vector>

namespace lumiflow {

class Image {
 public:
  Image() = default;
  Image(int width, int height, int channels = 3, float fill = 0.0f);

  int width() const { return width_; }
  int height() const { return height_; }
  int channels() const { return channels_; }
  std::size_t size() const { return data_.size(); }
  bool empty() const { return data_.empty(); }

  float& at(int x, int y, int c = 0) { return data_[index(x, y, c)]; }
  float at(int x, int y, int c = 0) const { return data_[index(x, y, c)]; }
  float* data() { return data_.data(); }
  const float* data() const { return data_.data(); }
  const std::vector<float>& values() const { return data_; }
  std::vector<float>& values() { return data_; }

  bool same_shape(const Image& o) const {
    return width_ == o.width_ && height_ == o.height_ && channels_ == o.channels_;
  }

 private:
  std::size_t index(int x, int y, int c) const {
    return (static_cast<std::size_t>(y) * static_cast<std::size_t>(width_) + static_cast<std::size_t>(x)) *
               static_cast<std::size_t>(channels_) + static_cast<std::size_t>(c);
  }
  int width_ = 0, height_ = 0, channels_ = 0;
  std::vector<float> data_;
};

// Encodings (in memory, so that callers can write them atomically).
// PNG: values are clamped to [0, 1] and quantised to 8 bits; no transfer curve is applied.
std::string encode_png(const Image& image);
// PFM: 1 or 3 channels, little-endian, rows bottom-to-top as the format requires.
std::string encode_pfm(const Image& image);
// Throws std::runtime_error naming the file on a malformed PFM.
Image read_pfm(const std::filesystem::path& path);

}  // namespace lumiflow
