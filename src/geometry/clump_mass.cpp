#include "geometry/clump_mass.hpp"

#include <algorithm>
#include <cmath>
#include <vector>

namespace geometry {

namespace {
IntegrationLimits g_limits;
}  // namespace

void set_integration_limits(const IntegrationLimits& limits) { g_limits = limits; }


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
  // cell: fine enough for the smallest sphere, coarse enough that the grid holds at most 64
  // million cells (400³) and that marking every sphere's cells stays within ~1e9 visits (many
  // small, spread-out spheres)
  double sphere_boxes = 0;
  for (const auto& s : spheres) sphere_boxes += std::pow(2 * s.radius, 3);
  const IntegrationLimits& lim = g_limits;
  const double cell = std::max({rmin / lim.cells_per_radius, std::cbrt(size.prod() / lim.max_cells),
                                std::cbrt(sphere_boxes / lim.max_visits)});
  const int nx = int(std::ceil(size.x() / cell)), ny = int(std::ceil(size.y() / cell)), nz = int(std::ceil(size.z() / cell));
  // moments of the occupied cell centres: count, first and second moments. Per z slab, each
  // sphere crossing it marks its cells (cost: the spheres' own cells, not cells x spheres),
  // then the slab's marked cells are summed in i, j order.
  double n = 0;
  Eigen::Vector3d m1 = Eigen::Vector3d::Zero();
  Eigen::Matrix3d m2 = Eigen::Matrix3d::Zero();
#pragma omp parallel
  {
    double ln = 0;
    Eigen::Vector3d l1 = Eigen::Vector3d::Zero();
    Eigen::Matrix3d l2 = Eigen::Matrix3d::Zero();
    std::vector<unsigned char> inside(std::size_t(nx) * std::size_t(ny));
#pragma omp for schedule(static)
    for (int k = 0; k < nz; ++k) {
      std::fill(inside.begin(), inside.end(), 0);
      const double z = lo.z() + cell * (k + 0.5);
      for (const auto& s : spheres) {
        const double dz = z - s.centre.z(), r2 = s.radius * s.radius;
        if (dz * dz > r2) continue;
        const double reach = std::sqrt(r2 - dz * dz);
        const auto first = [&](double from, double o) { return std::max(0, int(std::floor((from - o) / cell - 0.5))); };
        const int i0 = first(s.centre.x() - reach, lo.x()), j0 = first(s.centre.y() - reach, lo.y());
        const int i1 = std::min(nx - 1, int(std::ceil((s.centre.x() + reach - lo.x()) / cell))),
                  j1 = std::min(ny - 1, int(std::ceil((s.centre.y() + reach - lo.y()) / cell)));
        for (int j = j0; j <= j1; ++j)
          for (int i = i0; i <= i1; ++i) {
            const Eigen::Vector3d c = lo + cell * Eigen::Vector3d(i + 0.5, j + 0.5, k + 0.5);
            if ((c - s.centre).squaredNorm() <= r2) inside[std::size_t(j) * std::size_t(nx) + std::size_t(i)] = 1;
          }
      }
      for (int j = 0; j < ny; ++j)
        for (int i = 0; i < nx; ++i) {
          if (!inside[std::size_t(j) * std::size_t(nx) + std::size_t(i)]) continue;
          const Eigen::Vector3d c = lo + cell * Eigen::Vector3d(i + 0.5, j + 0.5, k + 0.5);
          ln += 1;
          l1 += c;
          l2 += c * c.transpose();
        }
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

std::size_t connected_pieces(const std::vector<Sphere>& spheres, std::size_t* apart) {
  std::vector<std::size_t> parent(spheres.size());
  for (std::size_t i = 0; i < parent.size(); ++i) parent[i] = i;
  const auto root = [&](std::size_t i) {
    while (parent[i] != i) i = parent[i] = parent[parent[i]];
    return i;
  };
  std::size_t pieces = spheres.size();
  for (std::size_t i = 0; i < spheres.size(); ++i)
    for (std::size_t j = i + 1; j < spheres.size(); ++j) {
      const double reach = spheres[i].radius + spheres[j].radius;
      if ((spheres[i].centre - spheres[j].centre).squaredNorm() >= reach * reach) continue;
      const std::size_t a = root(i), b = root(j);
      if (a != b) parent[b] = a, --pieces;
    }
  if (apart)
    for (std::size_t i = 1; i < spheres.size(); ++i)
      if (root(i) != root(0)) {
        *apart = i;
        break;
      }
  return pieces;
}

std::vector<Sphere> to_principal_frame(const std::vector<Sphere>& spheres, const UnionMassProperties& props) {
  std::vector<Sphere> out;
  for (const auto& s : spheres) out.push_back({props.axes.transpose() * (s.centre - props.centre_of_mass), s.radius});
  return out;
}

}  // namespace geometry
