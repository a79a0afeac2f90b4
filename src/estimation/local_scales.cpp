// Radii of curvature from the normals, and the II normals at each surfel's local length.
#include "dlap/estimation/local_scales.h"

#include <Eigen/Core>
#include <algorithm>
#include <cmath>
#include <cstdint>
#include <limits>
#include <map>
#include <memory>

#include <CGAL/property_map.h>

#include "dlap/estimation/normal_estimation.h"
#include "dlap/internal/surface_walk.h"
#include "dlap/support/parallel.h"
#include "dlap/support/scale_rules.h"

namespace dlap {
namespace {

Eigen::Vector3d unit(const Vector_3& v) {
  const Eigen::Vector3d e = internal::to_eigen(v);
  const double norm = e.norm();
  return norm > 0 ? Eigen::Vector3d(e / norm) : e;
}

void fill_length_distribution(Normals_info& info, const std::vector<double>& ell, double L, double h) {
  std::map<double, std::size_t> count;
  for (const double l : ell) ++count[l];
  set_local_length_distribution(info, count, L, h);
}

}  // namespace

std::vector<double> estimate_curvature_radii(const Digital_surface& surface, const Named_parameters& np) {
  if (!surface.has_normals()) throw Input_error("curvature radii: the surface has no estimated normals (estimate_normals())");
  const Named_parameters scaled = with_length_scale_of(surface, np);
  const double h = surface.sampling_step();
  const std::size_t n = surface.number_of_surfels();
  const internal::Quad_neighbours next = internal::quad_neighbours(surface.mesh());
  std::vector<Eigen::Vector3d> centre(n), normal(n);
  const auto centroids = surface.centroid_map();
  const auto normals = surface.normal_map();
  for (std::size_t i = 0; i < n; ++i) {
    centre[i] = internal::to_eigen(centroids[Digital_surface::face(i)]);
    normal[i] = unit(normals[Digital_surface::face(i)]);
  }
  std::vector<double> rho(n, std::numeric_limits<double>::infinity());
  internal::Per_thread<internal::Surface_walk> walks;
  auto measure = [&](std::size_t begin, std::size_t end) {
    internal::Surface_walk& walk = walks.local();
    for (std::size_t s = begin; s < end; ++s) {
      const double r = std::min(scaled_radius(Scale_rule_defaults::radius_k, h, length_scale_at(scaled, h, s)),
                                Scale_rule_defaults::curvature_radius_neighbourhood_steps * h);
      const Eigen::Vector3d& p = centre[s];
      const Eigen::Vector3d& u = normal[s];
      double turn = 0.0, spread = 0.0;
      const std::size_t reached = walk.walk(next, std::uint32_t(s), [&](std::uint32_t f) {
        const Eigen::Vector3d d = centre[f] - p;
        if (d.squaredNorm() > r * r) return false;
        turn += (normal[f] - u).squaredNorm();
        spread += d.squaredNorm() - std::pow(d.dot(u), 2);
        return true;
      });
      if (reached >= 3 && turn > 0.0 && spread > 0.0) rho[s] = std::sqrt(spread / turn);
    }
  };
  if (scaled.parallel_or(true))
    internal::parallel_for_ranges(n, 256, measure);
  else
    measure(0, n);
  return rho;
}

void set_local_length_distribution(Normals_info& info, const std::map<double, std::size_t>& surfels_at_length, double L,
                                   double h) {
  if (surfels_at_length.empty()) return;
  std::size_t n = 0;
  for (const auto& [l, count] : surfels_at_length) n += count;
  info.least_local_length = surfels_at_length.begin()->first;
  info.largest_local_length = surfels_at_length.rbegin()->first;
  std::size_t before = 0;  // the median: the value at position n / 2 of the sorted lengths
  for (const auto& [l, count] : surfels_at_length) {
    if (before + count > n / 2) {
      info.median_local_length = l;
      break;
    }
    before += count;
  }
  const double smallest = std::min(L, Scale_rule_defaults::local_length_smallest_steps * h);
  info.reduced_local_length = info.smallest_local_length = 0;
  for (const auto& [l, count] : surfels_at_length) {
    info.reduced_local_length += l < L ? count : 0;
    info.smallest_local_length += L > smallest && l <= smallest ? count : 0;
  }
}

std::vector<double> local_length_scales(const Digital_surface& surface, const Named_parameters& np) {
  const Named_parameters scaled = with_length_scale_of(surface, np);
  const double h = surface.sampling_step();
  std::vector<double> ell(surface.number_of_surfels());
  for (std::size_t i = 0; i < ell.size(); ++i) ell[i] = length_scale_at(scaled, h, i);
  return ell;
}

Normals_info estimate_normals_at_local_scales(Digital_surface& surface, const Named_parameters& np, std::size_t passes,
                                              std::vector<double>* ii_mean_curvatures) {
  if (np.radius_value())
    throw Input_error("local scales: an absolute radius leaves nothing to choose per surfel (give radius_k or the length scale)");
  if (passes == 0) throw Input_error("local scales: at least one pass is needed");
  const Named_parameters global = with_length_scale_of(surface, np).curvature_radii(nullptr);
  const double L = *global.length_scale_value(), h = surface.sampling_step();
  const std::size_t n = surface.number_of_surfels();
  // The progress of the passes + 1 normal estimations, as one.
  const auto& report = np.callback_value();
  auto stage = [&](std::size_t k) {
    if (!report || !*report) return global;
    return global.callback([f = *report, k, total = double(passes + 1)](double x) { return f((double(k) + x) / total); });
  };
  std::vector<Vector_3> normals(n);
  std::vector<double> curvatures(n, 0.0);  // Ĥ_II at each surfel's ball, from the same passes
  auto curvature_map = CGAL::make_property_map(curvatures);
  II_summary ii = estimate_ii_normals(surface, CGAL::make_property_map(normals), curvature_map, stage(0));
  std::vector<double> ell(n, L);
  // The normals so far into the surface, with what produced them.
  auto store = [&](std::size_t passes_done) {
    ii.fallbacks = std::size_t(std::count(ii.repairs.begin(), ii.repairs.end(), Normal_repair::trivial));
    ii.repaired = std::size_t(std::count(ii.repairs.begin(), ii.repairs.end(), Normal_repair::smaller_ball));
    ii.oriented_by_trivial = std::size_t(std::count(ii.repairs.begin(), ii.repairs.end(), Normal_repair::oriented_by_trivial));
    internal::store_estimated_normals(surface, [&](Digital_surface::Normal_map map) {
      for (std::size_t i = 0; i < n; ++i) put(map, Digital_surface::face(i), normals[i]);
      Normals_info info = ii_normals_info(ii);
      info.local_scale_passes = passes_done;
      fill_length_distribution(info, ell, L, h);
      return info;
    });
    record_normal_repairs(surface, ii);
  };
  store(0);
  std::shared_ptr<const std::vector<double>> rho;
  std::size_t pass = 1;
  for (; pass <= passes; ++pass) {
    std::vector<double> radii = estimate_curvature_radii(surface, rho ? global.curvature_radii(rho) : global);
    if (rho)
      for (std::size_t i = 0; i < n; ++i) radii[i] = std::min(radii[i], (*rho)[i]);
    rho = std::make_shared<const std::vector<double>>(std::move(radii));
    // Only the surfels whose ball changed are estimated again.
    std::vector<char> unchanged(n);
    std::size_t changed = 0;
    for (std::size_t i = 0; i < n; ++i) {
      const double l = local_length_scale(L, (*rho)[i], h);
      unchanged[i] = l == ell[i];
      changed += l != ell[i];
      ell[i] = l;
    }
    if (changed == 0) break;
    const II_summary local = internal::estimate_ii<false>(surface, CGAL::make_property_map(normals), &curvature_map,
                                                          stage(pass).curvature_radii(rho), &unchanged);
    for (std::size_t i = 0; i < n; ++i)
      if (!unchanged[i]) ii.repairs[i] = local.repairs[i], ii.radii[i] = local.radii[i];
    ii.min_ball_volume_fraction = std::min(ii.min_ball_volume_fraction, local.min_ball_volume_fraction);
    ii.max_ball_volume_fraction = std::max(ii.max_ball_volume_fraction, local.max_ball_volume_fraction);
    store(pass);
  }
  if (surface.normals_info().local_scale_passes != std::min(pass, passes)) store(std::min(pass, passes));
  surface.set_curvature_radii(rho);
  if (ii_mean_curvatures) *ii_mean_curvatures = std::move(curvatures);
  if (report && *report) (*report)(1.0);
  return surface.normals_info();
}

}  // namespace dlap
