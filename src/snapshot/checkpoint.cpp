#include "snapshot/checkpoint.hpp"

#include <cstring>
#include <fstream>
#include <sstream>
#include <type_traits>

#include "core/atomic_file.hpp"
#include "core/error.hpp"
#include "core/hash.hpp"

namespace snapshot {
namespace {

constexpr char kMagic[8] = {'S', 'E', 'G', 'H', 'E', 'A', 'P', 'C'};

// Eigen's fixed-size vectors and quaternions are plain arrays of doubles, copied as bytes.
template <class T>
constexpr bool kRaw = std::is_trivially_copyable_v<T> || std::is_same_v<T, dem::Vec3> || std::is_same_v<T, dem::Quat> ||
                      std::is_same_v<T, dem::ContactHistory>;
static_assert(sizeof(dem::Vec3) == 24 && sizeof(dem::Quat) == 32 && sizeof(dem::ContactHistory) == 48);


struct Out {
  std::string b;
  template <class T>
  void put(const T& v) {
    static_assert(kRaw<T>);
    b.append(reinterpret_cast<const char*>(&v), sizeof v);
  }
  void str(const std::string& s) {
    put<std::uint64_t>(s.size());
    b += s;
  }
  template <class T>
  void vec(const std::vector<T>& v) {
    static_assert(kRaw<T>);
    put<std::uint64_t>(v.size());
    b.append(reinterpret_cast<const char*>(static_cast<const void*>(v.data())), v.size() * sizeof(T));
  }
};

struct In {
  const std::string& b;
  std::size_t pos;
  std::string where;
  void need(std::size_t n) {
    if (n > b.size() - 8 - pos) throw core::InputError(where, "truncated or corrupt checkpoint");
  }
  template <class T>
  T get() {
    need(sizeof(T));
    T v;
    std::memcpy(&v, b.data() + pos, sizeof v);
    pos += sizeof v;
    return v;
  }
  std::string str() {
    const auto n = get<std::uint64_t>();
    need(n);
    std::string s = b.substr(pos, n);
    pos += n;
    return s;
  }
  template <class T>
  void vec(std::vector<T>& v) {
    const auto n = get<std::uint64_t>();
    if (n > (b.size() - pos) / sizeof(T) + 1) throw core::InputError(where, "truncated or corrupt checkpoint");
    need(n * sizeof(T));
    v.resize(n);
    std::memcpy(static_cast<void*>(v.data()), b.data() + pos, n * sizeof(T));
    pos += n * sizeof(T);
  }
};

// One list of every field, used for both directions so writer and reader cannot drift.
template <class IO>
void fields(IO& io, dem::State& s) {
  auto& nl = s.neighbours;
  io.vec(s.body_id);
  io.vec(s.body_shape);
  io.vec(s.alive);
  io.vec(s.position);
  io.vec(s.velocity);
  io.vec(s.orientation);
  io.vec(s.angular_momentum);
  io.vec(s.angular_velocity);
  io.vec(s.force);
  io.vec(s.torque);
  io.vec(s.body_mass);
  io.vec(s.body_inertia_min);
  io.vec(s.first_sphere);
  io.vec(s.sphere_body);
  io.vec(s.sphere_index);
  io.vec(s.sphere_radius);
  io.vec(s.sphere_material);
  io.vec(s.sphere_position);
  io.vec(s.sphere_force);
  io.vec(s.sphere_torque);
  io.vec(nl.start);
  io.vec(nl.partner);
  io.vec(nl.history);
  io.vec(nl.touching);
  io.vec(nl.force);
  io.vec(nl.torque_j);
  io.vec(nl.gather_start);
  io.vec(nl.gather);
  io.vec(nl.wall_history);
  io.vec(nl.wall_mask);
  io.vec(nl.position_at_build);
  io.vec(nl.mesh_start);
  io.vec(nl.mesh_candidate);
  io.vec(nl.mesh_slot_key);
  io.vec(nl.mesh_slot_history);
}

}  // namespace

void write_checkpoint(const std::filesystem::path& file, const RunRecord& rec, const dem::State& state) {
  Out o;
  o.b.append(kMagic, 8);
  o.put<std::uint32_t>(kCheckpointVersion);
  o.put<std::uint32_t>(0x01020304u);
  o.str(rec.scenario_path);
  o.str(rec.scenario_text);
  o.put<double>(rec.duration);
  o.put<std::int32_t>(rec.snapshots_written);
  o.put<std::uint32_t>(static_cast<std::uint32_t>(rec.vtk_files.size()));
  for (const auto& [t, f] : rec.vtk_files) {
    o.put<double>(t);
    o.str(f);
  }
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
  fields(o, const_cast<dem::State&>(state));
  o.put<std::uint64_t>(core::fnv1a(o.b.data(), o.b.size()));
  core::write_file_atomic(file, o.b);
}

std::pair<RunRecord, dem::State> read_checkpoint(const std::filesystem::path& file) {
  const std::string where = file.string();
  if (!std::filesystem::exists(file)) throw core::InputError(where, "no checkpoint here (was the run started with output.checkpoint_every, or interrupted?)");
  std::ifstream in(file, std::ios::binary);
  std::stringstream ss;
  ss << in.rdbuf();
  const std::string b = ss.str();
  if (b.size() < 24 || std::memcmp(b.data(), kMagic, 8) != 0) throw core::InputError(where, "not a segheap checkpoint");
  std::uint64_t stored;
  std::memcpy(&stored, b.data() + b.size() - 8, 8);
  if (stored != core::fnv1a(b.data(), b.size() - 8)) throw core::InputError(where, "corrupt or truncated checkpoint (checksum mismatch)");
  In i{b, 8, where};
  const auto version = i.get<std::uint32_t>();
  if (version != kCheckpointVersion) throw core::InputError(where, "checkpoint format version " + std::to_string(version) + " is not supported");
  if (i.get<std::uint32_t>() != 0x01020304u) throw core::InputError(where, "checkpoint written with another byte order");
  RunRecord rec;
  rec.scenario_path = i.str();
  rec.scenario_text = i.str();
  rec.duration = i.get<double>();
  rec.snapshots_written = i.get<std::int32_t>();
  const auto nv = i.get<std::uint32_t>();
  for (std::uint32_t k = 0; k < nv; ++k) {
    const double t = i.get<double>();
    rec.vtk_files.emplace_back(t, i.str());
  }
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
  fields(i, s);
  if (i.pos + 8 != b.size()) throw core::InputError(where, "corrupt checkpoint (trailing bytes)");
  return {rec, s};
}

}  // namespace snapshot
