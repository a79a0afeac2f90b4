/// \file
/// Normal estimators and surfel measures on the digital surface (METHOD §3).
///
/// Every estimator takes a Digital_surface and writes a face property map (a writable map
/// from Face_index to Vector_3), with unit normals pointing outward:
///  - estimate_trivial_normals: n_s = σ e_i;
///  - estimate_true_normals: the normal of the true surface at ξ(ṡ) (implicit shapes, meshes);
///  - estimate_ii_normals: Integral Invariants (Coeurjolly, Lachaud, Levallois 2014), with the
///    II mean curvature Ĥ_II from the same pass; exact row sums, O((R/h)^2) per surfel;
///  - estimate_ii_normals_brute_force: the same by scanning the ball, O((R/h)^3), the reference;
///  - estimate_jet_normals, estimate_vcm_normals: point-set estimators on the centroids (CGAL's
///    jet fitting; the Voronoi covariance measure of voronoi_covariance.h).
///
/// The usual way is estimate_normals(surface, estimator) or set_true_normals(surface, shape):
/// they store the normals in the surface with the measures μ(s) = h^2 |n̂(s) · n_s|, which the
/// operators and curvature estimators then read from it:
///
///     dlap::Digital_surface surface(dlap::gauss_digitize(shape, h));
///     dlap::estimate_normals(surface);          // II, R = 1.5 L^(2/3) h^(1/3)
///     const dlap::Heat_laplacian L(surface);    // reads surface.measure_map()
#ifndef DLAP_NORMAL_ESTIMATION_H
#define DLAP_NORMAL_ESTIMATION_H

#include "dlap/support/parallel.h"

#include <Eigen/Eigenvalues>
#include <algorithm>
#include <array>
#include <atomic>
#include <cmath>
#include <cstdint>
#include <functional>
#include <map>
#include <memory>
#include <string>
#include <tuple>
#include <vector>

#include "dlap/volume/binary_volume.h"
#include "dlap/surface/digital_surface.h"
#include "dlap/support/errors.h"
#include "dlap/support/kernel.h"
#include "dlap/support/named_parameters.h"

namespace dlap {

/// How the II normal of a surfel was obtained (estimate_ii_normals(), "normal repair").
enum class Normal_repair : std::uint8_t {
  none = 0,                 ///< the ball of radius R gave a consistent normal
  smaller_ball = 1,         ///< the ball of radius R did not; a smaller one did (its radius is recorded)
  oriented_by_trivial = 2,  ///< no ball gave one oriented clearly: the largest's with a clear direction, turned towards n_s
  trivial = 3               ///< no ball had a clear smallest direction (or the covariance was degenerate): n_s
};

/// What estimate_ii_normals() did.
struct II_summary {
  double radius = 0.0;          ///< R used
  std::size_t fallbacks = 0;    ///< surfels given their trivial normal (Normal_repair::trivial)
  std::size_t repaired = 0;     ///< surfels whose normal came from a smaller ball (Normal_repair::smaller_ball)
  std::size_t oriented_by_trivial = 0;  ///< surfels whose normal was turned towards n_s (Normal_repair::oriented_by_trivial)
  double smallest_radius = 0.0;  ///< the smallest ball radius the repair may use (a length; R when it is off)
  double min_ball_volume_fraction = 1.0;  ///< min over surfels of |X_R| h^3 / (4/3 π R^3), at R
  double max_ball_volume_fraction = 0.0;  ///< max over surfels of the same
  /// Per surfel (surfel order): how its normal was obtained. Filled by estimate_ii_normals.
  std::vector<Normal_repair> repairs;
  /// Per surfel (surfel order): the radius of the ball its normal came from (a length; 0 for
  /// Normal_repair::trivial).
  std::vector<double> radii;
};

/// The II radius for step h: parameters radius (absolute) or R = k L^(2/3) h^(1/3) (k =
/// radius_k, default `default_k`: 2 for Ĥ_II and VCM, 1.5 for the II normals; L = length_scale,
/// default 1: the article's rule; the estimators pass the surface's L, with_length_scale_of).
/// Throws Input_error if R is not finite or R < h (the ball would hold a handful of voxels).
inline double ii_radius(double h, const Named_parameters& np = {}, double default_k = Scale_rule_defaults::ii_radius_k) {
  const double R = radius_or_rule(np, h, default_k);
  if (!(R > 0.0) || !std::isfinite(R)) throw Input_error("the II radius must be a positive finite number");
  if (R < h)
    throw Input_error("the II radius R = " + number_text(R) + " is smaller than the grid step h = " + number_text(h) +
                      "; use R >= h (for instance --radius-k with R = k L^(2/3) h^(1/3) >= h)");
  return R;
}

namespace internal {

// The h of the II radius rule and of the moments: Digital_surface::sampling_step() (the grid
// step of cubes, the largest voxel size of anisotropic voxels).
inline double ii_length_unit(const Digital_surface& surface) { return surface.sampling_step(); }

// Integer moments of X_R about the voxel m (the inside/outside voxel of the surfel with the
// lower coordinate along its axis), in voxel units: count, Σ d, Σ d d^T (xx, xy, xz, yy, yz, zz).
struct Ball_moments {
  std::int64_t count = 0;
  std::array<std::int64_t, 3> first{0, 0, 0};
  std::array<std::int64_t, 6> second{0, 0, 0, 0, 0, 0};
};

// A digital ball of radius rho (in voxels) around the point c + e / 2 (e in {0, 1}^3): voxel
// c + d is in it iff |2d - e|^2 <= 4 rho^2 (doubled coordinates keep the test exact). With
// e = e_axis and c the lower voxel of a surfel, it is the ball around the surfel centroid;
// with e = 0, the ball around the voxel c. Stored as rows along x: for each (dy, dz), the
// range [x0, x1] of dx.
struct Ball_rows {
  struct Row {
    int dy, dz, x0, x1;
  };
  std::vector<Row> rows;
  std::array<int, 3> e{0, 0, 0};
  double rho = 0.0;
  std::array<double, 3> scale{1.0, 1.0, 1.0};  // voxel size / h along each axis (anisotropic voxels)
  bool anisotropic = false;
  std::array<int, 3> reach{0, 0, 0};  // max |d| component along each axis

