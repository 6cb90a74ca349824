#include "core/image.h"

#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>


namespace lumiflow {
namespace {

namespace fs = std::filesystem;

TEST(Image, PfmRoundTripIsExact) {
  Image img(5, 3, 3);
  for (int y = 0; y < 3; ++y)
    for (int x = 0; x < 5; ++x)
      for (int c = 0; c < 3; ++c) img.at(x, y, c) = 0.1f * float(x) + 1.7f * float(y) - 0.3f * float(c) + 1e-7f;
  const fs::path p = fs::temp_directory_path() / "lumiflow_image_test.pfm";
  std::ofstream(p, std::ios::binary) << encode_pfm(img);
  const Image back = read_pfm(p);
  ASSERT_TRUE(back.same_shape(img));
  EXPECT_EQ(back.values(), img.values());  // bit-exact, rows in the right order
  fs::remove(p);
}

TEST(Image, PngHasSignature) {
  Image img(4, 4, 3, 0.5f);
  const std::string png = encode_png(img);
  ASSERT_GT(png.size(), 8u);
  EXPECT_EQ(png.substr(1, 3), "PNG");
}

TEST(Image, TruncatedPfmIsAnErrorNamingTheFile) {
  const fs::path p = fs::temp_directory_path() / "lumiflow_truncated.pfm";
  std::ofstream(p, std::ios::binary) << "PF\n4 4\n-1.0\nabc";
  try {
    read_pfm(p);
    FAIL();
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find(p.string()), std::string::npos);
  }
  fs::remove(p);
}

}  // namespace
}  // namespace lumiflow
