#include "snapshot/checkpoint.hpp"

#include <cmath>
#include <cstdio>
#include <cstring>
#include <fstream>
#include <type_traits>

#include "core/atomic_file.hpp"
#include "core/error.hpp"
#include "core/bytes.hpp"
#include "core/hash.hpp"
#include "core/read_file.hpp"

namespace snapshot {
namespace {

constexpr char kMagic[8] = {'S', 'E', 'G', 'H', 'E', 'A', 'P', 'C'};

// Eigen's fixed-size vectors and quaternions are plain arrays of doubles, copied as bytes.
template <class T>
constexpr bool kRaw = std::is_trivially_copyable_v<T> || std::is_same_v<T, dem::Vec3> || std::is_same_v<T, dem::Quat> ||
                      std::is_same_v<T, dem::ContactHistory>;
static_assert(sizeof(dem::Vec3) == 24 && sizeof(dem::Quat) == 32 && sizeof(dem::ContactHistory) == 48);


// Arrays are copied as bytes: only plain element types may be.
template <class IO, class T>
void field(IO& io, std::vector<T>& v) {
  static_assert(kRaw<T>);
  io.vec(v);
}

// One list of every field, used for both directions so writer and reader cannot drift
// (a field added in a later version is read only from files of that version on).
template <class IO>
void fields(IO& io, dem::State& s, std::uint32_t version) {
  auto& nl = s.neighbours;
  field(io, s.body_id);
  field(io, s.body_shape);
  field(io, s.alive);
  field(io, s.position);
  field(io, s.velocity);
  field(io, s.orientation);
  field(io, s.angular_momentum);
  field(io, s.angular_velocity);
  field(io, s.force);
  field(io, s.torque);
  field(io, s.body_mass);
  field(io, s.body_inertia_min);
  field(io, s.first_sphere);
  field(io, s.sphere_body);
  field(io, s.sphere_index);
  field(io, s.sphere_radius);
  field(io, s.sphere_material);
  field(io, s.sphere_position);
  field(io, s.sphere_force);
  field(io, s.sphere_torque);
  field(io, nl.start);
  field(io, nl.partner);
  field(io, nl.history.tangential);
  field(io, nl.history.rolling);
  field(io, nl.touching);
  field(io, nl.force);
  field(io, nl.torque_j);
  field(io, nl.gather_start);
  field(io, nl.gather);
  field(io, nl.wall_history.tangential);
  field(io, nl.wall_history.rolling);
  field(io, nl.wall_mask);
  field(io, nl.position_at_build);
  if (version >= 5) field(io, nl.half_skin);
  field(io, nl.mesh_start);
  field(io, nl.mesh_candidate);
  field(io, nl.mesh_slot_key);
  field(io, nl.mesh_slot_history);
}

}  // namespace

void write_checkpoint(const std::filesystem::path& file, const RunRecord& rec, const dem::State& state) {
  core::ByteWriter o;
  o.out.append(kMagic, 8);
  o.put<std::uint32_t>(kCheckpointVersion);
  o.put<std::uint32_t>(0x01020304u);
  o.str<std::uint64_t>(rec.scenario_path);
  o.str<std::uint64_t>(rec.scenario_text);
  o.put<double>(rec.duration);
  o.put<std::int32_t>(rec.snapshots_written);
  o.put<std::uint32_t>(static_cast<std::uint32_t>(rec.vtk_files.size()));
  for (const auto& [t, f] : rec.vtk_files) {
    o.put<double>(t);
    o.str<std::uint64_t>(f);
  }
  o.put<double>(rec.wall_s.value_or(-1.0));  // -1: not known
  o.put<double>(state.time);
  o.put<std::int64_t>(state.steps);
  o.put<std::int64_t>(state.next_body_id);
  o.put<std::int64_t>(state.bodies_lost);
  o.put<double>(state.settled_since);
  o.put<std::int64_t>(state.neighbours.builds);
  o.put<std::uint32_t>(static_cast<std::uint32_t>(state.factories.size()));
  for (const auto& f : state.factories) {
    o.vec(f.remaining);
    o.put<std::int64_t>(f.inserted);
    o.put<double>(f.next_time);
    o.put<double>(f.last_placement);
    o.put<char>(f.finished);
    for (auto v : f.rng_state) o.put<std::uint64_t>(v);
  }
  fields(o, const_cast<dem::State&>(state), kCheckpointVersion);
  o.put<std::uint64_t>(core::file_checksum(kCheckpointVersion, o.out.data(), o.out.size()));
  core::write_file_atomic(file, o.out);
}

std::optional<std::string> checkpoint_checksum(const std::filesystem::path& file) {
  std::ifstream in(file, std::ios::binary);
  char head[8];
  if (!in.read(head, 8) || std::memcmp(head, kMagic, 8) != 0) return std::nullopt;
  in.seekg(-8, std::ios::end);
  std::uint64_t sum;
  if (in.tellg() < 16 || !in.read(reinterpret_cast<char*>(&sum), 8)) return std::nullopt;
  char hex[24];
  std::snprintf(hex, sizeof hex, "%016llx", static_cast<unsigned long long>(sum));
  return std::string(hex);
}

std::pair<RunRecord, dem::State> read_checkpoint(const std::filesystem::path& file) {
  const std::string where = file.string();
  if (!std::filesystem::exists(file)) throw core::InputError(where, "no checkpoint here (was the run started with output.checkpoint_every, or interrupted?)");
  if (!std::filesystem::is_regular_file(file)) throw core::InputError(where, "is not a regular file (a checkpoint is)");
  const std::string b = core::read_whole_file(file, "checkpoint");
  if (b.size() < 24 || std::memcmp(b.data(), kMagic, 8) != 0) throw core::InputError(where, "not a segheap checkpoint");
  std::uint32_t version;
  std::memcpy(&version, b.data() + 8, 4);
  // 2 and 3 differ only in the checksum, 3 and 4 in the wall time, 4 and 5 in the per-sphere skins
  if (version < 2 || version > kCheckpointVersion)
    throw core::InputError(where, "checkpoint format version " + std::to_string(version) + " is not supported");
  std::uint64_t stored;
  std::memcpy(&stored, b.data() + b.size() - 8, 8);
  if (stored != core::file_checksum(version, b.data(), b.size() - 8))
    throw core::InputError(where, "corrupt or truncated checkpoint (checksum mismatch)");
  core::ByteReader i{b, 8, b.size() - 8, where, "checkpoint"};
  i.get<std::uint32_t>();  // the version, read above
  if (i.get<std::uint32_t>() != 0x01020304u) throw core::InputError(where, "checkpoint written with another byte order");
  RunRecord rec;
  rec.scenario_path = i.str<std::uint64_t>();
  rec.scenario_text = i.str<std::uint64_t>();
  rec.duration = i.get<double>();
  rec.snapshots_written = i.get<std::int32_t>();
  const auto nv = i.get<std::uint32_t>();
  for (std::uint32_t k = 0; k < nv; ++k) {
    const double t = i.get<double>();
    rec.vtk_files.emplace_back(t, i.str<std::uint64_t>());
  }
  rec.wall_s.reset();
  if (version >= 4)
    if (const double wall = i.get<double>(); std::isfinite(wall) && wall >= 0) rec.wall_s = wall;
  dem::State s;
  s.time = i.get<double>();
  s.steps = i.get<std::int64_t>();
  s.next_body_id = i.get<std::int64_t>();
  s.bodies_lost = i.get<std::int64_t>();
  s.settled_since = i.get<double>();
  s.neighbours.builds = i.get<std::int64_t>();
  const auto nf = i.get<std::uint32_t>();
  if (nf > 10000) throw core::InputError(where, "corrupt checkpoint");
  s.factories.resize(nf);
  for (auto& f : s.factories) {
    i.vec(f.remaining);
    f.inserted = i.get<std::int64_t>();
    f.next_time = i.get<double>();
    f.last_placement = i.get<double>();
    f.finished = i.get<char>();
    for (auto& v : f.rng_state) v = i.get<std::uint64_t>();
  }
  fields(i, s, version);
  if (i.pos + 8 != b.size()) throw core::InputError(where, "corrupt checkpoint (trailing bytes)");
  return {rec, s};
}

}  // namespace snapshot