  // Cubes: the ball of radius rho voxels.
  Ball_rows(double radius, const std::array<int, 3>& offset) : e(offset), rho(radius) {
    const int r = int(std::ceil(rho)) + 1;
    reach = {r, r, r};
    build();
  }
  // Voxels of sizes scale[a] (in units of a length g): the ball of radius rho g, an ellipsoid
  // of semi-axes rho / scale[a] in voxels.
  Ball_rows(double radius, const std::array<int, 3>& offset, const std::array<double, 3>& voxel_scale)
      : e(offset), rho(radius), scale(voxel_scale), anisotropic(true) {
    for (int a = 0; a < 3; ++a) reach[a] = int(std::ceil(rho / scale[a])) + 1;
    build();
  }
  bool contains(int dx, int dy, int dz) const {
    double rx = 2.0 * dx - e[0], ry = 2.0 * dy - e[1], rz = 2.0 * dz - e[2];
    if (anisotropic) rx *= scale[0], ry *= scale[1], rz *= scale[2];
    return rx * rx + ry * ry + rz * rz <= 4.0 * rho * rho;
  }

 private:
  void build() {
    for (int dz = -reach[2]; dz <= reach[2]; ++dz)
      for (int dy = -reach[1]; dy <= reach[1]; ++dy) {
        int x0 = -reach[0], x1 = reach[0];
        while (x0 <= x1 && !contains(x0, dy, dz)) ++x0;
        while (x1 >= x0 && !contains(x1, dy, dz)) --x1;
        if (x0 <= x1) rows.push_back({dy, dz, x0, x1});
      }
  }
};

// Runs of inside voxels along x for every row (y, z) of a volume, in box coordinates.
class Row_runs {
 public:
  template <class Storage>
  explicit Row_runs(const Binary_volume<Storage>& volume) : dims_(volume.dims()) {
    const std::size_t nx = std::size_t(dims_[0]), rows = std::size_t(dims_[1]) * std::size_t(dims_[2]);
    offsets_.assign(rows + 1, 0);
    for (std::size_t r = 0; r < rows; ++r) {
      const std::size_t base = r * nx;
      bool inside = false;
      for (std::size_t x = 0; x < nx; ++x) {
        const bool v = volume.at(base + x);
        if (v && !inside) runs_.push_back({int(x), 0});
        if (!v && inside) runs_.back()[1] = int(x) - 1;
        inside = v;
      }
      if (inside) runs_.back()[1] = int(nx) - 1;
      offsets_[r + 1] = runs_.size();
    }
  }

  // The same for balls of one row of centres: k centres (xs[j], my, mz) with increasing xs, row
  // (y, z), x in [xs[j] + dx0, xs[j] + dx1]: the row's runs are found once and walked forward,
  // shared by the k balls. Each ball gets the sums accumulate() would give it.
  void accumulate_along(int y, int z, int dx0, int dx1, const int* xs, std::size_t k, int my, int mz,
                        Ball_moments* m) const {
    if (y < 0 || z < 0 || y >= dims_[1] || z >= dims_[2]) return;
    const std::size_t r = std::size_t(y) + std::size_t(dims_[1]) * std::size_t(z);
    const std::size_t end = offsets_[r + 1];
    std::size_t i = offsets_[r];
    for (std::size_t j = 0; j < k; ++j) {
      const int x0 = std::max(xs[j] + dx0, 0), x1 = std::min(xs[j] + dx1, dims_[0] - 1);
      while (i < end && runs_[i][1] < x0) ++i;  // x0 only grows with j
      std::int64_t c = 0, sx = 0, sxx = 0;
      for (std::size_t q = i; q < end && runs_[q][0] <= x1; ++q) add_run(q, x0, x1, xs[j], c, sx, sxx);
      add_row(c, sx, sxx, y - my, z - mz, m[j]);
    }
  }

  // Adds the moments of the inside voxels of row (y, z) with x in [x0, x1] (box coordinates),
  // relative to the voxel (mx, my, mz).
  void accumulate(int y, int z, int x0, int x1, int mx, int my, int mz, Ball_moments& m) const {
    if (y < 0 || z < 0 || y >= dims_[1] || z >= dims_[2]) return;
    x0 = std::max(x0, 0);
    x1 = std::min(x1, dims_[0] - 1);
    const std::size_t r = std::size_t(y) + std::size_t(dims_[1]) * std::size_t(z);
    std::int64_t c = 0, sx = 0, sxx = 0;
    // The runs are disjoint and in order: start at the first that ends at or after x0 (a row of
    // a porous sample holds many runs, a ball's row meets one or two), stop past x1.
    // Halving by conditional moves: which half holds it is unpredictable, a branch would miss.
    std::size_t first = offsets_[r], count = offsets_[r + 1] - first;
    while (count > 0) {
      const std::size_t half = count / 2;
      const bool right = runs_[first + half][1] < x0;
      first = right ? first + half + 1 : first;
      count = right ? count - half - 1 : half;
    }
    for (std::size_t i = first; i < offsets_[r + 1] && runs_[i][0] <= x1; ++i) add_run(i, x0, x1, mx, c, sx, sxx);
    add_row(c, sx, sxx, y - my, z - mz, m);
  }

