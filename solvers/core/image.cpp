#include "core/image.h"

#include <algorithm>
#include <cmath>
#include <cstring>
#include <fstream>
#include <sstream>
#include <stdexcept>

#define STB_IMAGE_WRITE_IMPLEMENTATION
#define STBI_WRITE_NO_STDIO
#include <stb_image_write.h>

namespace lumiflow {

Image::Image(int width, int height, int channels, Uninitialized)
    : width_(width), height_(height), channels_(channels) {
  if (width < 0 || height < 0 || channels < 1 || channels > 4)
    throw std::invalid_argument("Image: bad shape");
  data_.resize(static_cast<std::size_t>(width) * static_cast<std::size_t>(height) * static_cast<std::size_t>(channels));
}

Image::Image(int width, int height, int channels, float fill) : Image(width, height, channels, Uninitialized{}) {
  std::fill(data_.begin(), data_.end(), fill);
}

namespace {
void append_to_string(void* context, void* data, int size) {
  static_cast<std::string*>(context)->append(static_cast<const char*>(data), static_cast<std::size_t>(size));
}
}  // namespace

std::string encode_png(const Image& image) {
  std::vector<unsigned char> bytes(image.size());
  for (std::size_t i = 0; i < image.size(); ++i) {
    const float v = std::isfinite(image.data()[i]) ? std::clamp(image.data()[i], 0.0f, 1.0f) : 0.0f;
    bytes[i] = static_cast<unsigned char>(std::lround(v * 255.0f));
  }
  std::string out;
  if (!stbi_write_png_to_func(append_to_string, &out, image.width(), image.height(), image.channels(),
                              bytes.data(), image.width() * image.channels()))
    throw std::runtime_error("PNG encoding failed");
  return out;
}

std::string encode_pfm(const Image& image) {
  if (image.channels() != 1 && image.channels() != 3)
    throw std::invalid_argument("PFM holds 1 or 3 channels");
  std::ostringstream header;
  header << (image.channels() == 3 ? "PF" : "Pf") << '\n'
         << image.width() << ' ' << image.height() << '\n'
         << "-1.0\n";  // negative scale: little-endian
  std::string out = header.str();
  const std::size_t row = static_cast<std::size_t>(image.width()) * static_cast<std::size_t>(image.channels());
  for (int y = image.height() - 1; y >= 0; --y)
    out.append(reinterpret_cast<const char*>(image.data() + static_cast<std::size_t>(y) * row),
               row * sizeof(float));
  return out;
}

Image read_pfm(const std::filesystem::path& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw std::runtime_error(path.string() + ": cannot open");
  std::string magic;
  int w = 0, h = 0;
  double scale = 0;
  in >> magic >> w >> h >> scale;
  in.get();
  if ((magic != "PF" && magic != "Pf") || w <= 0 || h <= 0 || scale >= 0)
    throw std::runtime_error(path.string() + ": not a little-endian PFM image");
  // The header's size is checked against the file before anything is allocated.
  const int channels = magic == "PF" ? 3 : 1;
  const double bytes_needed = double(w) * double(h) * channels * sizeof(float);
  std::error_code ec;
  const auto file_bytes = std::filesystem::file_size(path, ec);
  if (ec || bytes_needed > double(file_bytes))
    throw std::runtime_error(path.string() + ": the header's " + std::to_string(w) + "x" + std::to_string(h) +
                             " pixels do not fit the file's " + std::to_string(ec ? 0 : file_bytes) + " bytes");
  Image image(w, h, channels);
  const std::size_t row = static_cast<std::size_t>(w) * static_cast<std::size_t>(image.channels());
  for (int y = h - 1; y >= 0; --y) {
    in.read(reinterpret_cast<char*>(image.data() + static_cast<std::size_t>(y) * row),
            static_cast<std::streamsize>(row * sizeof(float)));
    if (!in) throw std::runtime_error(path.string() + ": truncated PFM data");
  }
  return image;
}

}  // namespace lumiflow
