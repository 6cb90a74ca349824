#include "harness/video/video_encoder.h"

#include <fcntl.h>
#include <fmt/format.h>
#include <signal.h>
#include <spawn.h>
#include <sys/socket.h>
#include <sys/stat.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cerrno>
#include <cstdlib>
#include <cstring>
#include <fstream>
#include <sstream>

extern char** environ;

namespace lumiflow::harness {

namespace fs = std::filesystem;

std::vector<std::string> ffmpeg_arguments(const VideoFormat& f, const fs::path& output) {
  return {
      "-hide_banner", "-nostats", "-loglevel", "error",
      // The input: raw frames on standard input.
      "-f", "rawvideo", "-pix_fmt", "rgb24", "-s", fmt::format("{}x{}", f.width, f.height),
      "-framerate", std::to_string(f.fps), "-i", "pipe:0", "-an",
      // RGB to limited-range BT.709 4:2:0 by swscale's exact C paths, tagged so that players
      // convert back with the same matrix; the frames' values are sRGB display values.
      "-vf", "scale=out_color_matrix=bt709:out_range=tv:flags=bicubic+accurate_rnd+full_chroma_int+bitexact",
      "-pix_fmt", "yuv420p", "-colorspace", "bt709", "-color_primaries", "bt709", "-color_trc", "iec61966-2-1",
      "-color_range", "tv",
      // H.264 with one thread (x264's frame threads change the bits), key frames every 2 s.
      "-c:v", "libx264", "-preset", "medium", "-crf", "20", "-threads", "1", "-g", std::to_string(2 * f.fps),
      "-bsf:v", "filter_units=remove_types=6",  // x264's SEI: its version and options
      // No timestamps, versions or tags in the container; the index first.
      "-fflags", "+bitexact", "-flags:v", "+bitexact", "-map_metadata", "-1", "-map_chapters", "-1",
      "-movflags", "+faststart", "-f", "mp4", "-y", output.string()};
}

bool program_available(const std::string& program) {
  if (program.find('/') != std::string::npos) return ::access(program.c_str(), X_OK) == 0;
  const char* path = std::getenv("PATH");
  std::stringstream dirs(path ? path : "/usr/bin:/bin");
  for (std::string dir; std::getline(dirs, dir, ':');) {
    const fs::path candidate = fs::path(dir.empty() ? "." : dir) / program;
    struct stat st{};
    if (::stat(candidate.c_str(), &st) == 0 && S_ISREG(st.st_mode) && ::access(candidate.c_str(), X_OK) == 0) return true;
  }
  return false;
}

namespace {

// The last lines of the encoder's log, for an error message.
std::string log_tail(const fs::path& log) {
  std::ifstream in(log);
  std::string text((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  while (!text.empty() && (text.back() == '\n' || text.back() == '\r')) text.pop_back();
  if (text.size() > 1500) text = "..." + text.substr(text.size() - 1500);
  return text;
}

}  // namespace

VideoEncoder::VideoEncoder(fs::path file, VideoFormat format, std::string program)
    : file_(std::move(file)), format_(format), program_(std::move(program)) {
  if (format_.width <= 0 || format_.height <= 0 || format_.width % 2 || format_.height % 2)
    throw VideoError(fmt::format("{}: expected a frame size of even, positive width and height (4:2:0 video), got {}×{}",
                                 file_.string(), format_.width, format_.height));
  if (format_.width > 8192 || format_.height > 8192)
    throw VideoError(fmt::format("{}: expected a frame of at most 8192×8192 pixels, got {}×{}", file_.string(),
                                 format_.width, format_.height));
  if (format_.fps < 1 || format_.fps > 240)
    throw VideoError(fmt::format("{}: expected 1 to 240 frames per second, got {}", file_.string(), format_.fps));
  if (!program_available(program_))
    throw VideoError(fmt::format("{}: the video encoder {} is not installed (not found on PATH); install it with "
                                 "scripts/install-deps.sh (Debian package ffmpeg)",
                                 file_.string(), program_));
  std::error_code ec;
  fs::remove(file_, ec);
  fs::remove(partial(), ec);

  int sv[2];
  if (::socketpair(AF_UNIX, SOCK_STREAM | SOCK_CLOEXEC, 0, sv) != 0)
    throw VideoError(fmt::format("{}: cannot make the encoder's input ({})", file_.string(), std::strerror(errno)));
  std::vector<std::string> args = ffmpeg_arguments(format_, partial());
  args.insert(args.begin(), program_);
  std::vector<char*> argv;
  for (auto& a : args) argv.push_back(a.data());
  argv.push_back(nullptr);
  posix_spawn_file_actions_t actions;
  posix_spawn_file_actions_init(&actions);
  posix_spawn_file_actions_adddup2(&actions, sv[1], 0);
  posix_spawn_file_actions_addopen(&actions, 1, "/dev/null", O_WRONLY, 0);
  posix_spawn_file_actions_addopen(&actions, 2, log_file().c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
  const int err = ::posix_spawnp(&pid_, program_.c_str(), &actions, nullptr, argv.data(), environ);
  posix_spawn_file_actions_destroy(&actions);
  ::close(sv[1]);
  if (err != 0) {
    ::close(sv[0]);
    pid_ = -1;
    fs::remove(log_file(), ec);
    throw VideoError(fmt::format("{}: cannot start the video encoder {} ({}); install it with scripts/install-deps.sh",
                                 file_.string(), program_, std::strerror(err)));
  }
  socket_ = sv[0];
}

VideoEncoder::~VideoEncoder() {
  if (!finished_) abandon();
}

fs::path VideoEncoder::partial() const { return fs::path(file_.string() + ".part"); }
fs::path VideoEncoder::log_file() const { return fs::path(file_.string() + ".log"); }

void VideoEncoder::abandon() noexcept {
  if (socket_ >= 0) ::close(socket_);
  socket_ = -1;
  if (pid_ > 0) {
    ::kill(pid_, SIGKILL);
    int status = 0;
    while (::waitpid(pid_, &status, 0) < 0 && errno == EINTR) {
    }
  }
  pid_ = -1;
  finished_ = true;
  std::error_code ec;
  fs::remove(partial(), ec);
  fs::remove(log_file(), ec);
}

void VideoEncoder::fail(const std::string& what) {
  std::string why = what;
  if (socket_ >= 0) ::close(socket_);
  socket_ = -1;
  if (pid_ > 0) {
    const std::string exit = wait_for_exit();
    if (!exit.empty()) why += "; " + exit;
  }
  abandon();
  throw VideoError(fmt::format("{}: {}", file_.string(), why));
}

std::string VideoEncoder::wait_for_exit() {
  int status = 0;
  pid_t r;
  while ((r = ::waitpid(pid_, &status, 0)) < 0 && errno == EINTR) {
  }
  pid_ = -1;
  if (r < 0) return fmt::format("cannot wait for the encoder ({})", std::strerror(errno));
  if (WIFEXITED(status) && WEXITSTATUS(status) == 0) return "";
  const std::string how = WIFEXITED(status) ? fmt::format("exit status {}", WEXITSTATUS(status))
                                            : fmt::format("killed by signal {}", WIFSIGNALED(status) ? WTERMSIG(status) : 0);
  const std::string log = log_tail(log_file());
  return fmt::format("the video encoder {} failed ({}){}", program_, how, log.empty() ? "" : ": " + log);
}

void VideoEncoder::add_frame(const std::uint8_t* rgb, std::size_t bytes) {
  if (finished_) throw VideoError(file_.string() + ": a frame after the video was finished");
  const std::size_t expected = 3 * static_cast<std::size_t>(format_.width) * static_cast<std::size_t>(format_.height);
  if (bytes != expected)
    fail(fmt::format("expected a frame of {}×{}×3 = {} bytes, got {}", format_.width, format_.height, expected, bytes));
  std::size_t sent = 0;
  while (sent < bytes) {
    // MSG_NOSIGNAL: an encoder that died gives EPIPE here, not a SIGPIPE that ends the program.
    const ssize_t n = ::send(socket_, rgb + sent, bytes - sent, MSG_NOSIGNAL);
    if (n < 0 && errno == EINTR) continue;
    if (n <= 0) fail(fmt::format("the encoder stopped reading at frame {}", frames_ + 1));
    sent += static_cast<std::size_t>(n);
  }
  ++frames_;
}

void VideoEncoder::finish() {
  if (finished_) return;
  if (frames_ == 0) fail("expected at least one frame");
  ::shutdown(socket_, SHUT_WR);
  ::close(socket_);
  socket_ = -1;
  if (const std::string exit = wait_for_exit(); !exit.empty()) fail(exit);
  std::error_code ec;
  if (!fs::is_regular_file(partial(), ec) || fs::file_size(partial(), ec) == 0)
    fail(fmt::format("the video encoder {} exited with status 0 but wrote no video", program_));
  fs::rename(partial(), file_, ec);
  if (ec) fail(fmt::format("cannot move the video into place ({})", ec.message()));
  fs::remove(log_file(), ec);
  finished_ = true;
}

}  // namespace lumiflow::harness
