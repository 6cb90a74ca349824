// The parameters of a simulation driver's animation (spec outputs.animations): how many
// evenly spaced frames over the run and how fast they play. 0 frames (the default) writes no
// video, so a spec sets animation_frames in its full scale's params only.
//
// Frame k of n lies at the fraction k / (n − 1) of the run: the first at its start (time 0,
// or the first step), the last at its end.
#pragma once
#include <algorithm>
#include <cmath>
#include <string>
#include <vector>

#include "core/param_reader.h"

namespace lumiflow::harness {

constexpr ParamDoc kAnimationDocs[] = {
    {"animation_frames", "", "frames of the video <case>/motion.mp4 (spec outputs.animations), evenly spaced from the "
                             "start to the end of the run, each drawn as the still frames are; 0: no video"},
    {"animation_fps", "1/s", "frames per second of that video"},
};

struct AnimationParams {
  static constexpr int kMaxFrames = 3600;  // two minutes at 30 frames per second
  int frames = 0;  // key animation_frames
  int fps = 30;    // key animation_fps

  void read(ParamReader& r) {
    r.document(kAnimationDocs);
    r.get_in("animation_frames", frames, 0, kMaxFrames).get_in("animation_fps", fps, 1, 240);
  }
  bool active() const { return frames > 0; }

  // The frames' times over [0, t_end], ascending.
  std::vector<double> times(double t_end) const {
    std::vector<double> t(static_cast<std::size_t>(frames));
    for (int k = 0; k < frames; ++k) t[static_cast<std::size_t>(k)] = frames == 1 ? t_end : t_end * k / (frames - 1);
    return t;
  }
  // The frames' steps over 1..steps, ascending and distinct when frames <= steps.
  std::vector<int> steps(int steps) const {
    std::vector<int> s(static_cast<std::size_t>(frames));
    for (int k = 0; k < frames; ++k)
      s[static_cast<std::size_t>(k)] =
          frames == 1 ? steps : 1 + static_cast<int>(std::lround(static_cast<double>(k) * (steps - 1) / (frames - 1)));
    return s;
  }

  // What the case holds while it writes the video: one frame as float RGB and as 8-bit RGB
  // (enlarged to at least 256 pixels a side), the frames are not kept. ffmpeg's own memory
  // (about 60 frames of 4:2:0 in x264's look-ahead) is its process's, not the case's.
  void estimate_memory(const ParamReader& r, double frame_pixels) const {
    if (!active()) return;
    const double video_pixels = std::max(frame_pixels, 256.0 * 256.0);
    r.estimate_memory("animation_frames", 12.0 * frame_pixels + 3.0 * video_pixels,
                      "for one animation frame (" + std::to_string(frames) + " frames, streamed to ffmpeg)");
  }
};

}  // namespace lumiflow::harness