 private:
  // Sums of 1, x - mx, (x - mx)^2 over run i ∩ [x0, x1].
  void add_run(std::size_t i, int x0, int x1, int mx, std::int64_t& c, std::int64_t& sx, std::int64_t& sxx) const {
    const std::int64_t a = std::max(runs_[i][0], x0) - mx, b = std::min(runs_[i][1], x1) - mx;
    if (a > b) return;  // [x0, x1] clipped away by the box
    c += b - a + 1;
    sx += (b * (b + 1) - (a - 1) * a) / 2;
    sxx += (b * (b + 1) * (2 * b + 1) - (a - 1) * a * (2 * a - 1)) / 6;
  }
  // The row's moments at offsets (dy, dz) from the centre.
  static void add_row(std::int64_t c, std::int64_t sx, std::int64_t sxx, std::int64_t dy, std::int64_t dz, Ball_moments& m) {
    if (c == 0) return;
    m.count += c;
    m.first[0] += sx;
    m.first[1] += dy * c;
    m.first[2] += dz * c;
    m.second[0] += sxx;
    m.second[1] += dy * sx;
    m.second[2] += dz * sx;
    m.second[3] += dy * dy * c;
    m.second[4] += dy * dz * c;
    m.second[5] += dz * dz * c;
  }

 private:
  std::array<int, 3> dims_;
  std::vector<std::size_t> offsets_;
  std::vector<std::array<int, 2>> runs_;
};

// The voxel m of a surfel: the lower of its two voxels along its axis.
inline Lattice_point lower_voxel(const Surfel& s) {
  Lattice_point m = s.voxel;
  if (s.sign < 0) m[s.axis] -= 1;
  return m;
}

struct II_estimate {
  Eigen::Vector3d normal;
  double mean_curvature;
  double volume;  // h^3 |X_R|
  bool fallback;
  bool separated;   // a clear smallest direction: λ0 <= ii_separation_ratio λ1
  bool consistent;  // separated, oriented clearly by ṡ - b, and on the surfel's side (n̂ · n_s > 0)
};

// A ball on one sheet of a smooth surface has λ0 / λ1 <= 0.3 (a half ball: 19/64; a 90° edge:
// 0.54); a ball across a tube thinner than it, or across a gap, has λ0 ≈ λ1 (its two smallest
// directions are across the tube, or along the sheets): the smallest direction is then no normal.
inline constexpr double ii_separation_ratio = 0.7;
// |n̂ · (ṡ - b)| below this many voxels: the centroid b of X_R is too close to ṡ to orient n̂
// (a ball half in each of two facing parts). On one sheet it is 3R/8, on a plate of one voxel 1/2.
inline constexpr double ii_least_centroid_offset = 0.25;

// Centred covariance Σ (d - mean)(d - mean)^T of the moments, in voxel units.
inline Eigen::Matrix3d centred_covariance(const Ball_moments& m, Eigen::Vector3d& mean) {
  const double n = double(m.count);
  mean = Eigen::Vector3d(double(m.first[0]) / n, double(m.first[1]) / n, double(m.first[2]) / n);
  Eigen::Matrix3d J;
  J(0, 0) = double(m.second[0]) - n * mean[0] * mean[0];
  J(0, 1) = J(1, 0) = double(m.second[1]) - n * mean[0] * mean[1];
  J(0, 2) = J(2, 0) = double(m.second[2]) - n * mean[0] * mean[2];
  J(1, 1) = double(m.second[3]) - n * mean[1] * mean[1];
  J(1, 2) = J(2, 1) = double(m.second[4]) - n * mean[1] * mean[2];
  J(2, 2) = double(m.second[5]) - n * mean[2] * mean[2];
  return J;
}

// Normal and Ĥ_II of one surfel (METHOD §3): normal = eigenvector of the smallest eigenvalue
// of J (its scale h^5 does not change it), oriented along `outward` (ṡ - b, or the trivial
// normal when that is ambiguous); Ĥ_II = 8/(3R) - 4V/(πR^4) with V = h^3 count.
inline II_estimate ii_from_covariance(const Eigen::Matrix3d& J, const Eigen::Vector3d& outward, double count,
                                      const Surfel& s, double h, double R) {
  II_estimate e;
  e.volume = count * h * h * h;
  e.mean_curvature = 8.0 / (3.0 * R) - 4.0 * e.volume / (M_PI * R * R * R * R);
  Eigen::Vector3d trivial = Eigen::Vector3d::Zero();
  trivial[s.axis] = s.sign;
  const Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> solver(J);
  const Eigen::Vector3d values = solver.eigenvalues();
  const Eigen::Vector3d normal = solver.eigenvectors().col(0);
  e.fallback = !(solver.info() == Eigen::Success) || !normal.allFinite() || !(count > 0) ||
               !(values[1] - values[0] > 1e-12 * std::abs(values[2]));
  e.separated = !e.fallback && values[0] <= ii_separation_ratio * values[1];
  e.consistent = false;
  if (e.fallback) {
    e.normal = trivial;
    return e;
  }
  const double side = normal.dot(outward);
  const double orientation = std::abs(side) > 1e-9 ? side : normal.dot(trivial);
  e.normal = orientation < 0 ? Eigen::Vector3d(-normal) : normal;
  e.consistent = e.separated && std::abs(side) >= ii_least_centroid_offset && e.normal.dot(trivial) > 0;
  return e;
}

// The ball X_R(s) of every surfel, as its covariance: the one driver of the II normals, Ĥ_II
// and the II principal curvatures. For each surfel i it calls
// visit(i, surfel, J, outward, count), with J the centred covariance in voxel units, `outward`
// the direction that orients the normal and `count` the number of voxels |X_R| (the mean
// of the two balls' counts for II_kernel::dgtal). R is the caller's ii_radius(h, np); throws
// Input_error when the ball is larger than the shape. Parallel and cancellable through
// np.parallel and np.callback. `brute_force` scans the ball's bounding cube instead of summing
// rows of runs (the reference, same integers).
// `only`, when given, lists the surfels to visit (the others are skipped).
template <bool brute_force, class Visit>
void for_each_ii_covariance(const Digital_surface& surface, double R, const Named_parameters& np, const char* what,
                            Visit&& visit, const std::vector<std::size_t>* only = nullptr) {
  const double h = ii_length_unit(surface);
  const double rho = R / h;
  // Anisotropic voxels: the moments are summed in voxels and mapped to units of h, J' = (v / h^3)
  // S J S / h^2 with S = diag(spacing) / h and v the voxel volume, so that the callers' h^5 J'
  // and h^3 |X_R| are the physical covariance and volume, as for cubes.
  const bool anisotropic = !surface.grid().is_isotropic();
  const std::array<double, 3>& spacing = surface.grid().spacing;
  const std::array<double, 3> scale{spacing[0] / h, spacing[1] / h, spacing[2] / h};
  const double volume_scale = scale[0] * scale[1] * scale[2];
  const Binary_volume<>& volume = surface.volume();
  const auto cells = surface.surfel_map();
  const std::size_t surfels = surface.number_of_surfels();
  if (surfels == 0) throw Input_error("the digital surface is empty");
  const std::size_t n = only ? only->size() : surfels;  // the visits, surfel only[j] or j
  auto surfel_of = [only](std::size_t j) { return only ? (*only)[j] : j; };
  {
    // R larger than the object: every ball would cover it whole and measure nothing local.
    Lattice_point lo = cells[Face_index(0)].voxel, hi = lo;
    for (std::size_t i = 0; i < surfels; ++i) {
      const Lattice_point& z = cells[Digital_surface::face(i)].voxel;
      for (int a = 0; a < 3; ++a) lo[a] = std::min(lo[a], z[a]), hi[a] = std::max(hi[a], z[a]);
    }
    double across = 0;  // the largest extent, in voxels of side h (in units of h when anisotropic)
    for (int a = 0; a < 3; ++a) across = std::max(across, double(hi[a] - lo[a] + 1) * (anisotropic ? scale[a] : 1.0));
    if (rho > across)
      throw Input_error("the II radius R = " + number_text(R) + " is larger than the shape (" +
                        number_text(across * h) + " across); use a smaller R");
  }
  const II_kernel kernel = np.ii_kernel_or(II_kernel::centroid);
  auto ball = [&](const std::array<int, 3>& offset) {
    return anisotropic ? Ball_rows(rho, offset, scale) : Ball_rows(rho, offset);
  };
  const Ball_rows centroid_balls[3] = {ball({1, 0, 0}), ball({0, 1, 0}), ball({0, 0, 1})};
  const Ball_rows voxel_ball = ball({0, 0, 0});
  const Eigen::DiagonalMatrix<double, 3> S(scale[0], scale[1], scale[2]);
  // The covariance, orientation and count in units of h (identity for cubes).
  auto visit_in_units_of_h = [&](std::size_t i, const Surfel& s, const Eigen::Matrix3d& J, const Eigen::Vector3d& outward,
                                 double count) {
    if (!anisotropic) return visit(i, s, J, outward, count);
    const Eigen::Matrix3d J_h = volume_scale * (S * J * S);
    visit(i, s, J_h, Eigen::Vector3d(S * outward), volume_scale * count);
  };
  std::unique_ptr<Row_runs> runs;
  if constexpr (!brute_force) runs = std::make_unique<Row_runs>(volume);
  const Lattice_point lower = volume.lower();
  // Moments of X_R for the ball `ball` placed at voxel c, about c.
  auto moments_at = [&](const Lattice_point& c, const Ball_rows& b) {
    const Ball_rows& ball = b;
    Ball_moments moments;
    if constexpr (brute_force) {
      for (int dz = -ball.reach[2]; dz <= ball.reach[2]; ++dz)
        for (int dy = -ball.reach[1]; dy <= ball.reach[1]; ++dy)
          for (int dx = -ball.reach[0]; dx <= ball.reach[0]; ++dx) {
            if (!ball.contains(dx, dy, dz) || !volume.contains({c[0] + dx, c[1] + dy, c[2] + dz})) continue;
            moments.count += 1;
            moments.first[0] += dx, moments.first[1] += dy, moments.first[2] += dz;
            moments.second[0] += dx * dx, moments.second[1] += dx * dy, moments.second[2] += dx * dz;
            moments.second[3] += dy * dy, moments.second[4] += dy * dz, moments.second[5] += dz * dz;
          }
    } else {
      const int cx = c[0] - lower[0], cy = c[1] - lower[1], cz = c[2] - lower[2];
      for (const auto& row : ball.rows) runs->accumulate(cy + row.dy, cz + row.dz, cx + row.x0, cx + row.x1, cx, cy, cz, moments);
    }
    return moments;
  };
  std::atomic<std::size_t> done{0};
  std::atomic<bool> cancelled{false};
  const auto& callback = np.callback_value();
  // The centroid balls of the surfels of one axis whose lower voxels lie on one row (y, z) read
  // the same rows of runs at centres along x: grouped, each ball row's runs are walked once for
  // the group (Row_runs::accumulate_along), with the same integer sums as one ball at a time.
  struct Centre {
    int axis, z, y, x;
    std::size_t i;
    bool operator<(const Centre& o) const { return std::tie(axis, z, y, x) < std::tie(o.axis, o.z, o.y, o.x); }
  };
  auto estimate_grouped = [&](std::size_t first, std::size_t last) {
    std::vector<Centre> centres;
    centres.reserve(last - first);
    for (std::size_t j = first; j < last; ++j) {
      const std::size_t i = surfel_of(j);
      const Surfel s = cells[Digital_surface::face(i)];
      const Lattice_point m = lower_voxel(s);
      centres.push_back({s.axis, m[2] - lower[2], m[1] - lower[1], m[0] - lower[0], i});
    }
    std::sort(centres.begin(), centres.end());
    std::vector<int> xs;
    std::vector<Ball_moments> moments;
    for (std::size_t g = 0, e = 0; g < centres.size() && !cancelled; g = e) {
      const Centre& c = centres[g];
      for (e = g; e < centres.size() && centres[e].axis == c.axis && centres[e].z == c.z && centres[e].y == c.y;) ++e;
      xs.clear();
      for (std::size_t j = g; j < e; ++j) xs.push_back(centres[j].x);
      moments.assign(e - g, Ball_moments{});
      for (const auto& row : centroid_balls[c.axis].rows)
        runs->accumulate_along(c.y + row.dy, c.z + row.dz, row.x0, row.x1, xs.data(), xs.size(), c.y, c.z, moments.data());
      for (std::size_t j = g; j < e; ++j) {
        const Surfel s = cells[Digital_surface::face(centres[j].i)];
        Eigen::Vector3d mean;
        const Eigen::Matrix3d J = centred_covariance(moments[j - g], mean);
        Eigen::Vector3d towards_centroid = -mean;  // ṡ - b, about the lower voxel
        towards_centroid[s.axis] += 0.5;
        visit_in_units_of_h(centres[j].i, s, J, towards_centroid, double(moments[j - g].count));
      }
    }
  };
  auto estimate_range = [&](std::size_t first, std::size_t last) {
    if constexpr (!brute_force) {
      if (kernel == II_kernel::centroid) {
        estimate_grouped(first, last);
        const std::size_t total = done += last - first;
        if (callback && *callback && !(*callback)(double(total) / double(n))) cancelled = true;
        return;
      }
    }
    for (std::size_t j = first; j < last && !cancelled; ++j) {
      const std::size_t i = surfel_of(j);
      const Surfel s = cells[Digital_surface::face(i)];
      Eigen::Vector3d mean;
      if (kernel == II_kernel::centroid) {
        const Ball_moments m = moments_at(lower_voxel(s), centroid_balls[s.axis]);
        const Eigen::Matrix3d J = centred_covariance(m, mean);
        Eigen::Vector3d towards_centroid = -mean;  // ṡ - b, about the lower voxel
        towards_centroid[s.axis] += 0.5;
        visit_in_units_of_h(i, s, J, towards_centroid, double(m.count));
      } else {
        Lattice_point outer = s.voxel;
        outer[s.axis] += s.sign;
        const Ball_moments in = moments_at(s.voxel, voxel_ball), out = moments_at(outer, voxel_ball);
        Eigen::Vector3d mean_out;
        const Eigen::Matrix3d J = 0.5 * (centred_covariance(in, mean) + centred_covariance(out, mean_out));
        Eigen::Vector3d trivial = Eigen::Vector3d::Zero();
        trivial[s.axis] = s.sign;
        visit_in_units_of_h(i, s, J, trivial, 0.5 * double(in.count + out.count));
      }
    }
    const std::size_t total = done += last - first;
    if (callback && *callback && !(*callback)(double(total) / double(n))) cancelled = true;
  };
  if (np.parallel_or(true))
    internal::parallel_for_ranges(n, 256, [&](std::size_t r_begin, std::size_t r_end) { estimate_range(r_begin, r_end); });
  else
    for (std::size_t i = 0; i < n; i += 256) estimate_range(i, std::min(n, i + 256));
  if (cancelled) throw Error(std::string(what) + " cancelled");
}

// The surfels of each II radius: all of them at R without local scales; with them (np carries
// curvature radii), those of each radius k ℓ(s)^(2/3) h^(1/3), largest first. Throws
// Input_error for a radius below h.
inline std::vector<std::pair<double, std::vector<std::size_t>>> ii_radius_groups(const Named_parameters& np, double h,
                                                                                 std::size_t n, double default_k, double R,
                                                                                 const std::vector<char>* skip = nullptr) {
  std::map<double, std::vector<std::size_t>, std::greater<double>> groups;
  for (std::size_t i = 0; i < n; ++i)
    if (!skip || !(*skip)[i]) groups[has_local_radii(np) ? radius_or_rule_at(np, h, default_k, i) : R].push_back(i);
  std::vector<std::pair<double, std::vector<std::size_t>>> result;
  for (auto& [r, surfels] : groups) {
    if (r < h) ii_radius(h, parameters::radius(r));  // the error of a ball below h
    result.emplace_back(r, std::move(surfels));
  }
  return result;
}

// The radii of the repair below R: R / √2, R / 2, ... while above R_min, then R_min (none when
// R <= R_min).
inline std::vector<double> ii_repair_radii(double R, double R_min) {
  std::vector<double> radii;
  for (double r = R / std::sqrt(2.0); R > R_min; r /= std::sqrt(2.0)) {
    radii.push_back(std::max(r, R_min));
    if (r <= R_min) break;
  }
  return radii;
}

// II normals and Ĥ_II (METHOD §3) from the covariances, with the repair: a surfel whose ball of
// radius R gives no consistent normal (II_estimate::consistent) is estimated again with smaller
// balls, down to R_min (Scale_rule_defaults::ii_smallest_radius_steps grid steps), and takes the
// first consistent estimate; where none is, the largest ball's with a clear smallest direction,
// turned towards n_s, or n_s where no ball had one.
// Only the flagged surfels are visited again. No repair with II_kernel::dgtal (DGtal's
// estimator, as it is) or with normal_repair(false).
// `skip`, when given, marks surfels left as they are: not estimated, their normal (and Ĥ_II) not
// written, their repair `none` and not counted (estimate_normals_at_local_scales re-estimates
// only the surfels whose ball changed).
template <bool brute_force, class NormalMap, class CurvatureMap>
II_summary estimate_ii(const Digital_surface& surface, NormalMap normals, CurvatureMap* curvatures, const Named_parameters& np,
                       const std::vector<char>* skip) {
  const double h = ii_length_unit(surface);
  // The normals' ball (K = 1.5 by default): Ĥ_II given with them is at the same radius. With
  // local scales, R is that of L, the largest; each surfel's ball is that of its ℓ(s). Only
  // curvature radii given in `np` count: the surface's go with the normals these replace.
  const Named_parameters scaled =
      with_length_scale_of(surface, np.curvature_radii_value() ? np : np.curvature_radii(nullptr));
  const double R = ii_radius(h, scaled, Scale_rule_defaults::ii_normal_radius_k);
  const std::size_t n = surface.number_of_surfels();
  std::vector<II_estimate> estimates(n);
  II_summary summary;
  summary.radius = R;
  summary.repairs.assign(n, Normal_repair::none);
  summary.radii.assign(n, R);
  const auto groups = ii_radius_groups(scaled, h, n, Scale_rule_defaults::ii_normal_radius_k, R, skip);
  std::size_t visited_before = 0, visits = 0;  // the progress of the groups, as one
  for (const auto& group : groups) visits += group.second.size();
  for (const auto& [r, surfels] : groups) {
    const auto& report = np.callback_value();
    const Named_parameters group_np =
        report && *report ? np.callback([f = *report, before = double(visited_before), m = double(surfels.size()),
                                         total = double(visits)](double x) { return f((before + x * m) / total); })
                          : np;
    visited_before += surfels.size();
    for_each_ii_covariance<brute_force>(
        surface, r, group_np, "integral invariant estimation",
        [&, r = r](std::size_t i, const Surfel& s, const Eigen::Matrix3d& J, const Eigen::Vector3d& outward, double count) {
          estimates[i] = ii_from_covariance(J, outward, count, s, h, r);
          summary.radii[i] = r;
        },
        surfels.size() == n ? nullptr : &surfels);
  }
  for (std::size_t i = 0; i < n; ++i) {
    if (skip && (*skip)[i]) continue;
    const double ball = 4.0 / 3.0 * M_PI * std::pow(summary.radii[i], 3);
    summary.min_ball_volume_fraction = std::min(summary.min_ball_volume_fraction, estimates[i].volume / ball);
    summary.max_ball_volume_fraction = std::max(summary.max_ball_volume_fraction, estimates[i].volume / ball);
  }
  const bool repair = np.normal_repair_or(true) && np.ii_kernel_or(II_kernel::centroid) == II_kernel::centroid;
  summary.smallest_radius = repair ? std::min(R, Scale_rule_defaults::ii_smallest_radius_steps * h) : R;
  // The passes of the repair keep the progress at its end and can still cancel.
  const auto& callback = np.callback_value();
  const Named_parameters repair_np =
      callback && *callback ? np.callback([f = *callback](double) { return f(1.0); }) : np;
  // The flagged surfels, and for each the largest ball with a clear direction so far (its
  // orientation aside): what it keeps when no ball passes.
  std::vector<std::size_t> flagged, slots;
  std::vector<II_estimate> clear;
  std::vector<double> clear_radius;
  for (std::size_t i = 0; i < n && repair; ++i)
    if (!estimates[i].consistent && !(skip && (*skip)[i])) {
      slots.push_back(flagged.size());
      flagged.push_back(i);
      clear.push_back(estimates[i]);
      clear_radius.push_back(estimates[i].separated ? summary.radii[i] : 0.0);
    }
  for (const double r : ii_repair_radii(R, summary.smallest_radius)) {
    if (flagged.empty()) break;
    // A surfel whose own ball (local scales) is already at most r waits for a smaller one.
    std::vector<std::size_t> visited;
    for (const std::size_t i : flagged)
      if (summary.radii[i] > r) visited.push_back(i);
    if (!visited.empty())
      for_each_ii_covariance<brute_force>(
          surface, r, repair_np, "integral invariant estimation",
          [&](std::size_t i, const Surfel& s, const Eigen::Matrix3d& J, const Eigen::Vector3d& outward, double count) {
            estimates[i] = ii_from_covariance(J, outward, count, s, h, r);
            summary.radii[i] = r;
          },
          &visited);
    std::vector<std::size_t> still, still_slots;
    for (std::size_t k = 0; k < flagged.size(); ++k) {
      const std::size_t i = flagged[k], slot = slots[k];
      if (summary.radii[i] > r) {  // not visited at r
        still.push_back(i), still_slots.push_back(slot);
        continue;
      }
      if (estimates[i].consistent) {
        summary.repairs[i] = Normal_repair::smaller_ball;
        continue;
      }
      if (clear_radius[slot] == 0.0 && estimates[i].separated) clear[slot] = estimates[i], clear_radius[slot] = r;
      still.push_back(i), still_slots.push_back(slot);
    }
    flagged.swap(still), slots.swap(still_slots);
  }
  const auto trivial_normals = surface.trivial_normal_map();
  for (std::size_t k = 0; k < flagged.size(); ++k) {
    const std::size_t i = flagged[k], slot = slots[k];
    const Vector_3 t = trivial_normals[Digital_surface::face(i)];
    const Eigen::Vector3d trivial(t.x(), t.y(), t.z());
    II_estimate& e = estimates[i];
    if (clear_radius[slot] > 0.0) {
      e = clear[slot];
      summary.repairs[i] = Normal_repair::oriented_by_trivial;
      summary.radii[i] = clear_radius[slot];
      if (e.normal.dot(trivial) < 0) e.normal = -e.normal;
    } else {
      summary.repairs[i] = Normal_repair::trivial;
      summary.radii[i] = 0.0;
      e.normal = trivial;
    }
  }
  for (std::size_t i = 0; i < n; ++i) {
    if (skip && (*skip)[i]) continue;
    const Face_index f = Digital_surface::face(i);
    const II_estimate& e = estimates[i];
    put(normals, f, Vector_3(e.normal[0], e.normal[1], e.normal[2]));
    if (curvatures) put(*curvatures, f, e.mean_curvature);
    // Without the repair, a degenerate covariance still gets n_s (the fallback of old).
    if (!repair && e.fallback) summary.repairs[i] = Normal_repair::trivial;
    const Normal_repair k = summary.repairs[i];
    summary.fallbacks += k == Normal_repair::trivial ? 1 : 0;
    summary.repaired += k == Normal_repair::smaller_ball ? 1 : 0;
    summary.oriented_by_trivial += k == Normal_repair::oriented_by_trivial ? 1 : 0;
  }
  return summary;
}

}  // namespace internal

/// Trivial normals n_s = σ e_i.
template <class NormalMap>
void estimate_trivial_normals(const Digital_surface& surface, NormalMap normals) {
  const auto trivial = surface.trivial_normal_map();
  for (Face_index f : surface.mesh().faces()) put(normals, f, trivial[f]);
}

/// True normals: `shape.normal(shape.project(ṡ))`, for a Shape with Eigen::Vector3d
/// project(x) and normal(p) (Implicit_shape, Mesh_shape).
template <class Shape, class NormalMap>
void estimate_true_normals(const Digital_surface& surface, const Shape& shape, NormalMap normals,
                           const Named_parameters& np = {}) {
  const auto centroids = surface.centroid_map();
  const std::size_t n = surface.number_of_surfels();
  std::vector<Vector_3> result(n);
  auto run = [&](std::size_t i) {
    const Point_3& c = centroids[Digital_surface::face(i)];
    const Eigen::Vector3d p = shape.project(Eigen::Vector3d(c.x(), c.y(), c.z()));
    const Eigen::Vector3d v = shape.normal(p);
    result[i] = Vector_3(v[0], v[1], v[2]);
  };
  if (np.parallel_or(true))
    internal::parallel_for_each_index(n, run);
  else
    for (std::size_t i = 0; i < n; ++i) run(i);
  for (std::size_t i = 0; i < n; ++i) put(normals, Digital_surface::face(i), result[i]);
}

/// Integral Invariant normals (METHOD §3) of a digital surface, and Ĥ_II in `mean_curvatures`
/// (a writable Face_index -> double map). X_R(s) is the set of inside voxels whose centre
/// lies in the ball of radius R around the centroid ṡ, R = radius or radius_k L^(2/3) h^(1/3)
/// (radius_k = 1.5, the normals' default; Ĥ_II is then at that radius, while the ii curvature
/// estimator of mean_curvature_estimators.h uses 2; L the surface's length_scale()); with
/// curvature radii (Named_parameters::curvature_radii, or the surface's) each surfel's R is the
/// rule's at its local length ℓ(s), the balls of one radius summed together. The ball is summed row by row from the runs of inside voxels along x, in
/// exact integer arithmetic: O((R/h)^2) per surfel, parallel (parallel = true).
/// Fallback: a surfel whose covariance has a double smallest eigenvalue gets its trivial
/// normal (counted in II_summary::fallbacks). Throws Input_error for R < h or R larger than the shape.
/// ii_kernel = II_kernel::dgtal reproduces DGtal 2.1 (balls on the inner and outer voxels,
/// covariances averaged, oriented by the trivial normal; V is the mean of the two counts).
template <class NormalMap, class CurvatureMap>
II_summary estimate_ii_normals(const Digital_surface& surface, NormalMap normals, CurvatureMap mean_curvatures,
                               const Named_parameters& np = {}) {
  return internal::estimate_ii<false>(surface, normals, &mean_curvatures, np, nullptr);
}
/// The same without Ĥ_II.
template <class NormalMap>
II_summary estimate_ii_normals(const Digital_surface& surface, NormalMap normals, const Named_parameters& np = {}) {
  return internal::estimate_ii<false>(surface, normals, static_cast<Digital_surface::Measure_map*>(nullptr), np, nullptr);
}

/// The same estimate by scanning every voxel of the ball's bounding cube: O((R/h)^3) per
/// surfel. The reference of the tests; results equal estimate_ii_normals' exactly.
template <class NormalMap, class CurvatureMap>
II_summary estimate_ii_normals_brute_force(const Digital_surface& surface, NormalMap normals, CurvatureMap mean_curvatures,
                                           const Named_parameters& np = {}) {
  return internal::estimate_ii<true>(surface, normals, &mean_curvatures, np, nullptr);
}

/// CGAL's jet_estimate_normals (degree 2) on the surfel centroids: the `neighbors` nearest
/// (default 48; on anisotropic voxels 48 h² n / Σ a(s), the count covering the area of 48 faces
/// of cubes of the largest size h), or all centroids within `radius` if given (then `neighbors` caps their
/// number, 0 = no cap); oriented outward (towards the trivial normal).
void estimate_jet_normals(const Digital_surface& surface, Digital_surface::Normal_map normals,
                          const Named_parameters& np = {});
/// Voronoi covariance measure normals on the surfel centroids, offset radius R = radius or
/// radius_k L^(2/3) h^(1/3) (k = 2): the covariances of voronoi_covariances (the cells
/// CGAL::compute_vcm would give, without its quickhull) averaged over the centroids within
/// R / 2, the normal along the largest axis; oriented outward (towards the trivial normal).
void estimate_vcm_normals(const Digital_surface& surface, Digital_surface::Normal_map normals,
                          const Named_parameters& np = {});

namespace internal {
// Runs `estimate(normals)` (which fills a temporary face property and returns what produced it)
// and makes the result the surface's normals; the temporary goes, and the surface stays as it
// was when the estimator throws.
template <class Estimate>
Normals_info store_estimated_normals(Digital_surface& surface, Estimate&& estimate) {
  Digital_surface::Normal_map normals =  // not const: remove_property_map takes it by reference
      surface.mesh().add_property_map<Face_index, Vector_3>("dlap:estimated_normal").first;
  try {
    surface.set_normals(normals, estimate(normals));
  } catch (...) {
    surface.mesh().remove_property_map(normals);
    throw;
  }
  surface.mesh().remove_property_map(normals);
  return surface.normals_info();
}
}  // namespace internal

/// The Normals_info of II normals (estimator "ii", their radius, fallbacks and repairs).
inline Normals_info ii_normals_info(const II_summary& ii) {
  Normals_info info{"ii", ii.radius, ii.fallbacks};
  info.repaired = ii.repaired;
  info.oriented_by_trivial = ii.oriented_by_trivial;
  info.smallest_radius = ii.smallest_radius;
  return info;
}

/// Keeps the per-surfel repairs of II normals in `surface` (Digital_surface::normal_repairs()),
/// after set_normals() with them.
inline void record_normal_repairs(Digital_surface& surface, const II_summary& ii) {
  std::vector<std::uint8_t> codes(ii.repairs.size());
  for (std::size_t i = 0; i < codes.size(); ++i) codes[i] = std::uint8_t(ii.repairs[i]);
  surface.set_normal_repairs(std::move(codes), ii.radii);
}

/// The normal estimators of estimate_normals().
enum class Normal_estimator {
  ii,       ///< Integral Invariants (estimate_ii_normals), the default
  trivial,  ///< σ e_i
  jet,      ///< CGAL jet fitting on the centroids (estimate_jet_normals)
  vcm       ///< Voronoi covariance measure on the centroids (estimate_vcm_normals)
};

/// Estimates the normals of `surface` with `estimator` (named parameters as the estimator's
/// function) and stores them in the surface with the measures μ (Digital_surface::set_normals).
/// Returns what is also kept as surface.normals_info().
inline Normals_info estimate_normals(Digital_surface& surface, Normal_estimator estimator = Normal_estimator::ii,
                                     const Named_parameters& np = {}) {
  II_summary ii;
  const Normals_info info = internal::store_estimated_normals(surface, [&](Digital_surface::Normal_map normals) -> Normals_info {
    switch (estimator) {
      case Normal_estimator::ii:
        ii = estimate_ii_normals(surface, normals, np);
        return ii_normals_info(ii);
      case Normal_estimator::trivial:
        estimate_trivial_normals(surface, normals);
        return {"trivial", 0.0, 0, 0.0};
      case Normal_estimator::jet:
        estimate_jet_normals(surface, normals, np);
        return {"jet", np.radius_value() ? *np.radius_value() : 0.0, 0, 0.0};
      case Normal_estimator::vcm:
        estimate_vcm_normals(surface, normals, np);
        return {"vcm", ii_radius(surface.sampling_step(), with_length_scale_of(surface, np)), 0, 0.0};
    }
    throw Input_error("estimate_normals: unknown estimator");
  });
  if (estimator == Normal_estimator::ii) record_normal_repairs(surface, ii);
  return info;
}

/// The true normals of a known shape (estimate_true_normals), stored in `surface` with the
/// measures μ, as estimate_normals() does.
template <class Shape>
Normals_info set_true_normals(Digital_surface& surface, const Shape& shape, const Named_parameters& np = {}) {
  return internal::store_estimated_normals(surface, [&](Digital_surface::Normal_map normals) -> Normals_info {
    estimate_true_normals(surface, shape, normals, np);
    return {"true", 0.0, 0, 0.0};
  });
}

}  // namespace dlap

#endif
