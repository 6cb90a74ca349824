// The animation outputs of one case (spec outputs.animations): every frame a driver hands over
// (CaseOutputs::animation_frame) is converted to 8-bit RGB and streamed at once to a
// VideoEncoder (video_encoder.h) of `<dir>/<name>.mp4`, so a case keeps no frame in memory.
//
// A frame is converted as its PNG still is (clamped to [0, 1], rounded to 8 bits), enlarged by
// the smallest whole factor that makes its longer side at least kMinVideoSide pixels (a 2D
// smoke grid has one pixel per cell), its last column and row repeated to even sizes (4:2:0).
#pragma once
#include <filesystem>
#include <map>
#include <memory>
#include <string>
#include <vector>

#include "core/image.h"
#include "core/param_reader.h"
#include "harness/solver.h"
#include "harness/video/video_encoder.h"

namespace lumiflow::harness {

constexpr int kMinVideoSide = 256;

// The frame as the video shows it: 8-bit RGB rows (top to bottom), enlarged and padded as
// above; `width` and `height` receive its size. A one-channel image is grey.
std::vector<std::uint8_t> video_pixels(const Image& frame, int& width, int& height);

class AnimationWriter final : public AnimationSink {
 public:
  // `declared`: the spec's animation names; `what`: the case, for messages ("experiment
  // dambreak2d, case seed"); `program`: the encoder (ffmpeg).
  AnimationWriter(std::filesystem::path dir, std::vector<std::string> declared, std::string what,
                  std::string program = "ffmpeg");
  void frame(const std::string& name, const Image& frame, double time, const AnimationStyle& style) override;
  // Ends every video and puts it in place; returns their file names. Throws VideoError.
  std::vector<std::string> finish();
  // name -> {file, frames, fps, width, height, duration_s, t_first, t_last, view}, for the manifest.
  Json manifest() const;
  bool has(const std::string& name) const { return videos_.count(name) > 0; }

 private:
  struct Video {
    std::unique_ptr<VideoEncoder> encoder;
    AnimationStyle style;
    double t_first = 0, t_last = 0;
  };
  std::filesystem::path dir_;
  std::vector<std::string> declared_;
  std::string what_;
  std::string program_;
  std::map<std::string, Video> videos_;
};

}  // namespace lumiflow::harness
