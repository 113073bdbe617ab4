// segheap snapshots: a self-contained binary picture of a run at one instant, shape
// templates included, so a snapshot alone can be rendered, binned or resumed from.
//
// Format (little-endian), version 2:
//   "SEGHEAPS" (8 bytes) | u32 version | u32 0x01020304 (byte-order check)
//   f64 time | i64 step
//   u8 has_container, f64 container_min[3], f64 container_max[3]   (version 2 only)
//   u32 n_materials, then per material: str name, f64 density,
//       u8 has_colour, u8 rgb[3]                                   (version 2 only)
//   u32 n_shapes, then per shape: str name, u32 material, f64 mass, f64 inertia[3],
//       u32 n_spheres, then per sphere f64 x, y, z, r (principal frame, metres)
//   u64 n_bodies, then per body: i64 id, u32 shape, f64 position[3], f64 quaternion[4]
//       (w, x, y, z; principal frame -> world), f64 velocity[3], f64 angular_velocity[3]
//   u64 FNV-1a hash of every byte before it
// (str = u32 length + bytes). Readers refuse a wrong magic, an unknown version, a
// truncated file or a hash mismatch. Version 1 files (no container, no colours) are read.
#pragma once
#include <array>
#include <cstdint>
#include <filesystem>
#include <string>
#include <vector>

namespace snapshot {

constexpr std::uint32_t kVersion = 3;  // 3: the word-lane checksum (core/hash.hpp); 2: the box, colours

struct MaterialInfo {
  std::string name;
  double density = 0;
  bool has_colour = false;
  std::array<std::uint8_t, 3> colour{};  // sRGB, from the scenario's [[material]] colour
};

struct ShapeInfo {
  std::string name;
  std::uint32_t material = 0;
  double mass = 0;
  std::array<double, 3> inertia{};
  std::vector<std::array<double, 4>> spheres;  // x, y, z, r in the principal frame
};

struct BodyInfo {
  std::int64_t id = 0;
  std::uint32_t shape = 0;
  std::array<double, 3> position{};
  std::array<double, 4> orientation{1, 0, 0, 0};  // w, x, y, z
  std::array<double, 3> velocity{}, angular_velocity{};
};

struct Snapshot {
  double time = 0;
  std::int64_t step = 0;
  // the box the bodies were poured into (the scenario's first box wall), when there is one
  bool has_container = false;
  std::array<double, 3> container_min{}, container_max{};
  std::vector<MaterialInfo> materials;
  std::vector<ShapeInfo> shapes;
  std::vector<BodyInfo> bodies;
};

// Species are the materials some shape uses (a wall's material is not one), in material
// order: the species index of each material, -1 for the others.
std::vector<int> material_species(const Snapshot& s);
// Diameter of the sphere with the shape's volume (mass / density), m.
double volume_equivalent_diameter(const Snapshot& s, std::size_t shape);

std::string encode(const Snapshot& s);
// Throws core::InputError naming `where` for foreign, truncated or corrupt data.
Snapshot decode(const std::string& bytes, const std::string& where);
void write_snapshot(const std::filesystem::path& file, const Snapshot& s);  // atomic
Snapshot read_snapshot(const std::filesystem::path& file);

}  // namespace snapshot
