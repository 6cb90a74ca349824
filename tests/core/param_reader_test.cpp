#include "core/param_reader.h"

#include <gtest/gtest.h>

namespace lumiflow {
namespace {

enum class Variant { Seed, Exact };

struct Params {
  int spp = 16;
  double ior = 1.5;
  Variant variant = Variant::Exact;
  Vec3 colour{1, 1, 1};
  void read(ParamReader& r) {
    r.get("spp", spp).get("ior", ior).get("colour", colour);
    r.get_enum("variant", variant, {{"seed", Variant::Seed}, {"exact", Variant::Exact}});
    r.check("spp", spp > 0, "a positive integer");
    r.finish();
  }
};

// Reads and returns the error pointer and message ("" when it reads fine).
std::pair<std::string, std::string> error_of(const Json& j) {
  try {
    ParamReader r(j, "");
    Params p;
    p.read(r);
  } catch (const ParamError& e) {
    return {e.pointer(), e.message()};
  }
  return {"", ""};
}

TEST(ParamReader, DefaultsStayWhenKeysAreAbsent) {
  const Json empty = Json::object();
  ParamReader r(empty);
  Params p;
  p.read(r);
  EXPECT_EQ(p.spp, 16);
  EXPECT_EQ(p.ior, 1.5);
  EXPECT_EQ(p.variant, Variant::Exact);
}

TEST(ParamReader, ReadsTypedValues) {
  const Json j = {{"spp", 4}, {"ior", 2}, {"variant", "seed"}, {"colour", {0.5, 0.25, 0}}};
  ParamReader r(j);
  Params p;
  p.read(r);
  EXPECT_EQ(p.spp, 4);
  EXPECT_EQ(p.ior, 2.0);  // an integer is a valid number
  EXPECT_EQ(p.variant, Variant::Seed);
  EXPECT_EQ(p.colour, Vec3(0.5, 0.25, 0.0));
}

TEST(ParamReader, EachKindOfBadInputNamesThePathAndTheExpectation) {
  auto [ptr, msg] = error_of(Json{{"spp", "many"}});
  EXPECT_EQ(ptr, "/spp");
  EXPECT_NE(msg.find("expected an integer"), std::string::npos) << msg;

  std::tie(ptr, msg) = error_of(Json{{"spp", 2.5}});
  EXPECT_EQ(ptr, "/spp");

  std::tie(ptr, msg) = error_of(Json{{"spp", -1}});
  EXPECT_EQ(ptr, "/spp");
  EXPECT_NE(msg.find("a positive integer"), std::string::npos) << msg;

  std::tie(ptr, msg) = error_of(Json{{"variant", "biased"}});
  EXPECT_EQ(ptr, "/variant");
  EXPECT_NE(msg.find("\"seed\", \"exact\""), std::string::npos) << msg;

  std::tie(ptr, msg) = error_of(Json{{"colour", {1, 2}}});
  EXPECT_EQ(ptr, "/colour");
  std::tie(ptr, msg) = error_of(Json{{"colour", {1, "x", 2}}});
  EXPECT_EQ(ptr, "/colour/1");
}

TEST(ParamReader, UnknownKeyIsAnErrorThatListsTheKnownOnes) {
  auto [ptr, msg] = error_of(Json{{"sppp", 4}});
  EXPECT_EQ(ptr, "/sppp");
  EXPECT_NE(msg.find("unknown key"), std::string::npos) << msg;
  EXPECT_NE(msg.find("spp"), std::string::npos) << msg;
}

TEST(ParamReader, NestedReadersCarryTheirPointer) {
  const Json j = {{"camera", {{"fov", "wide"}}}};
  ParamReader r(j, "/params");
  try {
    double fov = 40;
    r.child("camera").get("fov", fov);
    FAIL() << "no error";
  } catch (const ParamError& e) {
    EXPECT_EQ(e.pointer(), "/params/camera/fov");
  }
}

TEST(ParamReader, MissingFileIsAnError) {
  const Json j = {{"scene", "no/such/file.json"}};
  ParamReader r(j, "", "/tmp");
  std::filesystem::path p;
  EXPECT_THROW(r.get_path("scene", p), ParamError);
}

}  // namespace
}  // namespace lumiflow
