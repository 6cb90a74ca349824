// The video encoder (harness/video/) on synthetic frames, read back by ffprobe: frame count,
// size, duration and codec; the same frames give the same bytes; a missing or failing encoder
// is a clear error that leaves no file that looks complete. ffmpeg and ffprobe come from
// scripts/install-deps.sh (the test script runs it first); without them these tests fail.
#include <gtest/gtest.h>
#include <sys/wait.h>
#include <unistd.h>

#include <array>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>

#include "core/read_file.h"
#include "harness/video/animation_writer.h"
#include "harness/video/video_encoder.h"

namespace lumiflow::harness {
namespace {

namespace fs = std::filesystem;

fs::path scratch(const std::string& name) {
  const fs::path d = fs::temp_directory_path() / ("lumiflow_video_" + name + "_" + std::to_string(::getpid()));
  fs::remove_all(d);
  fs::create_directories(d);
  return d;
}

std::string run_command(const std::string& cmd) {
  FILE* pipe = ::popen((cmd + " 2>&1").c_str(), "r");
  std::string out;
  std::array<char, 4096> buf{};
  while (pipe && std::fgets(buf.data(), buf.size(), pipe)) out += buf.data();
  if (pipe) ::pclose(pipe);
  return out;
}

// ffprobe's view of the video stream: "codec,width,height,pix_fmt,frames,duration".
std::string probe(const fs::path& file) {
  EXPECT_TRUE(program_available("ffprobe")) << "ffprobe is missing: run scripts/install-deps.sh (Debian package ffmpeg)";
  std::string out = run_command("ffprobe -v error -count_frames -select_streams v:0 -show_entries "
                                "stream=codec_name,width,height,pix_fmt,nb_read_frames,duration -of "
                                "csv=p=0:nk=1 '" + file.string() + "'");
  while (!out.empty() && (out.back() == '\n' || out.back() == '\r')) out.pop_back();
  return out;
}

// Frame k: a moving bright square on a colour ramp, so that every frame differs.
std::vector<std::uint8_t> synthetic_frame(int w, int h, int k) {
  std::vector<std::uint8_t> rgb(3 * static_cast<std::size_t>(w * h));
  for (int y = 0; y < h; ++y)
    for (int x = 0; x < w; ++x) {
      const std::size_t i = 3 * static_cast<std::size_t>(y * w + x);
      const bool square = x >= 4 * k && x < 4 * k + 12 && y >= 10 && y < 22;
      rgb[i] = static_cast<std::uint8_t>(square ? 255 : 4 * x);
      rgb[i + 1] = static_cast<std::uint8_t>(square ? 255 : 5 * y);
      rgb[i + 2] = static_cast<std::uint8_t>(square ? 255 : 20 * k);
    }
  return rgb;
}

fs::path encode(const fs::path& file, int frames, int fps = 25, int w = 64, int h = 48) {
  VideoEncoder enc(file, VideoFormat{w, h, fps});
  for (int k = 0; k < frames; ++k) {
    const auto rgb = synthetic_frame(w, h, k);
    enc.add_frame(rgb.data(), rgb.size());
  }
  enc.finish();
  return file;
}

bool file_exists(const fs::path& p) {
  std::error_code ec;
  return fs::exists(p, ec);
}

// A stand-in encoder: a shell script that does `body`.
std::string fake_encoder(const fs::path& dir, const std::string& body) {
  const fs::path script = dir / "fake-ffmpeg";
  std::ofstream(script) << "#!/bin/sh\n" << body << "\n";
  fs::permissions(script, fs::perms::owner_all);
  return script.string();
}

TEST(VideoEncoder, FfprobeReadsBackFrameCountSizeAndDuration) {
  ASSERT_TRUE(program_available("ffmpeg")) << "ffmpeg is missing: run scripts/install-deps.sh";
  const fs::path d = scratch("probe");
  const fs::path file = encode(d / "motion.mp4", 10);
  EXPECT_EQ(probe(file), "h264,64,48,yuv420p,0.400000,10");
  EXPECT_FALSE(file_exists(d / "motion.mp4.part"));
  EXPECT_FALSE(file_exists(d / "motion.mp4.log"));
  // faststart: the index (moov) precedes the frames (mdat), so a browser plays at once.
  const std::string bytes = read_file(file);
  ASSERT_NE(bytes.find("moov"), std::string::npos);
  EXPECT_LT(bytes.find("moov"), bytes.find("mdat"));
  // No encoder version or options in the file (x264's SEI is removed).
  EXPECT_EQ(bytes.find("x264 - core"), std::string::npos);
  fs::remove_all(d);
}

TEST(VideoEncoder, TheSameFramesGiveTheSameBytes) {
  const fs::path d = scratch("same");
  const std::string a = read_file(encode(d / "a.mp4", 12, 30));
  const std::string b = read_file(encode(d / "b.mp4", 12, 30));
  ASSERT_FALSE(a.empty());
  EXPECT_TRUE(a == b) << "two encodings of the same frames differ (" << a.size() << " and " << b.size() << " bytes)";
  // And different frames give different bytes (the comparison can fail).
  const std::string c = read_file(encode(d / "c.mp4", 11, 30));
  EXPECT_FALSE(a == c);
  fs::remove_all(d);
}

TEST(VideoEncoder, AMissingEncoderIsAClearErrorAndNoFile) {
  const fs::path d = scratch("missing");
  try {
    VideoEncoder enc(d / "motion.mp4", VideoFormat{64, 48, 30}, (d / "no-such-ffmpeg").string());
    FAIL() << "a missing encoder was started";
  } catch (const VideoError& e) {
    const std::string what = e.what();
    EXPECT_NE(what.find("not installed"), std::string::npos) << what;
    EXPECT_NE(what.find("scripts/install-deps.sh"), std::string::npos) << what;
    EXPECT_NE(what.find("motion.mp4"), std::string::npos) << what;
  }
  EXPECT_TRUE(fs::is_empty(d));
  fs::remove_all(d);
}

TEST(VideoEncoder, AFailingEncoderIsAClearErrorAndLeavesNoFile) {
  const fs::path d = scratch("failing");
  // Writes a plausible start of a file where it was told to, complains and exits with 3.
  const std::string program = fake_encoder(d, "for a; do out=$a; done\nprintf 'half a video' > \"$out\"\n"
                                              "cat > /dev/null\necho 'Conversion failed: disk on fire' >&2\nexit 3");
  VideoEncoder enc(d / "motion.mp4", VideoFormat{64, 48, 30}, program);
  const auto rgb = synthetic_frame(64, 48, 0);
  enc.add_frame(rgb.data(), rgb.size());
  try {
    enc.finish();
    FAIL() << "a failing encoder's video was accepted";
  } catch (const VideoError& e) {
    const std::string what = e.what();
    EXPECT_NE(what.find("exit status 3"), std::string::npos) << what;
    EXPECT_NE(what.find("disk on fire"), std::string::npos) << what;
  }
  EXPECT_FALSE(file_exists(d / "motion.mp4"));
  EXPECT_FALSE(file_exists(d / "motion.mp4.part"));
  EXPECT_FALSE(file_exists(d / "motion.mp4.log"));
  fs::remove_all(d);
}

TEST(VideoEncoder, AnEncoderThatStopsReadingFailsTheFrameNotTheProgram) {
  const fs::path d = scratch("stops");
  const std::string program = fake_encoder(d, "exit 1");  // reads nothing: the writes get EPIPE, not SIGPIPE
  VideoEncoder enc(d / "motion.mp4", VideoFormat{512, 512, 30}, program);
  const auto rgb = synthetic_frame(512, 512, 0);
  bool failed = false;
  try {
    for (int k = 0; k < 50; ++k) enc.add_frame(rgb.data(), rgb.size());
    enc.finish();
  } catch (const VideoError& e) {
    failed = true;
    EXPECT_NE(std::string(e.what()).find("exit status 1"), std::string::npos) << e.what();
  }
  EXPECT_TRUE(failed);
  EXPECT_FALSE(file_exists(d / "motion.mp4"));
  EXPECT_FALSE(file_exists(d / "motion.mp4.part"));
  fs::remove_all(d);
}

TEST(VideoEncoder, AnEncoderDestroyedBeforeFinishLeavesNothing) {
  const fs::path d = scratch("abandoned");
  {
    VideoEncoder enc(d / "motion.mp4", VideoFormat{64, 48, 30});
    const auto rgb = synthetic_frame(64, 48, 0);
    enc.add_frame(rgb.data(), rgb.size());
  }  // as when the case fails mid-run
  EXPECT_TRUE(fs::is_empty(d));
  fs::remove_all(d);
}

TEST(VideoEncoder, BadFormatsAndFramesAreRefused) {
  const fs::path d = scratch("bad");
  EXPECT_THROW(VideoEncoder(d / "a.mp4", VideoFormat{63, 48, 30}), VideoError);   // odd width
  EXPECT_THROW(VideoEncoder(d / "a.mp4", VideoFormat{64, 0, 30}), VideoError);    // no height
  EXPECT_THROW(VideoEncoder(d / "a.mp4", VideoFormat{64, 48, 0}), VideoError);    // no frame rate
  {
    VideoEncoder enc(d / "b.mp4", VideoFormat{64, 48, 30});
    const auto rgb = synthetic_frame(64, 40, 0);
    EXPECT_THROW(enc.add_frame(rgb.data(), rgb.size()), VideoError);  // the wrong size
  }
  {
    VideoEncoder enc(d / "c.mp4", VideoFormat{64, 48, 30});
    EXPECT_THROW(enc.finish(), VideoError);  // no frame
  }
  EXPECT_TRUE(fs::is_empty(d));
  fs::remove_all(d);
}

TEST(VideoPixels, SmallFramesAreEnlargedByAWholeFactorAndPaddedToEvenSizes) {
  Image grey(3, 5, 1);
  for (int y = 0; y < 5; ++y)
    for (int x = 0; x < 3; ++x) grey.at(x, y) = 0.1f * static_cast<float>(x + 3 * y);
  grey.at(2, 4) = 7.0f;  // clamped to 1, as in the PNG stills
  int w = 0, h = 0;
  const auto px = video_pixels(grey, w, h);
  const int k = (kMinVideoSide + 4) / 5;  // 52: the longer side 5 → 260
  EXPECT_EQ(h, 5 * k);
  EXPECT_EQ(w, 3 * k);  // 156, even already
  ASSERT_EQ(px.size(), 3u * static_cast<std::size_t>(w * h));
  auto at = [&](int x, int y, int c) { return px[3 * static_cast<std::size_t>(y * w + x) + static_cast<std::size_t>(c)]; };
  EXPECT_EQ(at(k, 2 * k, 1), std::lround(0.1f * 7 * 255.0f));  // pixel (1, 2)
  EXPECT_EQ(at(w - 1, h - 1, 2), 255);
  Image odd(301, 257, 3, 0.5f);
  video_pixels(odd, w, h);
  EXPECT_EQ(w, 302);  // the last column repeated
  EXPECT_EQ(h, 258);
}

TEST(AnimationWriter, AFrameOfAnUndeclaredAnimationIsAnError) {
  const fs::path d = scratch("undeclared");
  AnimationWriter writer(d, {"motion"}, "experiment x, case y");
  EXPECT_THROW(writer.frame("other", Image(16, 16, 3, 0.5f), 0.0, AnimationStyle{30, "a view"}), std::logic_error);
  writer.frame("motion", Image(16, 16, 3, 0.5f), 0.0, AnimationStyle{30, "a view"});
  try {
    writer.frame("motion", Image(20, 16, 3, 0.5f), 0.1, AnimationStyle{30, "a view"});
    FAIL() << "a frame of another size was accepted";
  } catch (const VideoError& e) {
    EXPECT_NE(std::string(e.what()).find("experiment x, case y"), std::string::npos) << e.what();
  }
  const auto files = writer.finish();
  ASSERT_EQ(files.size(), 1u);
  EXPECT_EQ(files[0], "motion.mp4");
  const Json m = writer.manifest();
  EXPECT_EQ(m["motion"]["frames"], 1);
  EXPECT_EQ(m["motion"]["width"], 256);
  EXPECT_EQ(m["motion"]["view"], "a view");
  fs::remove_all(d);
}

}  // namespace
}  // namespace lumiflow::harness
