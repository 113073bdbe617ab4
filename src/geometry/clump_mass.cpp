#include "geometry/clump_mass.hpp"

#include <algorithm>
#include <cmath>

namespace geometry {

UnionMassProperties union_mass_properties(const std::vector<Sphere>& spheres) {
  UnionMassProperties p;
  if (spheres.size() == 1) {
    const double r = spheres[0].radius;
    p.volume = 4.0 / 3.0 * M_PI * r * r * r;
    p.centre_of_mass = spheres[0].centre;
    p.principal_inertia = Eigen::Vector3d::Constant(0.4 * p.volume * r * r);
    p.axes = Eigen::Matrix3d::Identity();
    p.extents = Eigen::Vector3d::Constant(2 * r);
    return p;
  }
  Eigen::Vector3d lo = Eigen::Vector3d::Constant(1e300), hi = -lo;
  double rmin = 1e300;
  for (const auto& s : spheres) {
    lo = lo.cwiseMin(s.centre - Eigen::Vector3d::Constant(s.radius));
    hi = hi.cwiseMax(s.centre + Eigen::Vector3d::Constant(s.radius));
    rmin = std::min(rmin, s.radius);
  }
  const Eigen::Vector3d size = hi - lo;
  const double cell = std::max(rmin / 24.0, size.maxCoeff() / 400.0);
  const int nx = int(std::ceil(size.x() / cell)), ny = int(std::ceil(size.y() / cell)), nz = int(std::ceil(size.z() / cell));
  // moments of the occupied cell centres: count, first and second moments
  double n = 0;
  Eigen::Vector3d m1 = Eigen::Vector3d::Zero();
  Eigen::Matrix3d m2 = Eigen::Matrix3d::Zero();
#pragma omp parallel
  {
    double ln = 0;
    Eigen::Vector3d l1 = Eigen::Vector3d::Zero();
    Eigen::Matrix3d l2 = Eigen::Matrix3d::Zero();
#pragma omp for schedule(static)
    for (int k = 0; k < nz; ++k)
      for (int j = 0; j < ny; ++j)
        for (int i = 0; i < nx; ++i) {
          const Eigen::Vector3d c = lo + cell * Eigen::Vector3d(i + 0.5, j + 0.5, k + 0.5);
          bool inside = false;
          for (const auto& s : spheres)
            if ((c - s.centre).squaredNorm() <= s.radius * s.radius) {
              inside = true;
              break;
            }
          if (!inside) continue;
          ln += 1;
          l1 += c;
          l2 += c * c.transpose();
        }
#pragma omp critical
    {
      n += ln;
      m1 += l1;
      m2 += l2;
    }
  }
  const double dv = cell * cell * cell;
  p.cell = cell;
  p.volume = n * dv;
  p.centre_of_mass = m1 / n;
  // second moment about the centre of mass, plus each cell's own (cell² / 12 per axis)
  const Eigen::Matrix3d cov = m2 / n - p.centre_of_mass * p.centre_of_mass.transpose() +
                              Eigen::Matrix3d::Identity() * (cell * cell / 12.0);
  const Eigen::Matrix3d inertia = p.volume * (cov.trace() * Eigen::Matrix3d::Identity() - cov);
  Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> eig(inertia);
  p.principal_inertia = eig.eigenvalues();
  p.axes = eig.eigenvectors();
  if (p.axes.determinant() < 0) p.axes.col(2) *= -1;
  // extents along the principal axes
  Eigen::Vector3d emin = Eigen::Vector3d::Constant(1e300), emax = -emin;
  for (const auto& s : spheres) {
    const Eigen::Vector3d c = p.axes.transpose() * (s.centre - p.centre_of_mass);
    emin = emin.cwiseMin(c - Eigen::Vector3d::Constant(s.radius));
    emax = emax.cwiseMax(c + Eigen::Vector3d::Constant(s.radius));
  }
  p.extents = emax - emin;
  return p;
}

std::vector<Sphere> to_principal_frame(const std::vector<Sphere>& spheres, const UnionMassProperties& props) {
  std::vector<Sphere> out;
  for (const auto& s : spheres) out.push_back({props.axes.transpose() * (s.centre - props.centre_of_mass), s.radius});
  return out;
}

}  // namespace geometry
