// The encoders that need the formats' own libraries (OpenEXR, OpenVDB), reached through a
// plugin (liblumiflow_field_codecs.so beside the executable) that is loaded only when a case
// writes one of these formats: linked into every lumiflow process, the two libraries cost
// 60–70 ms of start-up each time (their relocations and static initialisers, measured with
// an empty program), which every worker of a parallel sweep and every engine job would pay.
#pragma once
#include <map>
#include <string>

#include "core/image.h"
#include "harness/fields/grid_frame.h"

namespace lumiflow::harness {

// What the plugin exports (one table, so a plugin of another build is refused by its version).
struct FieldCodecs {
  int version;
  bool has_exr, has_vdb;
  std::string (*encode_exr)(const Image& image, const Image& variance, const std::map<std::string, std::string>& attributes);
  std::string (*encode_vdb)(const GridFrame& frame);
};
inline constexpr int kFieldCodecsVersion = 1;

// The plugin's table; nullptr (with `why` set) when it cannot be loaded. A process with one
// thread gets a table whose encoders load the plugin when first called (what it offers was
// found by a child process that loaded it), so that asking (validating a spec) starts no thread.
const FieldCodecs* field_codecs(std::string* why = nullptr);

}  // namespace lumiflow::harness

extern "C" const lumiflow::harness::FieldCodecs* lumiflow_field_codecs();
