#include "snapshot/snapshot.hpp"

#include <cmath>
#include <cstring>

#include "core/atomic_file.hpp"
#include "core/error.hpp"
#include "core/bytes.hpp"
#include "core/hash.hpp"
#include "core/read_file.hpp"

namespace snapshot {
namespace {

constexpr char kMagic[8] = {'S', 'E', 'G', 'H', 'E', 'A', 'P', 'S'};


}  // namespace

std::vector<int> material_species(const Snapshot& s) {
  std::vector<int> species(s.materials.size(), -1);
  for (const auto& sh : s.shapes)
    if (sh.material < species.size()) species[sh.material] = 0;
  int n = 0;
  for (auto& v : species)
    if (v == 0) v = n++;
  return species;
}

double volume_equivalent_diameter(const Snapshot& s, std::size_t shape) {
  const auto& sh = s.shapes[shape];
  const double rho = s.materials[sh.material].density;
  return rho > 0 ? std::cbrt(6.0 * sh.mass / (M_PI * rho)) : 0.0;
}

std::string encode(const Snapshot& s) {
  core::ByteWriter w;
  w.out.append(kMagic, 8);
  w.put<std::uint32_t>(kVersion);
  w.put<std::uint32_t>(0x01020304u);
  w.put<double>(s.time);
  w.put<std::int64_t>(s.step);
  w.put<std::uint8_t>(s.has_container ? 1 : 0);
  for (double v : s.container_min) w.put<double>(v);
  for (double v : s.container_max) w.put<double>(v);
  w.put<std::uint32_t>(static_cast<std::uint32_t>(s.materials.size()));
  for (const auto& m : s.materials) {
    w.str(m.name);
    w.put<double>(m.density);
    w.put<std::uint8_t>(m.has_colour ? 1 : 0);
    for (auto c : m.colour) w.put<std::uint8_t>(c);
  }
  w.put<std::uint32_t>(static_cast<std::uint32_t>(s.shapes.size()));
  for (const auto& sh : s.shapes) {
    w.str(sh.name);
    w.put<std::uint32_t>(sh.material);
    w.put<double>(sh.mass);
    for (double v : sh.inertia) w.put<double>(v);
    w.put<std::uint32_t>(static_cast<std::uint32_t>(sh.spheres.size()));
    for (const auto& sp : sh.spheres)
      for (double v : sp) w.put<double>(v);
  }
  w.put<std::uint64_t>(s.bodies.size());
  for (const auto& b : s.bodies) {
    w.put<std::int64_t>(b.id);
    w.put<std::uint32_t>(b.shape);
    for (double v : b.position) w.put<double>(v);
    for (double v : b.orientation) w.put<double>(v);
    for (double v : b.velocity) w.put<double>(v);
    for (double v : b.angular_velocity) w.put<double>(v);
  }
  w.put<std::uint64_t>(core::file_checksum(kVersion, w.out.data(), w.out.size()));
  return w.out;
}

Snapshot decode(const std::string& bytes, const std::string& where) {
  if (bytes.size() < 8 || std::memcmp(bytes.data(), kMagic, 8) != 0)
    throw core::InputError(where, "not a segheap snapshot (wrong magic bytes)");
  if (bytes.size() < 8 + 8 + 8) throw core::InputError(where, "truncated snapshot");
  core::ByteReader r{bytes, 8, bytes.size() - 8, where, "snapshot"};
  const auto version = r.get<std::uint32_t>();
  if (version < 1 || version > kVersion)
    throw core::InputError(where, "snapshot format version " + std::to_string(version) + " is not supported (this segheap reads " +
                                      std::to_string(kVersion) + ")");
  if (r.get<std::uint32_t>() != 0x01020304u) throw core::InputError(where, "snapshot written with another byte order");
  const std::uint64_t stored = [&] {
    std::uint64_t h;
    std::memcpy(&h, bytes.data() + bytes.size() - 8, 8);
    return h;
  }();
  if (stored != core::file_checksum(version, bytes.data(), bytes.size() - 8))
    throw core::InputError(where, "corrupt or truncated snapshot (checksum mismatch)");
  Snapshot s;
  s.time = r.get<double>();
  s.step = r.get<std::int64_t>();
  if (version >= 2) {
    s.has_container = r.get<std::uint8_t>() != 0;
    for (auto& v : s.container_min) v = r.get<double>();
    for (auto& v : s.container_max) v = r.get<double>();
    // layers and repose lay columns and bins across the box: a box no DEM run has (not
    // finite, inside out, or over 100 m) would have them allocate without bound
    if (s.has_container)
      for (int k = 0; k < 3; ++k) {
        const double lo = s.container_min[k], hi = s.container_max[k];
        if (!(std::isfinite(lo) && std::isfinite(hi) && lo < hi && hi - lo <= 100))
          throw core::InputError(where, "corrupt snapshot (container from " + std::to_string(lo) + " to " + std::to_string(hi) +
                                            " m along axis " + std::to_string(k) + ")");
      }
  }
  s.materials.resize(r.count(r.get<std::uint32_t>(), 12));
  for (auto& m : s.materials) {
    m.name = r.str(4096);
    m.density = r.get<double>();
    if (version >= 2) {
      m.has_colour = r.get<std::uint8_t>() != 0;
      for (auto& c : m.colour) c = r.get<std::uint8_t>();
    }
  }
  s.shapes.resize(r.count(r.get<std::uint32_t>(), 44));
  for (auto& sh : s.shapes) {
    sh.name = r.str(4096);
    sh.material = r.get<std::uint32_t>();
    if (sh.material >= s.materials.size()) throw core::InputError(where, "corrupt snapshot (shape material out of range)");
    sh.mass = r.get<double>();
    for (auto& v : sh.inertia) v = r.get<double>();
    sh.spheres.resize(r.count(r.get<std::uint32_t>(), 32));
    for (auto& sp : sh.spheres)
      for (auto& v : sp) v = r.get<double>();
  }
  s.bodies.resize(r.count(r.get<std::uint64_t>(), 116));
  for (auto& b : s.bodies) {
    b.id = r.get<std::int64_t>();
    b.shape = r.get<std::uint32_t>();
    if (b.shape >= s.shapes.size()) throw core::InputError(where, "corrupt snapshot (body shape out of range)");
    for (auto& v : b.position) v = r.get<double>();
    for (auto& v : b.orientation) v = r.get<double>();
    for (auto& v : b.velocity) v = r.get<double>();
    for (auto& v : b.angular_velocity) v = r.get<double>();
  }
  if (r.pos + 8 != bytes.size()) throw core::InputError(where, "corrupt snapshot (trailing bytes)");
  return s;
}

void write_snapshot(const std::filesystem::path& file, const Snapshot& s) { core::write_file_atomic(file, encode(s)); }

Snapshot read_snapshot(const std::filesystem::path& file) {
  if (!std::filesystem::exists(file)) throw core::InputError(file.string(), "no such snapshot");
  // a folder or a device (/dev/zero) has no size to read: refused, never read
  if (!std::filesystem::is_regular_file(file)) throw core::InputError(file.string(), "is not a regular file (a snapshot is)");
  return decode(core::read_whole_file(file, "snapshot"), file.string());
}

}  // namespace snapshot
