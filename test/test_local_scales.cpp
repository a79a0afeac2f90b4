// Tests of estimation/local_scales.h and of the local-length rule of support/scale_rules.h: the
// rule's values and scaling, the radius of curvature measured on II normals against the
// analytic one (spheres, a torus, flat faces), the feature radius and the surface derivatives it
// reads (a linear field on a sphere), the local-scale normals leaving a sphere exactly as one L
// does, improving the Goursat surface against its analytic H, and scaling exactly with the voxel
// size.
#include "dlap/estimation/local_scales.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <memory>
#include <string>
#include <vector>

#include "dlap/estimation/mean_curvature_estimators.h"
#include "dlap/estimation/normal_estimation.h"
#include "dlap/io/volume_io.h"
#include "dlap/shapes/implicit_shapes.h"
#include "dlap/support/scale_rules.h"
#include "dlap/volume/digitization.h"
#include "fixtures.h"

namespace {

using namespace dlap;

double median(std::vector<double> v) {
  std::nth_element(v.begin(), v.begin() + std::ptrdiff_t(v.size() / 2), v.end());
  return v[v.size() / 2];
}

std::vector<double> mean_curvatures(Digital_surface& surface, const std::string& estimator, const char* name) {
  auto H = test::add_scalar_map(surface, name);
  estimate_mean_curvature(estimator, surface, {}, H);
  std::vector<double> values;
  for (Face_index f : surface.mesh().faces()) values.push_back(H[f]);
  return values;
}

TEST(LocalLengthScale, IsLWhereTheCurvatureRadiusIsNotSmaller) {
  EXPECT_EQ(local_length_scale(10.0, 10.0, 0.1), 10.0);
  EXPECT_EQ(local_length_scale(10.0, 25.0, 0.1), 10.0);
  EXPECT_EQ(local_length_scale(10.0, std::numeric_limits<double>::infinity(), 0.1), 10.0);
  EXPECT_EQ(local_length_scale(10.0, std::nan(""), 0.1), 10.0);
}

TEST(LocalLengthScale, RoundsUpToQuarterOctavesOfL) {
  // ρ = L/2 is a level (j = 4); ρ = 0.6 L lies between 2^(-3/4) L = 0.595 L and 2^(-1/2) L.
  EXPECT_NEAR(local_length_scale(8.0, 4.0, 0.01), 4.0, 1e-12);
  EXPECT_NEAR(local_length_scale(8.0, 4.8, 0.01), 8.0 * std::exp2(-0.5), 1e-12);
  EXPECT_NEAR(local_length_scale(8.0, 0.99 * 8.0, 0.01), 8.0, 0.0);
  // Never below two grid steps (nor above L).
  EXPECT_NEAR(local_length_scale(8.0, 0.05, 0.1), 0.2, 1e-15);
  EXPECT_NEAR(local_length_scale(0.15, 0.01, 0.1), 0.15, 0.0);
}

TEST(LocalLengthScale, ScalesLikeALength) {
  for (double rho : {0.3, 1.7, 5.0, 7.9})
    for (double s : {1e-3, 37.5}) EXPECT_NEAR(local_length_scale(8.0 * s, rho * s, 0.1 * s), s * local_length_scale(8.0, rho, 0.1), 1e-12 * s);
}

// On a Gauss-digitized sphere of radius r voxels, κ̂² = (κ1² + κ2²)/2 = 1/r²: the median ρ̂
// within 3 % of r, and 90 % of the surfels within 10 %.
TEST(CurvatureRadii, AreTheRadiusOfASphere) {
  for (double r : {8.0, 16.0, 24.0}) {
    Digital_surface surface(gauss_digitize(Sphere_shape(Eigen::Vector3d(0.13, 0.31, 0.27), r), 1.0));
    estimate_normals(surface);
    const std::vector<double> rho = estimate_curvature_radii(surface);
    EXPECT_NEAR(median(rho), r, 0.03 * r) << "r = " << r;
    const auto near = std::count_if(rho.begin(), rho.end(), [r](double x) { return std::abs(x - r) < 0.1 * r; });
    EXPECT_GT(double(near), 0.9 * double(rho.size())) << "r = " << r;
  }
}

// A torus of radii 24 and 8 voxels: on its outer equator κ1 = 1/8, κ2 = 1/32, so
// ρ = sqrt(2 / (κ1² + κ2²)) = 10.98 voxels; on its inner one κ2 = -1/16: ρ = 10.12.
TEST(CurvatureRadii, FollowTheTwoCurvaturesOfATorus) {
  Digital_surface surface(gauss_digitize(Torus_shape(Eigen::Vector3d(0.13, 0.31, 0.27), 24.0, 8.0), 1.0));
  estimate_normals(surface);
  const std::vector<double> rho = estimate_curvature_radii(surface);
  const auto centroids = surface.centroid_map();
  std::vector<double> outer, inner;
  for (std::size_t i = 0; i < rho.size(); ++i) {
    const Point_3& c = centroids[Digital_surface::face(i)];
    const double radial = std::hypot(c.x() - 0.13, c.y() - 0.31);
    if (std::abs(c.z() - 0.27) > 2.0) continue;
    if (radial > 30.0) outer.push_back(rho[i]);
    if (radial < 18.0) inner.push_back(rho[i]);
  }
  ASSERT_GT(outer.size(), 100u);
  ASSERT_GT(inner.size(), 100u);
  EXPECT_NEAR(median(outer), std::sqrt(2.0 / (1.0 / 64 + 1.0 / 1024)), 0.08 * 10.98);
  EXPECT_NEAR(median(inner), std::sqrt(2.0 / (1.0 / 64 + 1.0 / 256)), 0.08 * 10.12);
}

// The middle of a cube's faces is flat: ρ̂ is above L there (the normals tilt only where their
// balls reach an edge), so ℓ = L.
TEST(CurvatureRadii, LeaveFlatFacesAtL) {
  Binary_volume<> box({0, 0, 0}, {48, 48, 48}, 1.0);
  for (int z = 4; z < 44; ++z)
    for (int y = 4; y < 44; ++y)
      for (int x = 4; x < 44; ++x) box.set({x, y, z}, true);
  Digital_surface surface(box);
  estimate_normals(surface);
  const std::vector<double> rho = estimate_curvature_radii(surface);
  const auto cells = surface.surfel_map();
  std::size_t flat = 0;
  for (std::size_t i = 0; i < rho.size(); ++i) {
    const Lattice_point& v = cells[Digital_surface::face(i)].voxel;
    bool far = true;
    for (int a = 0; a < 3; ++a)
      if (a != cells[Digital_surface::face(i)].axis) far = far && v[a] >= 20 && v[a] < 28;
    if (!far) continue;
    ++flat;
    EXPECT_GT(rho[i], surface.length_scale()) << "surfel " << i;
    EXPECT_EQ(local_length_scale(surface.length_scale(), rho[i], 1.0), surface.length_scale());
  }
  EXPECT_EQ(flat, 6u * 64u);
}

TEST(CurvatureRadii, NeedNormals) {
  const Digital_surface surface(gauss_digitize(Sphere_shape(Eigen::Vector3d::Zero(), 4.0), 1.0));
  EXPECT_THROW(estimate_curvature_radii(surface), Input_error);
}

TEST(FeatureRadius, IsTheCurvatureRadiusWhereHDoesNotVary) {
  const double inf = std::numeric_limits<double>::infinity();
  EXPECT_EQ(feature_radius(10.0, 0.0, 0.0, 20.0), 10.0);
  EXPECT_EQ(feature_radius(inf, 0.0, 0.0, 20.0), inf);
  // Flat (κ taken as 0.01 / L = 5e-4): a round-off ∇H leaves it far above L; an Ĥ that varies
  // (a rim within reach) shrinks it, 0.7 × 5e-4 / 1e-3 = 0.35.
  EXPECT_GT(feature_radius(inf, 1e-17, 1e-19, 20.0), 1e6);
  EXPECT_NEAR(feature_radius(inf, 1e-3, 0.0, 20.0), 0.35, 1e-12);
}

// κ = 1/10: 0.7 κ / |∇H| = 7 for |∇H| = 0.01, 0.7 sqrt(κ / |ΔH|) = 7 for |ΔH| = 0.001, either sign.
TEST(FeatureRadius, IsTheLengthOverWhichHVariesWhereShorter) {
  EXPECT_NEAR(feature_radius(10.0, 0.01, 0.0, 20.0), 7.0, 1e-12);
  EXPECT_NEAR(feature_radius(10.0, 0.0, 1e-3, 20.0), 7.0, 1e-12);
  EXPECT_NEAR(feature_radius(10.0, 0.0, -1e-3, 20.0), 7.0, 1e-12);
  EXPECT_NEAR(feature_radius(10.0, 0.02, 1e-3, 20.0), 3.5, 1e-12);
  EXPECT_EQ(feature_radius(10.0, 0.005, 1e-4, 20.0), 10.0);
}

TEST(FeatureRadius, ScalesLikeALength) {
  // ρ and L lengths, |∇H| 1/length², ΔH 1/length³.
  const double inf = std::numeric_limits<double>::infinity();
  for (double s : {1e-3, 37.5}) {
    EXPECT_NEAR(feature_radius(10.0 * s, 0.02 / (s * s), 1e-3 / (s * s * s), 20.0 * s), s * feature_radius(10.0, 0.02, 1e-3, 20.0),
                1e-12 * s);
    EXPECT_NEAR(feature_radius(inf, 1e-3 / (s * s), 0.0, 20.0 * s), s * 0.35, 1e-12 * s);
  }
}

// f = γ x on a Gauss-digitized sphere of radius r = 16 voxels: its tangential gradient is
// γ sin θ and its Laplacian -2 γ cos θ / r (θ the angle of the normal from x). The fit over
// 6 voxels sees centroids off the sphere by a fraction of a voxel: the median errors are
// bounded by 3 % of γ and 10 % of 2 γ / r.
TEST(SurfaceDerivatives, OfALinearFieldOnASphere) {
  const double r = 16.0, gamma = 0.25;
  const Eigen::Vector3d centre(0.13, 0.31, 0.27);
  Digital_surface surface(gauss_digitize(Sphere_shape(centre, r), 1.0));
  estimate_normals(surface);
  std::vector<double> f(surface.number_of_surfels());
  const auto centroids = surface.centroid_map();
  std::vector<Eigen::Vector3d> radial(f.size());
  for (std::size_t i = 0; i < f.size(); ++i) {
    const Point_3& c = centroids[Digital_surface::face(i)];
    radial[i] = (Eigen::Vector3d(c.x(), c.y(), c.z()) - centre).normalized();
    f[i] = gamma * c.x();
  }
  const Surface_derivatives d = estimate_surface_derivatives(surface, f, 6.0);
  std::vector<double> gradient_error, laplacian_error;
  for (std::size_t i = 0; i < f.size(); ++i) {
    const double cos_theta = radial[i].x(), sin_theta = std::sqrt(std::max(0.0, 1 - cos_theta * cos_theta));
    gradient_error.push_back(std::abs(d.gradient_norm[i] - gamma * sin_theta) / gamma);
    laplacian_error.push_back(std::abs(d.laplacian[i] + 2 * gamma * cos_theta / r) / (2 * gamma / r));
  }
  EXPECT_LT(median(gradient_error), 0.03);
  EXPECT_LT(median(laplacian_error), 0.10);
  // The same field at a voxel size of 0.01: the derivatives scale as 1/length and 1/length².
  Binary_volume<> scaled_volume = gauss_digitize(Sphere_shape(centre, r), 1.0);
  scaled_volume.set_geometry(0.01, {0.0, 0.0, 0.0});
  Digital_surface scaled(scaled_volume);
  estimate_normals(scaled);
  std::vector<double> g(f.size());
  const auto scaled_centroids = scaled.centroid_map();
  for (std::size_t i = 0; i < g.size(); ++i) g[i] = gamma * scaled_centroids[Digital_surface::face(i)].x();
  const Surface_derivatives e = estimate_surface_derivatives(scaled, g, 0.06);
  for (std::size_t i = 0; i < f.size(); i += 97) {
    EXPECT_NEAR(e.gradient_norm[i], d.gradient_norm[i], 1e-9 * gamma) << i;
    EXPECT_NEAR(e.laplacian[i] * 0.01, d.laplacian[i], 1e-9 * gamma) << i;
  }
}

TEST(SurfaceDerivatives, NeedNormalsAndOneValuePerSurfel) {
  Digital_surface surface(gauss_digitize(Sphere_shape(Eigen::Vector3d::Zero(), 4.0), 1.0));
  EXPECT_THROW(estimate_surface_derivatives(surface, std::vector<double>(surface.number_of_surfels()), 6.0), Input_error);
  estimate_normals(surface);
  EXPECT_THROW(estimate_surface_derivatives(surface, std::vector<double>(3), 6.0), Input_error);
  EXPECT_THROW(estimate_surface_derivatives(surface, std::vector<double>(surface.number_of_surfels()), 0.0), Input_error);
}

// A sphere's ρ̂ is within 5 % of its L: the local-scale normals are the normals of L, bit for bit,
// and so are cnc's and ii's estimates.
TEST(LocalScaleNormals, LeaveASphereAtItsOneLength) {
  for (double r : {8.0, 16.0}) {
    const Binary_volume<> volume = gauss_digitize(Sphere_shape(Eigen::Vector3d(0.13, 0.31, 0.27), r), 1.0);
    Digital_surface global(volume), local(volume);
    estimate_normals(global);
    const Normals_info info = estimate_normals_at_local_scales(local);
    EXPECT_EQ(info.local_scale_passes, 1u);
    EXPECT_EQ(info.reduced_local_length, 0u);
    EXPECT_EQ(info.least_local_length, local.length_scale());
    ASSERT_TRUE(local.curvature_radii());
    const auto a = global.normal_map(), b = local.normal_map();
    for (Face_index f : global.mesh().faces()) ASSERT_EQ(a[f], b[f]) << "r = " << r;
    for (const char* e : {"cnc", "ii"}) EXPECT_EQ(mean_curvatures(global, e, "f:H"), mean_curvatures(local, e, "f:H")) << e;
  }
}

// The Goursat surface (E3) at h = 0.3125, 2.5/h = 8 voxels across its smallest radius of
// curvature, where L = 3V/A is 37 voxels: one L smooths its necks; local scales cut the
// relative mean error of icnc, ii and jet against the analytic H by more than 15 %
// (doc/benchmarks.md, "Local scales" and "the feature radius": 35 → 14 %, 27 → 20 %, 15 → 12 %).
TEST(LocalScaleNormals, ReduceTheErrorOnTheGoursatSurface) {
  const Goursat_shape shape;
  const Binary_volume<> volume = gauss_digitize(shape, 0.3125);
  Digital_surface global(volume), local(volume);
  estimate_normals(global);
  const Normals_info info = estimate_normals_at_local_scales(local);
  EXPECT_GT(info.reduced_local_length, local.number_of_surfels() / 3);
  EXPECT_LT(info.least_local_length, 0.5 * local.length_scale());
  for (const char* e : {"icnc", "ii", "jet"}) {
    auto H_global = test::add_scalar_map(global, "f:H"), H_local = test::add_scalar_map(local, "f:H");
    estimate_mean_curvature(e, global, {}, H_global);
    estimate_mean_curvature(e, local, {}, H_local);
    const Mean_curvature_error g = mean_curvature_error(global, shape, H_global), l = mean_curvature_error(local, shape, H_local);
    EXPECT_LT(l.mean, 0.85 * g.mean) << e;
    global.mesh().remove_property_map(H_global), local.mesh().remove_property_map(H_local);
  }
}

// The Goursat surface at h = 0.15625, 16 voxels across its smallest radius of curvature: its
// bulges peak in H over a length shorter than their radius of curvature, which the feature
// radius sees. icnc at local scales is within 10 % of the analytic H (relative mean error);
// with the radius of curvature alone (the control, the same steps without ∇Ĥ and ΔĤ) it is not.
TEST(LocalScaleNormals, BringTheGoursatSurfaceWithinTenPercentAtSixteenVoxels) {
  const Goursat_shape shape;
  const Binary_volume<> volume = gauss_digitize(shape, 0.15625);
  auto relative_error = [&](Digital_surface& surface) {
    auto H = test::add_scalar_map(surface, "f:H");
    estimate_mean_curvature("icnc", surface, {}, H);
    const Mean_curvature_error e = mean_curvature_error(surface, shape, H);
    surface.mesh().remove_property_map(H);
    return e.mean / e.mean_abs_truth;
  };
  Digital_surface local(volume), control(volume);
  estimate_normals_at_local_scales(local);
  EXPECT_LT(relative_error(local), 0.10);
  estimate_normals(control);
  auto rho = std::make_shared<const std::vector<double>>(estimate_curvature_radii(control));
  estimate_normals(control, Normal_estimator::ii, Named_parameters().curvature_radii(rho));
  control.set_curvature_radii(rho);
  EXPECT_GT(relative_error(control), 0.15);
}

// The same voxels at voxel sizes 1, 10^-3 and 37.5: ρ̂ and ℓ scale by s, Ĥ by 1/s.
TEST(LocalScaleNormals, ScaleExactlyWithTheVoxelSize) {
  Binary_volume<> volume = read_voxel_image(std::string(DLAP_DATA_DIR) + "/bunny-32.vol", Voxel_selection{});
  Digital_surface reference(volume);
  estimate_normals_at_local_scales(reference);
  const std::vector<double> ell1 = local_length_scales(reference);
  const std::vector<double> H1 = mean_curvatures(reference, "icnc", "f:H");
  EXPECT_GT(reference.normals_info().reduced_local_length, 0u);
  for (double s : {1e-3, 37.5}) {
    volume.set_geometry(s, {-3.0 * s, 1.5 * s, 0.0});
    Digital_surface surface(volume);
    estimate_normals_at_local_scales(surface);
    const std::vector<double> ell = local_length_scales(surface);
    const std::vector<double> H = mean_curvatures(surface, "icnc", "f:H");
    ASSERT_EQ(ell.size(), ell1.size());
    double worst = 0, largest = 0;
    for (std::size_t i = 0; i < ell.size(); ++i) {
      EXPECT_NEAR(ell[i] / s, ell1[i], 1e-12 * ell1[i]) << "s = " << s << ", surfel " << i;
      worst = std::max(worst, std::abs(H[i] * s - H1[i]));
      largest = std::max(largest, std::abs(H1[i]));
    }
    EXPECT_LT(worst, 1e-9 * largest) << "s = " << s;
  }
}

TEST(LocalScaleNormals, RefuseAnAbsoluteRadius) {
  Digital_surface surface(gauss_digitize(Sphere_shape(Eigen::Vector3d::Zero(), 6.0), 1.0));
  EXPECT_THROW(estimate_normals_at_local_scales(surface, parameters::radius(2.0)), Input_error);
  EXPECT_FALSE(surface.has_normals());
}

// II normals estimated again with no curvature radii given are those of one L, even on a surface
// that had local scales: the surface's radii go with the normals they replace.
TEST(LocalScaleNormals, DoNotLeakIntoTheNextIINormals) {
  const Binary_volume<> volume = gauss_digitize(Goursat_shape(), 0.3125);
  Digital_surface fresh(volume), reused(volume);
  estimate_normals(fresh);
  estimate_normals_at_local_scales(reused);
  estimate_normals(reused);
  EXPECT_FALSE(reused.curvature_radii());
  const auto a = fresh.normal_map(), b = reused.normal_map();
  for (Face_index f : fresh.mesh().faces()) ASSERT_EQ(a[f], b[f]);
  EXPECT_EQ(fresh.normal_radii(), reused.normal_radii());
}

// Estimating other normals drops the curvature radii, and with them the local balls.
TEST(LocalScaleNormals, GoWithTheNormalsThatUsedThem) {
  Digital_surface surface(gauss_digitize(Goursat_shape(), 0.3125));
  estimate_normals_at_local_scales(surface);
  ASSERT_TRUE(surface.curvature_radii());
  estimate_normals(surface, Normal_estimator::trivial);
  EXPECT_FALSE(surface.curvature_radii());
  const std::vector<double> ell = local_length_scales(surface);
  EXPECT_EQ(*std::min_element(ell.begin(), ell.end()), surface.length_scale());
}

}  // namespace
