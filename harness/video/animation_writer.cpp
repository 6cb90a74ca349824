#include "harness/video/animation_writer.h"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>

namespace lumiflow::harness {

std::vector<std::uint8_t> video_pixels(const Image& frame, int& width, int& height) {
  if (frame.empty() || (frame.channels() != 1 && frame.channels() != 3))
    throw VideoError(fmt::format("an animation frame must be a 1- or 3-channel image, got {}×{}×{}", frame.width(),
                                 frame.height(), frame.channels()));
  const int longest = std::max(frame.width(), frame.height());
  const int k = longest >= kMinVideoSide ? 1 : (kMinVideoSide + longest - 1) / longest;
  const int w = frame.width() * k, h = frame.height() * k;
  width = w + w % 2;
  height = h + h % 2;
  std::vector<std::uint8_t> out(3 * static_cast<std::size_t>(width) * static_cast<std::size_t>(height));
  for (int y = 0; y < height; ++y) {
    const int sy = std::min(y, h - 1) / k;
    for (int x = 0; x < width; ++x) {
      const int sx = std::min(x, w - 1) / k;
      for (int c = 0; c < 3; ++c) {
        const float v = frame.at(sx, sy, frame.channels() == 1 ? 0 : c);
        const float clamped = std::isfinite(v) ? std::clamp(v, 0.0f, 1.0f) : 0.0f;
        out[3 * (static_cast<std::size_t>(y) * static_cast<std::size_t>(width) + static_cast<std::size_t>(x)) +
            static_cast<std::size_t>(c)] = static_cast<std::uint8_t>(std::lround(clamped * 255.0f));
      }
    }
  }
  return out;
}

AnimationWriter::AnimationWriter(std::filesystem::path dir, std::vector<std::string> declared, std::string what,
                                 std::string program)
    : dir_(std::move(dir)), declared_(std::move(declared)), what_(std::move(what)), program_(std::move(program)) {}

void AnimationWriter::frame(const std::string& name, const Image& image, double time, const AnimationStyle& style) {
  if (std::find(declared_.begin(), declared_.end(), name) == declared_.end())
    throw std::logic_error(fmt::format("{}: a frame of animation '{}', which the spec does not ask for "
                                       "(a driver asks CaseContext::wants_animation first)",
                                       what_, name));
  int width = 0, height = 0;
  const std::vector<std::uint8_t> pixels = video_pixels(image, width, height);
  auto it = videos_.find(name);
  if (it == videos_.end()) {
    Video v;
    try {
      v.encoder = std::make_unique<VideoEncoder>(dir_ / (name + ".mp4"), VideoFormat{width, height, style.fps}, program_);
    } catch (const VideoError& e) {
      throw VideoError(fmt::format("{}, animation output '{}' (outputs.animations): {}", what_, name, e.what()));
    }
    v.style = style;
    v.t_first = time;
    it = videos_.emplace(name, std::move(v)).first;
  }
  Video& v = it->second;
  const VideoFormat& f = v.encoder->format();
  if (width != f.width || height != f.height || style.fps != f.fps)
    throw VideoError(fmt::format("{}, animation '{}': frame {} is {}×{} at {} frames/s, the first was {}×{} at {}", what_,
                                 name, v.encoder->frames() + 1, width, height, style.fps, f.width, f.height, f.fps));
  try {
    v.encoder->add_frame(pixels.data(), pixels.size());
  } catch (const VideoError& e) {
    throw VideoError(fmt::format("{}, animation output '{}': {}", what_, name, e.what()));
  }
  v.t_last = time;
}

std::vector<std::string> AnimationWriter::finish() {
  std::vector<std::string> files;
  for (auto& [name, v] : videos_) {
    try {
      v.encoder->finish();
    } catch (const VideoError& e) {
      throw VideoError(fmt::format("{}, animation output '{}': {}", what_, name, e.what()));
    }
    files.push_back(v.encoder->file().filename().string());
  }
  return files;
}

Json AnimationWriter::manifest() const {
  Json out = Json::object();
  for (const auto& [name, v] : videos_) {
    const VideoFormat& f = v.encoder->format();
    out[name] = {{"file", v.encoder->file().filename().string()},
                 {"frames", v.encoder->frames()},
                 {"fps", f.fps},
                 {"width", f.width},
                 {"height", f.height},
                 {"duration_s", static_cast<double>(v.encoder->frames()) / f.fps},
                 {"t_first", v.t_first},
                 {"t_last", v.t_last},
                 {"view", v.style.view}};
  }
  return out;
}

}  // namespace lumiflow::harness
