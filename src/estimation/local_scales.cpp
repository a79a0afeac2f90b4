// Radii of curvature from the normals, and the II normals at each surfel's local length.
#include "dlap/estimation/local_scales.h"

#include <Eigen/Core>
#include <Eigen/Cholesky>
#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>
#include <cstdint>
#include <limits>
#include <map>
#include <memory>
#include <utility>

#include <CGAL/property_map.h>

#include "dlap/estimation/corrected_curvature.h"
#include "dlap/estimation/normal_estimation.h"
#include "dlap/internal/ball_sums.h"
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

// The surfels' centroids and unit normals, in surfel order, for the walks.
std::pair<std::vector<Eigen::Vector3d>, std::vector<Eigen::Vector3d>> centres_and_unit_normals(const Digital_surface& surface) {
  const std::size_t n = surface.number_of_surfels();
  std::vector<Eigen::Vector3d> centre(n), normal(n);
  const auto centroids = surface.centroid_map();
  const auto normals = surface.normal_map();
  for (std::size_t i = 0; i < n; ++i) {
    centre[i] = internal::to_eigen(centroids[Digital_surface::face(i)]);
    normal[i] = unit(normals[Digital_surface::face(i)]);
  }
  return {std::move(centre), std::move(normal)};
}

void fill_length_distribution(Normals_info& info, const std::vector<double>& ell, double L, double h) {
  std::map<double, std::size_t> count;
  for (const double l : ell) ++count[l];
  set_local_length_distribution(info, count, L, h);
}

// cnc's Ĥ at one surfel in four (those at even coordinates along both axes of their plane: a
// 2 × 2 sub-lattice on every face orientation), with the balls of `np`; `sampled` says which.
std::vector<double> sampled_cnc_mean_curvatures(const Digital_surface& surface, const Named_parameters& np,
                                                std::vector<char>& sampled) {
  const std::size_t n = surface.number_of_surfels();
  const double h = surface.sampling_step();
  const auto cells = surface.surfel_map();
  sampled.assign(n, 0);
  for (std::size_t i = 0; i < n; ++i) {
    const Surfel& c = cells[Digital_surface::face(i)];
    const int a = (c.axis + 1) % 3, b = (c.axis + 2) % 3;
    sampled[i] = (c.voxel[a] % 2 == 0) && (c.voxel[b] % 2 == 0);
  }
  std::vector<double> m0(n, 0.0), m1(n, 0.0), radius(n);
  compute_constant_corrected_measures(surface.mesh(), surface.normal_map(), CGAL::make_property_map(m0),
                                      CGAL::make_property_map(m1));
  double mean_radius = 0.0;
  for (std::size_t i = 0; i < n; ++i) {
    radius[i] = radius_or_rule_at(np, h, Scale_rule_defaults::radius_k, i);
    mean_radius += radius[i] / double(n);
  }
  const internal::Ball_sums balls(surface, m0, m1, mean_radius);
  std::vector<double> H(n, 0.0);
  internal::Per_thread<internal::Surface_walk> walks;
  auto measure = [&](std::size_t begin, std::size_t end) {
    internal::Surface_walk& walk = walks.local();
    for (std::size_t k = begin; k < end; ++k) {
      const std::size_t s = balls.order()[k];
      if (!sampled[s]) continue;
      const internal::Ball_sums::Sums sums = balls.at(k, radius[s], walk);
      // A ball of too small an area gives no Ĥ (cnc's own test); it is not fitted.
      if (sums.m0 >= corrected_curvature_small_area * M_PI * radius[s] * radius[s])
        H[s] = sums.m1 / (2.0 * sums.m0);
      else
        sampled[s] = 0;
    }
  };
  if (np.parallel_or(true))
    internal::parallel_for_ranges(n, 256, measure);
  else
    measure(0, n);
  return H;
}

}  // namespace

