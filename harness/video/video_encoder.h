// A video file from RGB frames, encoded by Debian's ffmpeg: H.264 (libx264, yuv420p, BT.709)
// in an MP4 whose index comes first (faststart), so a browser starts playing before the file
// has arrived. Frames are streamed to the ffmpeg process one at a time through a socket, so
// that no frame is kept once it is sent.
//
// The same frames give the same bytes: one encoder thread, bit-exact flags, no metadata, and
// x264's informational SEI (which carries its version and options) removed from the stream.
//
// ffmpeg writes `<file>.part`; only finish(), after ffmpeg exited with status 0, renames it to
// `file`. A failure (ffmpeg missing, exiting with an error, killed) throws VideoError and
// leaves neither file, as does an encoder destroyed before finish().
#pragma once
#include <sys/types.h>

#include <cstddef>
#include <cstdint>
#include <filesystem>
#include <stdexcept>
#include <string>
#include <vector>

namespace lumiflow::harness {

class VideoError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

struct VideoFormat {
  int width = 0;   // even, > 0
  int height = 0;  // even, > 0
  int fps = 30;    // frames per second, 1 to 240
};

// The command line that encodes raw rgb24 frames of `format` from standard input into `output`.
std::vector<std::string> ffmpeg_arguments(const VideoFormat& format, const std::filesystem::path& output);

// Whether `program` (a name looked up on PATH, or a path) exists and is executable.
bool program_available(const std::string& program);

class VideoEncoder {
 public:
  // Starts `program` (ffmpeg) writing `file` in `format`. Throws VideoError when the format is
  // not encodable (odd or non-positive sizes) or the program cannot be started.
  VideoEncoder(std::filesystem::path file, VideoFormat format, std::string program = "ffmpeg");
  VideoEncoder(const VideoEncoder&) = delete;
  VideoEncoder& operator=(const VideoEncoder&) = delete;
  ~VideoEncoder();

  // One frame: width × height × 3 bytes, rows top to bottom, RGB. Throws VideoError when the
  // size is wrong or the encoder has stopped (its message and exit status in the error).
  void add_frame(const std::uint8_t* rgb, std::size_t bytes);
  // Ends the stream, waits for the encoder and puts the file in place. Throws VideoError when
  // the encoder failed or no frame was given.
  void finish();

  int frames() const { return frames_; }
  const VideoFormat& format() const { return format_; }
  const std::filesystem::path& file() const { return file_; }

 private:
  std::filesystem::path partial() const;
  std::filesystem::path log_file() const;
  // Waits for the process; "" when it exited with status 0, else what went wrong with the tail
  // of its log.
  std::string wait_for_exit();
  [[noreturn]] void fail(const std::string& what);
  void abandon() noexcept;

  std::filesystem::path file_;
  VideoFormat format_;
  std::string program_;
  int socket_ = -1;
  pid_t pid_ = -1;
  int frames_ = 0;
  bool finished_ = false;
};

}  // namespace lumiflow::harness
