// The field outputs read back through the formats' own libraries (OpenEXR's InputFile,
// OpenVDB's io::Stream), value for value; VTK files are read back by meshio in
// tests/report/field_outputs_test.py.
#include <gtest/gtest.h>

#include <cstring>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <unistd.h>

#include "harness/fields/exr_file.h"
#include "harness/fields/vdb_file.h"
#include "harness/fields/vtk_file.h"

#ifdef LUMIFLOW_HAS_OPENEXR
#include <OpenEXR/ImfChannelList.h>
#include <OpenEXR/ImfFrameBuffer.h>
#include <OpenEXR/ImfHeader.h>
#include <OpenEXR/ImfInputFile.h>
#include <OpenEXR/ImfStringAttribute.h>
#endif
#ifdef LUMIFLOW_HAS_OPENVDB
#include <openvdb/io/Stream.h>
#include <openvdb/openvdb.h>
#endif

namespace lumiflow::harness {
namespace {

Image ramp(int w, int h, int channels, float scale) {
  Image img(w, h, channels);
  for (int y = 0; y < h; ++y)
    for (int x = 0; x < w; ++x)
      for (int c = 0; c < channels; ++c) img.at(x, y, c) = scale * static_cast<float>(1 + x + 10 * y + 100 * c) / 7.0f;
  return img;
}

#ifdef LUMIFLOW_HAS_OPENEXR
TEST(ExrOutput, EveryPixelChannelAndAttributeReadsBackExactly) {
  const Image mean = ramp(5, 3, 3, 1.0f), var = ramp(5, 3, 3, 1e-3f);
  const std::string bytes = encode_exr(mean, var, {{"integrator", "path"}, {"spp", "16"}, {"commit", "abc123"}});
  const auto file = std::filesystem::temp_directory_path() / ("lumiflow_exr_" + std::to_string(::getpid()) + ".exr");
  std::ofstream(file, std::ios::binary) << bytes;
  Imf::InputFile in(file.c_str());
  const Imath::Box2i dw = in.header().dataWindow();
  ASSERT_EQ(dw.max.x - dw.min.x + 1, 5);
  ASSERT_EQ(dw.max.y - dw.min.y + 1, 3);
  EXPECT_EQ(in.header().typedAttribute<Imf::StringAttribute>("integrator").value(), "path");
  EXPECT_EQ(in.header().typedAttribute<Imf::StringAttribute>("commit").value(), "abc123");
  const char* names[] = {"R", "G", "B", "var.R", "var.G", "var.B"};
  std::vector<float> read(6 * 15);
  Imf::FrameBuffer fb;
  for (int k = 0; k < 6; ++k) {
    ASSERT_NE(in.header().channels().findChannel(names[k]), nullptr) << names[k];
    fb.insert(names[k], Imf::Slice(Imf::FLOAT, reinterpret_cast<char*>(&read[static_cast<std::size_t>(k) * 15]),
                                   sizeof(float), 5 * sizeof(float)));
  }
  in.setFrameBuffer(fb);
  in.readPixels(dw.min.y, dw.max.y);
  for (int k = 0; k < 6; ++k)
    for (int y = 0; y < 3; ++y)
      for (int x = 0; x < 5; ++x) {
        const float expected = (k < 3 ? mean : var).at(x, y, k % 3);
        EXPECT_EQ(std::memcmp(&read[static_cast<std::size_t>(k * 15 + y * 5 + x)], &expected, sizeof(float)), 0)
            << names[k] << " at " << x << "," << y;
      }
  std::filesystem::remove(file);
}
#endif

TEST(ExrOutput, BadShapesAreRefused) {
  if (!exr_available()) GTEST_SKIP() << "built without OpenEXR";
  EXPECT_THROW(encode_exr(ramp(2, 2, 3, 1), ramp(3, 2, 3, 1), {}), std::runtime_error);
  EXPECT_THROW(encode_exr(ramp(2, 2, 2, 1), Image(), {}), std::runtime_error);
  EXPECT_THROW(encode_exr(Image(), Image(), {}), std::runtime_error);
}

#ifdef LUMIFLOW_HAS_OPENVDB
TEST(VdbOutput, GridsValuesAndTransformReadBackExactly) {
  GridFrame f;
  f.time = 0.25;
  f.cells = {3, 2, 4};
  f.cell_size = 0.5;
  f.origin = {1.0, -2.0, 0.0};
  std::vector<float> density(f.count()), velocity(3 * f.count());
  for (std::size_t c = 0; c < f.count(); ++c) {
    density[c] = c % 5 == 0 ? 0.0f : 0.1f * static_cast<float>(c);  // some zeros: inactive background
    for (int k = 0; k < 3; ++k) velocity[3 * c + static_cast<std::size_t>(k)] = static_cast<float>(c) - 1.5f * static_cast<float>(k);
  }
  f.scalars = {{"density", density}};
  f.vectors = {{"velocity", velocity}};
  std::istringstream in(encode_vdb(f), std::ios::binary);
  openvdb::initialize();
  const openvdb::GridPtrVecPtr grids = openvdb::io::Stream(in).getGrids();
  ASSERT_EQ(grids->size(), 2u);
  const auto d = openvdb::gridPtrCast<openvdb::FloatGrid>((*grids)[0]);
  const auto v = openvdb::gridPtrCast<openvdb::Vec3SGrid>((*grids)[1]);
  ASSERT_TRUE(d && v);
  EXPECT_EQ(d->getName(), "density");
  EXPECT_EQ(d->metaValue<double>("time"), 0.25);
  EXPECT_EQ(d->voxelSize(), openvdb::Vec3d(0.5));
  // Voxel (0, 0, 0) is the centre of the first cell.
  EXPECT_EQ(d->indexToWorld(openvdb::Coord(0, 0, 0)), openvdb::Vec3d(1.25, -1.75, 0.25));
  std::size_t c = 0;
  for (int k = 0; k < 4; ++k)
    for (int j = 0; j < 2; ++j)
      for (int i = 0; i < 3; ++i, ++c) {
        EXPECT_EQ(d->tree().getValue(openvdb::Coord(i, j, k)), density[c]);
        const openvdb::Vec3s w = v->tree().getValue(openvdb::Coord(i, j, k));
        for (int a = 0; a < 3; ++a) EXPECT_EQ(w[a], velocity[3 * c + static_cast<std::size_t>(a)]);
      }
  EXPECT_EQ(d->activeVoxelCount(), static_cast<openvdb::Index64>(f.count() - (f.count() + 4) / 5));
}

// The same grids give the same bytes (OpenVDB's random file UUID is replaced by one derived
// from the content), other grids another identifier, and OpenVDB still reads the file.
TEST(VdbOutput, TheSameGridsGiveTheSameBytes) {
  GridFrame f;
  f.cells = {2, 2, 2};
  f.cell_size = 1.0;
  f.scalars = {{"density", std::vector<float>{0, 1, 2, 3, 4, 5, 6, 7}}};
  const std::string first = encode_vdb(f), second = encode_vdb(f);
  EXPECT_EQ(first, second);
  f.scalars[0].second[3] = 30.0f;
  const std::string other = encode_vdb(f);
  ASSERT_GT(other.size(), 57u);
  EXPECT_NE(other.substr(21, 36), first.substr(21, 36));
  std::istringstream in(other, std::ios::binary);
  openvdb::initialize();
  const openvdb::GridPtrVecPtr grids = openvdb::io::Stream(in).getGrids();
  ASSERT_EQ(grids->size(), 1u);
  EXPECT_EQ(openvdb::gridPtrCast<openvdb::FloatGrid>((*grids)[0])->tree().getValue(openvdb::Coord(1, 1, 0)), 30.0f);
}
#endif

TEST(VtkOutput, ArraysMustMatchTheParticleCount) {
  ParticleFrame f;
  f.dim = 2;
  f.positions = {0, 0, 1, 1};
  f.scalars = {{"density", {1000, 1001, 1002}}};
  EXPECT_THROW(encode_vtu(f), std::invalid_argument);
  f.scalars = {{"density", {1000, 1001}}};
  const std::string text = encode_vtu(f);
  EXPECT_NE(text.find("NumberOfPoints=\"2\""), std::string::npos);
  EXPECT_NE(text.find(" 1 1 0\n"), std::string::npos);  // 2D points get z = 0
}

}  // namespace
}  // namespace lumiflow::harness