Surface_derivatives estimate_surface_derivatives(const Digital_surface& surface, const std::vector<double>& field, double radius,
                                                 const Named_parameters& np, const std::vector<char>* known) {
  if (!surface.has_normals()) throw Input_error("surface derivatives: the surface has no estimated normals (estimate_normals())");
  const std::size_t n = surface.number_of_surfels();
  if (field.size() != n || (known && known->size() != n)) throw Input_error("surface derivatives: one value per surfel is needed");
  require_positive(radius, "the radius of the fitted neighbourhood");
  const double r = radius, r2 = r * r * (1 + 1e-9);  // centroids at exactly r count, at any scale
  const internal::Quad_neighbours next = internal::quad_neighbours(surface.mesh());
  const auto [centre, normal] = centres_and_unit_normals(surface);
  using Vector6 = Eigen::Matrix<double, 6, 1>;
  using Matrix6 = Eigen::Matrix<double, 6, 6>;
  Surface_derivatives out{std::vector<double>(n, 0.0), std::vector<double>(n, 0.0)};
  internal::Per_thread<internal::Surface_walk> walks;
  auto measure = [&](std::size_t begin, std::size_t end) {
    internal::Surface_walk& walk = walks.local();
    for (std::size_t s = begin; s < end; ++s) {
      const Eigen::Vector3d& p = centre[s];
      const Eigen::Vector3d& u = normal[s];
      // f ≈ c + g · x + x^T Q x / 2 in a tangent basis at s, coordinates over r (a well-scaled
      // normal matrix at every size).
      const Eigen::Vector3d t1 = u.unitOrthogonal(), t2 = u.cross(t1);
      Matrix6 gram = Matrix6::Zero();
      Vector6 rhs = Vector6::Zero();
      std::size_t fitted = 0;
      walk.walk(next, std::uint32_t(s), [&](std::uint32_t f) {
        const Eigen::Vector3d d = centre[f] - p;
        if (d.squaredNorm() > r2) return false;
        if (known && !(*known)[f]) return true;  // walked across, not fitted
        ++fitted;
        const double x = d.dot(t1) / r, y = d.dot(t2) / r;
        Vector6 row;
        row << 1.0, x, y, 0.5 * x * x, x * y, 0.5 * y * y;
        gram.noalias() += row * row.transpose();
        rhs.noalias() += row * field[f];
        return true;
      });
      if (fitted < 12) continue;  // twice the unknowns, else the fit is left at 0
      const Eigen::LDLT<Matrix6> fit(gram);
      if (fit.info() != Eigen::Success || !(fit.rcond() > 1e-10)) continue;
      const Vector6 c = fit.solve(rhs);
      out.gradient_norm[s] = std::hypot(c[1], c[2]) / r;
      out.laplacian[s] = (c[3] + c[5]) / (r * r);
    }
  };
  if (np.parallel_or(true))
    internal::parallel_for_ranges(n, 256, measure);
  else
    measure(0, n);
  return out;
}

std::vector<double> estimate_curvature_radii(const Digital_surface& surface, const Named_parameters& np) {
  if (!surface.has_normals()) throw Input_error("curvature radii: the surface has no estimated normals (estimate_normals())");
  const Named_parameters scaled = with_length_scale_of(surface, np);
  const double h = surface.sampling_step();
  const std::size_t n = surface.number_of_surfels();
  const internal::Quad_neighbours next = internal::quad_neighbours(surface.mesh());
  const auto [centre, normal] = centres_and_unit_normals(surface);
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
  const Named_parameters scaled = with_feature_scales_of(surface, np);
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
  std::vector<double> curvature_only;  // ρ̂ alone, for ii and jet
  std::size_t pass = 1;
  for (; pass <= passes; ++pass) {
    std::vector<double> radii = estimate_curvature_radii(surface, rho ? global.curvature_radii(rho) : global);
    if (curvature_only.empty())
      curvature_only = radii;
    else
      for (std::size_t i = 0; i < n; ++i) curvature_only[i] = std::min(curvature_only[i], radii[i]);
    // Shorter where Ĥ varies faster than the normals turn: Ĥ is cnc's at its default balls of the
    // current lengths, at one surfel in four (the fit over 6 grid steps still holds about 28).
    const Named_parameters current = parameters::length_scale(L).curvature_radii(rho).parallel(global.parallel_or(true));
    std::vector<char> sampled;
    const std::vector<double> H = sampled_cnc_mean_curvatures(surface, current, sampled);
    const Surface_derivatives dH = estimate_surface_derivatives(
        surface, H, Scale_rule_defaults::curvature_variation_neighbourhood_steps * h, current, &sampled);
    for (std::size_t i = 0; i < n; ++i) radii[i] = feature_radius(radii[i], dH.gradient_norm[i], dH.laplacian[i], L);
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
  surface.set_curvature_radii(std::make_shared<const std::vector<double>>(std::move(curvature_only)));
  surface.set_feature_radii(rho);
  if (ii_mean_curvatures) *ii_mean_curvatures = std::move(curvatures);
  if (report && *report) (*report)(1.0);
  return surface.normals_info();
}

}  // namespace dlap
