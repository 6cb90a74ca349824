// The core's defences against hostile input: integers that do not fit, bounded values, files
// that are not regular, JSON that nests too deep or overflows, errors that name their file.
#include <gtest/gtest.h>
#include <sys/stat.h>
#include <unistd.h>

#include <cstdint>
#include <filesystem>
#include <fstream>

#include "core/read_file.h"
#include "core/image.h"
#include "core/json_file.h"
#include "core/param_reader.h"

namespace lumiflow {
namespace {

namespace fs = std::filesystem;

fs::path scratch(const std::string& name) {
  const fs::path d = fs::temp_directory_path() / ("lumiflow_hostile_" + name + "_" + std::to_string(::getpid()));
  fs::remove_all(d);
  fs::create_directories(d);
  return d;
}

// The ParamError message of reading `key` of `j` into a T ("" when it reads).
template <class T>
std::string read_error(const Json& j, const std::string& key) {
  try {
    ParamReader r(j);
    T value{};
    r.get(key, value);
  } catch (const ParamError& e) {
    return e.what();
  }
  return "";
}

TEST(HostileInput, IntegersThatDoNotFitAreErrorsNotWrapped) {
  // 4294967328 = 2^32 + 32 used to render 32 pixels wide.
  const Json j = Json::parse(R"({"w": 4294967328, "neg": -1, "big": 18446744073709551615, "ok": 2147483647})");
  EXPECT_NE(read_error<int>(j, "w").find("/w: expected an integer in [-2147483648, 2147483647], got 4294967328"),
            std::string::npos)
      << read_error<int>(j, "w");
  EXPECT_EQ(read_error<std::int64_t>(j, "w"), "");
  EXPECT_NE(read_error<unsigned>(j, "neg").find("expected an integer in [0, 4294967295]"), std::string::npos);
  EXPECT_NE(read_error<std::int64_t>(j, "big").find("got 18446744073709551615"), std::string::npos);
  EXPECT_EQ(read_error<std::uint64_t>(j, "big"), "");
  EXPECT_EQ(read_error<int>(j, "ok"), "");
}

TEST(HostileInput, BoundedValuesNameTheKeyAndTheBounds) {
  const Json j = Json::parse(R"({"depth": 20000, "dt": 1e-20})");
  ParamReader r(j);
  int depth = 5;
  try {
    r.get_in("depth", depth, 0, 1000);
    FAIL() << "20000 is out of [0, 1000]";
  } catch (const ParamError& e) {
    EXPECT_EQ(e.pointer(), "/depth");
    EXPECT_EQ(e.message(), "expected an integer in [0, 1000], got 20000");
  }
  double dt = 0.1;
  EXPECT_THROW(r.get_in("dt", dt, 1e-9, 1.0), ParamError);
  int absent = 7;
  r.get_in("absent", absent, 0, 1);  // an absent key keeps its default, even outside the bounds
  EXPECT_EQ(absent, 7);
}

TEST(HostileInput, ErrorsOfAReaderWithASourceFileNameIt) {
  const Json j = Json::parse(R"({"inner": {"stiffness": "soft"}})");
  ParamReader r(j);
  r.set_source_file("scenes/block.json");
  double stiffness = 0;
  try {
    r.child("inner").get("stiffness", stiffness);
    FAIL();
  } catch (const ParamError& e) {
    EXPECT_EQ(e.file(), fs::path("scenes/block.json"));
    EXPECT_EQ(e.pointer(), "/inner/stiffness");
    EXPECT_NE(std::string(e.what()).find("scenes/block.json: /inner/stiffness: expected a number"), std::string::npos);
  }
}

TEST(HostileInput, ChildrenThatAreNotObjectsAreErrors) {
  const Json j = Json::parse(R"({"one": 3, "many": [{}, 4]})");
  ParamReader r(j);
  EXPECT_THROW(r.child("one"), ParamError);
  try {
    r.children("many");
    FAIL();
  } catch (const ParamError& e) {
    EXPECT_EQ(e.pointer(), "/many/1");
  }
}

TEST(HostileInput, MemoryEstimatesAndDependenciesAreSharedWithScenes) {
  const Json spec = Json::parse(R"({"n": 10})");
  const Json scene = Json::parse(R"({"m": 2})");
  ParamReader r(spec);
  ParamReader s(scene);
  s.set_source_file("scene.json");
  s.share_records_with(r);
  r.estimate_memory("n", 1e6, "the grid");
  s.estimate_memory("m", 3e6, "the particles");
  s.add_dependency("meshes/../bunny.obj");
  ASSERT_EQ(r.memory_estimate().items.size(), 2u);
  EXPECT_DOUBLE_EQ(r.memory_estimate().total(), 4e6);
  EXPECT_EQ(r.memory_estimate().largest()->pointer, "/m");
  EXPECT_EQ(r.memory_estimate().largest()->file, fs::path("scene.json"));
  ASSERT_EQ(r.dependencies().size(), 1u);
  EXPECT_EQ(r.dependencies()[0], fs::path("bunny.obj"));
}

TEST(HostileInput, PathsThatAreNotRegularFilesSayWhat) {
  const fs::path d = scratch("paths");
  ASSERT_EQ(::mkfifo((d / "fifo").c_str(), 0600), 0);
  fs::create_directories(d / "dir");
  const Json j = {{"dir", "dir"}, {"fifo", "fifo"}, {"gone", "gone.json"}, {"nul", std::string("a\0b", 3)}, {"empty", ""}};
  auto error_of = [&](const std::string& key) {
    try {
      ParamReader r(j, "", d);
      fs::path p;
      r.get_path(key, p);
    } catch (const ParamError& e) {
      return e.message();
    }
    return std::string();
  };
  EXPECT_NE(error_of("dir").find("is a directory"), std::string::npos) << error_of("dir");
  EXPECT_NE(error_of("fifo").find("is not a regular file"), std::string::npos) << error_of("fifo");
  EXPECT_NE(error_of("gone").find("does not exist"), std::string::npos) << error_of("gone");
  EXPECT_NE(error_of("nul").find("NUL"), std::string::npos) << error_of("nul");
  EXPECT_NE(error_of("empty").find("empty"), std::string::npos) << error_of("empty");
}

TEST(HostileInput, ReadFileRefusesDevicesAndOversizedFilesBeforeReading) {
  EXPECT_THROW(read_file("/dev/zero"), std::runtime_error);  // would never end
  const fs::path d = scratch("size");
  std::ofstream(d / "ten") << "0123456789";
  EXPECT_EQ(read_file(d / "ten", 10), "0123456789");
  try {
    read_file(d / "ten", 9);
    FAIL();
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find("over the limit"), std::string::npos) << e.what();
  }
}

TEST(HostileInput, DeepNestingIsRefusedWithItsPlace) {
  const std::string deep = std::string(100000, '[') + std::string(100000, ']');
  try {
    parse_json_text(deep, "deep.json");
    FAIL();
  } catch (const ParamError& e) {
    EXPECT_EQ(e.file(), fs::path("deep.json"));
    EXPECT_NE(e.message().find("line 1, column 65: nested deeper than 64 levels"), std::string::npos) << e.message();
  }
  // Brackets inside strings do not count, and 64 levels are fine.
  EXPECT_NO_THROW(parse_json_text("{\"a\": \"" + std::string(1000, '[') + "\"}", "s.json"));
  EXPECT_NO_THROW(parse_json_text(std::string(64, '[') + std::string(64, ']'), "ok.json"));
  EXPECT_THROW(parse_json_text(std::string(65, '[') + std::string(65, ']'), "no.json"), ParamError);
}

TEST(HostileInput, NumberOverflowNamesTheFile) {
  try {
    parse_json_text(R"({"x": 1e999})", "spec.json");
    FAIL();
  } catch (const ParamError& e) {
    EXPECT_EQ(e.file(), fs::path("spec.json"));
    EXPECT_NE(e.message().find("1e999"), std::string::npos) << e.message();
  }
}

TEST(HostileInput, LoadJsonFileNamesAMissingFile) {
  try {
    load_json_file("/nonexistent/scene.json");
    FAIL();
  } catch (const ParamError& e) {
    EXPECT_EQ(e.file(), fs::path("/nonexistent/scene.json"));
    EXPECT_NE(e.message().find("does not exist"), std::string::npos) << e.message();
  }
}


TEST(HostileInput, APfmHeaderLargerThanItsFileIsRefusedBeforeAllocating) {
  const fs::path d = scratch("pfm");
  std::ofstream(d / "huge.pfm", std::ios::binary) << "PF\n2000000000 2000000000\n-1.0\n" << std::string(12, '\0');
  try {
    read_pfm(d / "huge.pfm");  // would allocate 48 EB
    FAIL();
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find("do not fit the file"), std::string::npos) << e.what();
  }
}


TEST(HostileInput, AMemoryEstimateOverTheLimitThrowsAtOnce) {
  const Json j = Json::parse(R"({"mesh": "big.obj", "n": 3})");
  ParamReader r(j);
  r.set_memory_limit(1e9);
  r.estimate_memory("n", 4e8, "the grid");
  try {
    r.estimate_memory("mesh", 7e8, "the mesh triangles");  // before the mesh would be loaded
    FAIL();
  } catch (const ParamError& e) {
    EXPECT_EQ(e.pointer(), "/mesh");
    EXPECT_EQ(e.message(),
              "this case would need about 1.1 GB (700.0 MB the mesh triangles), over the memory limit of 1.0 GB "
              "(--max-memory)");
  }
}

TEST(HostileInput, AScenePartThatIsNotAnObjectNamesItsFile) {
  const Json j = Json::parse("[1, 2, 3]");
  try {
    ParamReader r(j, "", "scenes", "scenes/block.json");
    FAIL();
  } catch (const ParamError& e) {
    EXPECT_EQ(e.file(), fs::path("scenes/block.json"));
  }
}

}  // namespace
}  // namespace lumiflow
