// OpenVDB encoding, inside the field-codecs plugin (codecs.h): OpenVDB's own library.
#include <openvdb/io/Stream.h>
#include <openvdb/openvdb.h>

#include <cstdint>
#include <cstdio>
#include <sstream>
#include <stdexcept>
#include <string>

#include "harness/fields/grid_frame.h"

namespace lumiflow::harness {

namespace {

// The stream header (OpenVDB's io::Archive::writeHeader): magic number (8 bytes), file format
// version (4), library major and minor version (4 + 4), "has grid offsets" (1), then the file's
// identifier as the 36 characters of a UUID. OpenVDB draws that identifier at random on every
// write, so the same grids gave other bytes each time; it is replaced by one derived from the
// rest of the file (two 64-bit FNV-1a hashes), so the same grids give the same file, and other
// grids another identifier.
constexpr std::size_t kUuidOffset = 21, kUuidLength = 36;

std::uint64_t fnv1a(const std::string& bytes, std::size_t from, std::uint64_t basis) {
  std::uint64_t h = basis;
  for (std::size_t i = from; i < bytes.size(); ++i) {
    h ^= static_cast<unsigned char>(bytes[i]);
    h *= 0x100000001b3ULL;
  }
  return h;
}

void replace_uuid_by_content_hash(std::string& file) {
  if (file.size() < kUuidOffset + kUuidLength || file[kUuidOffset + 8] != '-')
    throw std::runtime_error("VDB output: OpenVDB's stream header is not laid out as expected (no UUID at byte 21)");
  const std::size_t body = kUuidOffset + kUuidLength;
  const std::uint64_t a = fnv1a(file, body, 0xcbf29ce484222325ULL), b = fnv1a(file, body, 0x84222325cbf29ce4ULL);
  char uuid[kUuidLength + 1];
  std::snprintf(uuid, sizeof uuid, "%08x-%04x-%04x-%04x-%012llx", static_cast<unsigned>(a >> 32),
                static_cast<unsigned>((a >> 16) & 0xffff), static_cast<unsigned>(a & 0xffff),
                static_cast<unsigned>(b >> 48), static_cast<unsigned long long>(b & 0xffffffffffffULL));
  file.replace(kUuidOffset, kUuidLength, uuid, kUuidLength);
}

}  // namespace

std::string encode_vdb_with_openvdb(const GridFrame& f) {
  openvdb::initialize();  // registers the grid types; idempotent and thread-safe
  const std::size_t n = f.count();
  const auto transform = openvdb::math::Transform::createLinearTransform(f.cell_size);
  transform->postTranslate(openvdb::Vec3d(f.origin[0] + 0.5 * f.cell_size, f.origin[1] + 0.5 * f.cell_size,
                                          f.origin[2] + 0.5 * f.cell_size));
  openvdb::GridPtrVec grids;
  auto each_cell = [&](auto&& set) {
    std::size_t c = 0;
    for (int k = 0; k < f.cells[2]; ++k)
      for (int j = 0; j < f.cells[1]; ++j)
        for (int i = 0; i < f.cells[0]; ++i, ++c) set(openvdb::Coord(i, j, k), c);
  };
  auto finish = [&](const openvdb::GridBase::Ptr& grid, const std::string& name) {
    grid->setName(name);
    grid->setTransform(transform->copy());
    grid->insertMeta("time", openvdb::DoubleMetadata(f.time));
    grids.push_back(grid);
  };
  for (const auto& [name, values] : f.scalars) {
    if (values.size() != n) throw std::invalid_argument("VDB output: field \"" + name + "\" does not have one value per cell");
    auto grid = openvdb::FloatGrid::create(0.0f);
    auto acc = grid->getAccessor();
    each_cell([&](const openvdb::Coord& ijk, std::size_t c) { if (values[c] != 0.0f) acc.setValue(ijk, values[c]); });
    grid->setGridClass(openvdb::GRID_FOG_VOLUME);
    finish(grid, name);
  }
  for (const auto& [name, values] : f.vectors) {
    if (values.size() != 3 * n) throw std::invalid_argument("VDB output: field \"" + name + "\" does not have three values per cell");
    auto grid = openvdb::Vec3SGrid::create(openvdb::Vec3s(0.0f));
    auto acc = grid->getAccessor();
    each_cell([&](const openvdb::Coord& ijk, std::size_t c) {
      const openvdb::Vec3s v(values[3 * c], values[3 * c + 1], values[3 * c + 2]);
      if (v != openvdb::Vec3s(0.0f)) acc.setValue(ijk, v);
    });
    grid->setVectorType(openvdb::VEC_CONTRAVARIANT_RELATIVE);
    finish(grid, name);
  }
  std::ostringstream out(std::ios::binary);
  openvdb::io::Stream(out).write(grids);
  std::string file = out.str();
  replace_uuid_by_content_hash(file);
  return file;
}

}  // namespace lumiflow::harness
