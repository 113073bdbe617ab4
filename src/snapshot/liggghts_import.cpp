#include "snapshot/liggghts_import.hpp"

#include <Eigen/Dense>
#include <algorithm>
#include <cmath>
#include <map>
#include <set>

#include "core/error.hpp"
#include "snapshot/liggghts_dump.hpp"
#include "snapshot/liggghts_export.hpp"

namespace snapshot {

namespace {

using Eigen::Matrix3d;
using Eigen::Vector3d;

Vector3d vec(const std::array<double, 3>& a) { return {a[0], a[1], a[2]}; }

struct Fit {
  Matrix3d rotation = Matrix3d::Identity();  // template (principal) frame -> world
  Vector3d position = Vector3d::Zero();      // centre of mass
  double max_error = 0;                       // m
};

// Least-squares rigid fit (Kabsch) of template sphere centres p_k to world centres x_k, in order.
Fit fit_pose(const std::vector<Vector3d>& p, const std::vector<Vector3d>& x) {
  Fit f;
  const std::size_t n = p.size();
  Vector3d pc = Vector3d::Zero(), xc = Vector3d::Zero();
  for (std::size_t k = 0; k < n; ++k) pc += p[k], xc += x[k];
  pc /= double(n), xc /= double(n);
  if (n > 1) {
    Matrix3d h = Matrix3d::Zero();
    for (std::size_t k = 0; k < n; ++k) h += (p[k] - pc) * (x[k] - xc).transpose();
    Eigen::JacobiSVD<Matrix3d> svd(h, Eigen::ComputeFullU | Eigen::ComputeFullV);
    Matrix3d d = Matrix3d::Identity();
    d(2, 2) = (svd.matrixV() * svd.matrixU().transpose()).determinant() < 0 ? -1.0 : 1.0;
    f.rotation = svd.matrixV() * d * svd.matrixU().transpose();
  }
  f.position = xc - f.rotation * pc;
  for (std::size_t k = 0; k < n; ++k) f.max_error = std::max(f.max_error, (f.rotation * p[k] + f.position - x[k]).norm());
  return f;
}

// Body velocity and spin from its spheres' velocities v_k = V + ω × r_k (least squares; the
// minimum-norm spin where the spheres leave it undetermined, e.g. about a two-sphere axis).
void body_motion(const std::vector<Vector3d>& r, const std::vector<Vector3d>& v, Vector3d& vel, Vector3d& spin) {
  const std::size_t n = r.size();
  Eigen::MatrixXd a(3 * n, 6);
  Eigen::VectorXd b(3 * n);
  for (std::size_t k = 0; k < n; ++k) {
    Matrix3d cross;  // ω × r = -[r]× ω
    cross << 0, r[k].z(), -r[k].y(), -r[k].z(), 0, r[k].x(), r[k].y(), -r[k].x(), 0;
    a.block<3, 3>(3 * k, 0) = Matrix3d::Identity();
    a.block<3, 3>(3 * k, 3) = cross;
    b.segment<3>(3 * k) = v[k];
  }
  const Eigen::VectorXd s = a.completeOrthogonalDecomposition().solve(b);
  vel = s.head<3>();
  spin = s.tail<3>();
}

struct Frame {
  std::vector<DumpAtom> atoms;
  bool has_mol = true, has_velocity = true, has_omega = true;
  std::vector<std::string> files;
};

bool radii_match(double a, double b) { return std::abs(a - b) <= 1e-5 * std::max(a, b); }

}  // namespace

std::optional<std::filesystem::path> find_map_for(const std::filesystem::path& dump) {
  auto dir = std::filesystem::absolute(dump).parent_path();
  for (int up = 0; up < 3 && !dir.empty(); ++up, dir = dir.parent_path()) {
    const auto candidate = dir / kMapFile;
    if (std::filesystem::exists(candidate)) return candidate;
    if (dir == dir.root_path()) break;
  }
  return std::nullopt;
}

ImportResult import_liggghts(const std::vector<std::filesystem::path>& dumps, const LiggghtsMap& map,
                             std::optional<std::int64_t> want) {
  if (dumps.empty()) throw core::InputError("import liggghts", "no dump files given");
  std::map<std::int64_t, Frame> by_step;
  for (const auto& file : dumps)
    for (auto& f : read_dump(file)) {
      Frame& fr = by_step[f.step];
      fr.has_mol &= f.has_mol;
      fr.has_velocity &= f.has_velocity;
      fr.has_omega &= f.has_omega;
      fr.files.push_back(file.string());
      fr.atoms.insert(fr.atoms.end(), f.atoms.begin(), f.atoms.end());
    }
  ImportResult res;
  for (const auto& [s, f] : by_step) res.steps_available.push_back(s);
  const std::int64_t step = want ? *want : res.steps_available.back();
  const auto it = by_step.find(step);
  if (it == by_step.end()) {
    std::string have;
    for (std::size_t k = 0; k < res.steps_available.size() && k < 8; ++k) have += (k ? ", " : "") + std::to_string(res.steps_available[k]);
    if (res.steps_available.size() > 8) have += ", ...";
    throw core::InputError("--step", "step " + std::to_string(step) + " is not in the dumps (they hold " + have + ")");
  }
  Frame& frame = it->second;
  const std::string where = frame.files.front() + " (step " + std::to_string(step) + ")";
  const Snapshot& skel = map.skeleton;

  std::sort(frame.atoms.begin(), frame.atoms.end(), [](const DumpAtom& a, const DumpAtom& b) { return a.id < b.id; });
  for (std::size_t k = 1; k < frame.atoms.size(); ++k)
    if (frame.atoms[k].id == frame.atoms[k - 1].id)
      throw core::InputError(where, "atom id " + std::to_string(frame.atoms[k].id) + " appears twice (the same dump given twice?)");
  for (const auto& a : frame.atoms)
    if (a.type < 1 || std::size_t(a.type) > skel.materials.size())
      throw core::InputError(where, "atom " + std::to_string(a.id) + " has type " + std::to_string(a.type) + "; the type map lists " +
                                        std::to_string(skel.materials.size()) + " (is this the deck's dump?)");
  if (map.multisphere && !frame.has_mol)
    throw core::InputError(where, "the run is multisphere but the dump has no mol column, so spheres cannot be grouped into bodies");

  // groups of atoms forming one body: by mol, or one atom each
  std::vector<std::vector<const DumpAtom*>> groups;
  if (map.multisphere) {
    std::map<std::int64_t, std::vector<const DumpAtom*>> by_mol;
    for (const auto& a : frame.atoms) by_mol[a.mol].push_back(&a);  // atoms are in id order: template order
    for (auto& [mol, g] : by_mol) groups.push_back(std::move(g));
  } else {
    for (const auto& a : frame.atoms) groups.push_back({&a});
  }

  res.snapshot = skel;
  res.snapshot.step = step;
  res.snapshot.time = double(step) * map.time_step;
  res.step = step;
  res.atoms = frame.atoms.size();
  for (const auto& g : groups) {
    const std::int64_t body_id = map.multisphere ? g.front()->mol : g.front()->id;
    const std::string what = (map.multisphere ? "body mol " : "atom ") + std::to_string(body_id);
    std::vector<Vector3d> x;
    for (const auto* a : g) {
      if (a->type != g.front()->type) throw core::InputError(where, what + " has spheres of two atom types");
      x.push_back(vec(a->x));
    }
    int best = -1;
    Fit best_fit;
    for (std::size_t t = 0; t < skel.shapes.size(); ++t) {
      const auto& sh = skel.shapes[t];
      if (sh.material + 1 != std::uint32_t(g.front()->type) || sh.spheres.size() != g.size()) continue;
      bool same = true;
      for (std::size_t k = 0; k < g.size() && same; ++k) same = radii_match(sh.spheres[k][3], g[k]->radius);
      if (!same) continue;
      std::vector<Vector3d> p;
      for (const auto& sp : sh.spheres) p.push_back({sp[0], sp[1], sp[2]});
      const Fit f = fit_pose(p, x);
      if (best < 0 || f.max_error < best_fit.max_error) best = int(t), best_fit = f;
    }
    if (best < 0)
      throw core::InputError(where, what + " (" + std::to_string(g.size()) + " spheres of atom type " + std::to_string(g.front()->type) +
                                        ", radius " + std::to_string(g.front()->radius) + " m) matches no template in the type map");
    const double r_min = [&] {
      double r = g.front()->radius;
      for (const auto* a : g) r = std::min(r, a->radius);
      return r;
    }();
    if (best_fit.max_error > 0.01 * r_min)
      throw core::InputError(where, what + " does not keep its template's shape (a sphere " + std::to_string(best_fit.max_error * 1e6) +
                                        " µm off): not a rigid clump of this deck");
    res.max_fit_error = std::max(res.max_fit_error, best_fit.max_error);

    BodyInfo b;
    b.id = body_id;
    b.shape = std::uint32_t(best);
    const Eigen::Quaterniond q(best_fit.rotation);
    b.position = {best_fit.position.x(), best_fit.position.y(), best_fit.position.z()};
    b.orientation = {q.w(), q.x(), q.y(), q.z()};
    if (frame.has_velocity) {
      Vector3d vel = vec(g.front()->v), spin = frame.has_omega ? vec(g.front()->omega) : Vector3d::Zero();
      if (g.size() > 1) {
        std::vector<Vector3d> r, v;
        for (std::size_t k = 0; k < g.size(); ++k) r.push_back(x[k] - best_fit.position), v.push_back(vec(g[k]->v));
        body_motion(r, v, vel, spin);
      }
      b.velocity = {vel.x(), vel.y(), vel.z()};
      b.angular_velocity = {spin.x(), spin.y(), spin.z()};
    }
    res.snapshot.bodies.push_back(b);
  }
  std::sort(res.snapshot.bodies.begin(), res.snapshot.bodies.end(), [](const BodyInfo& a, const BodyInfo& b) { return a.id < b.id; });
  if (res.snapshot.bodies.empty()) throw core::InputError(where, "holds no particles");
  return res;
}

}  // namespace snapshot
