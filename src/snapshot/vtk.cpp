#include "snapshot/vtk.hpp"

#include <cmath>
#include <cstdio>
#include <sstream>

#include "core/atomic_file.hpp"

namespace snapshot {
namespace {

std::array<double, 3> rotate(const std::array<double, 4>& q, const std::array<double, 4>& v) {
  // v' = q v q*, q = (w, x, y, z)
  const double w = q[0], x = q[1], y = q[2], z = q[3];
  const double vx = v[0], vy = v[1], vz = v[2];
  const double tx = 2 * (y * vz - z * vy), ty = 2 * (z * vx - x * vz), tz = 2 * (x * vy - y * vx);
  return {vx + w * tx + (y * tz - z * ty), vy + w * ty + (z * tx - x * tz), vz + w * tz + (x * ty - y * tx)};
}

}  // namespace

std::string to_vtp(const Snapshot& s) {
  std::size_t n = 0;
  for (const auto& b : s.bodies) n += s.shapes[b.shape].spheres.size();
  std::ostringstream pts, rad, ids, mat, vel;
  char buf[128];
  for (const auto& b : s.bodies) {
    const auto& sh = s.shapes[b.shape];
    for (const auto& sp : sh.spheres) {
      const auto off = rotate(b.orientation, sp);
      std::snprintf(buf, sizeof buf, "%.9g %.9g %.9g\n", b.position[0] + off[0], b.position[1] + off[1], b.position[2] + off[2]);
      pts << buf;
      std::snprintf(buf, sizeof buf, "%.9g\n", sp[3]);
      rad << buf;
      ids << b.id << "\n";
      mat << sh.material << "\n";
      // the sphere's own velocity: v + ω × offset
      const auto& w = b.angular_velocity;
      std::snprintf(buf, sizeof buf, "%.9g %.9g %.9g\n", b.velocity[0] + w[1] * off[2] - w[2] * off[1],
                    b.velocity[1] + w[2] * off[0] - w[0] * off[2], b.velocity[2] + w[0] * off[1] - w[1] * off[0]);
      vel << buf;
    }
  }
  std::ostringstream o;
  o << "<?xml version=\"1.0\"?>\n<VTKFile type=\"PolyData\" version=\"0.1\" byte_order=\"LittleEndian\">\n<PolyData>\n"
    << "<Piece NumberOfPoints=\"" << n << "\" NumberOfVerts=\"0\" NumberOfLines=\"0\" NumberOfStrips=\"0\" NumberOfPolys=\"0\">\n"
    << "<Points><DataArray type=\"Float64\" NumberOfComponents=\"3\" format=\"ascii\">\n"
    << pts.str() << "</DataArray></Points>\n<PointData Scalars=\"radius\" Vectors=\"velocity\">\n"
    << "<DataArray type=\"Float64\" Name=\"radius\" format=\"ascii\">\n" << rad.str() << "</DataArray>\n"
    << "<DataArray type=\"Int64\" Name=\"body_id\" format=\"ascii\">\n" << ids.str() << "</DataArray>\n"
    << "<DataArray type=\"Int32\" Name=\"material\" format=\"ascii\">\n" << mat.str() << "</DataArray>\n"
    << "<DataArray type=\"Float64\" Name=\"velocity\" NumberOfComponents=\"3\" format=\"ascii\">\n" << vel.str()
    << "</DataArray>\n</PointData>\n</Piece>\n</PolyData>\n</VTKFile>\n";
  return o.str();
}

VtkSeries::VtkSeries(std::filesystem::path dir, std::string stem) : dir_(std::move(dir)), stem_(std::move(stem)) {}

void VtkSeries::add(const Snapshot& s) {
  char name[64];
  std::snprintf(name, sizeof name, "%s_%06zu.vtp", stem_.c_str(), files_.size());
  core::write_file_atomic(dir_ / name, to_vtp(s));
  files_.emplace_back(s.time, name);
  std::ostringstream o;
  o << "<?xml version=\"1.0\"?>\n<VTKFile type=\"Collection\" version=\"0.1\">\n<Collection>\n";
  for (const auto& [t, f] : files_) o << "  <DataSet timestep=\"" << t << "\" part=\"0\" file=\"" << f << "\"/>\n";
  o << "</Collection>\n</VTKFile>\n";
  core::write_file_atomic(pvd(), o.str());
}

}  // namespace snapshot
