// Tests of normal_estimation.h: II normals (fast vs brute force, convergence, DGtal), Ĥ_II,
// surfel measures, point-set estimators, bad parameters.
#include "dlap/estimation/normal_estimation.h"

#include <gtest/gtest.h>

#include <cmath>
#include <fstream>
#include <map>
#include <sstream>
#include <string>

#include "dlap/support/convergence.h"
#include "dlap/volume/digitization.h"
#include "dlap/shapes/implicit_shapes.h"
#include "dlap/io/volume_io.h"
#include "fixtures.h"

namespace {

using namespace dlap;
using Normal_map = test::Vector_map;
using test::Scalar_map;

// A digitized shape with its II normals and Ĥ_II (maps fetched by name: the struct may move).
struct Estimated {
  Digital_surface surface;
  II_summary summary;
  Normal_map normals() const { return surface.mesh().property_map<Face_index, Vector_3>("f:ii_normal").first; }
  Scalar_map curvature() const { return surface.mesh().property_map<Face_index, double>("f:ii_mean_curvature").first; }
};

Estimated ii_on(const Implicit_shape& shape, double h, const Named_parameters& np = {}) {
  Estimated e{Digital_surface(gauss_digitize(shape, h)), {}};
  const auto normals = test::add_vector_map(e.surface, "f:ii_normal");
  const auto curvature = test::add_scalar_map(e.surface, "f:ii_mean_curvature");
  e.summary = estimate_ii_normals(e.surface, normals, curvature, np);
  return e;
}

// Angle between an estimated normal and the true one at ξ(ṡ).
std::pair<double, double> angle_errors(const Digital_surface& surface, const Normal_map& normals, const Implicit_shape& shape) {
  const auto centroids = surface.centroid_map();
  double max_error = 0, sum = 0;
  for (auto f : surface.mesh().faces()) {
    const Point_3& c = centroids[f];
    const Eigen::Vector3d truth = shape.normal(shape.project(Eigen::Vector3d(c.x(), c.y(), c.z())));
    const Vector_3& n = normals[f];
    const double cosine = std::clamp(n.x() * truth[0] + n.y() * truth[1] + n.z() * truth[2], -1.0, 1.0);
    const double angle = std::acos(cosine);
    max_error = std::max(max_error, angle);
    sum += angle;
  }
  return {sum / double(surface.number_of_surfels()), max_error};
}

void expect_fast_equals_brute_force(const Digital_surface& const_surface, const Named_parameters& np) {
  Digital_surface surface = const_surface;
  const auto fast_n = test::add_vector_map(surface, "f:fast"), brute_n = test::add_vector_map(surface, "f:brute");
  const auto fast_h = test::add_scalar_map(surface, "f:fast_h"), brute_h = test::add_scalar_map(surface, "f:brute_h");
  const II_summary a = estimate_ii_normals(surface, fast_n, fast_h, np);
  const II_summary b = estimate_ii_normals_brute_force(surface, brute_n, brute_h, np);
  EXPECT_EQ(a.fallbacks, b.fallbacks);
  EXPECT_DOUBLE_EQ(a.min_ball_volume_fraction, b.min_ball_volume_fraction);  // same voxel counts
  EXPECT_DOUBLE_EQ(a.max_ball_volume_fraction, b.max_ball_volume_fraction);
  for (auto f : surface.mesh().faces()) {
    ASSERT_LE(std::sqrt((fast_n[f] - brute_n[f]).squared_length()), 1e-9);
    ASSERT_NEAR(fast_h[f], brute_h[f], 1e-9);
  }
}

TEST(IntegralInvariants, FastEqualsBruteForce) {
  {
    const Sphere_shape sphere;
    const double h = 0.1;
    expect_fast_equals_brute_force(Digital_surface(gauss_digitize(sphere, h)), {});
  }
  {
    const Torus_shape torus(Eigen::Vector3d::Zero(), 1.0, 0.4);
    expect_fast_equals_brute_force(Digital_surface(gauss_digitize(torus, 0.05)), parameters::radius(0.3));
  }
  {
    expect_fast_equals_brute_force(Digital_surface(read_voxel_image(std::string(DLAP_DATA_DIR) + "/bunny-32.vol")),
                                   parameters::radius(4.0));
  }
}

TEST(IntegralInvariants, NormalsConvergeOnSphereAndTorus) {
  const Sphere_shape sphere;
  // The torus's tube (r = 0.5) is thinner than R = 2 h^(1/3) (0.93 at h = 0.1): k = 1 there.
  const Torus_shape torus(Eigen::Vector3d::Zero(), 1.0, 0.5);
  const std::vector<double> steps{0.1, 0.07, 0.05, 0.035, 0.025, 0.02};
  for (const Implicit_shape* shape : {static_cast<const Implicit_shape*>(&sphere), static_cast<const Implicit_shape*>(&torus)}) {
    std::vector<double> max_ii, max_trivial;
    for (double h : steps) {
      Estimated e = ii_on(*shape, h, parameters::radius_k(shape == &torus ? 1.0 : 2.0));
      max_ii.push_back(angle_errors(e.surface, e.normals(), *shape).second);
      const Normal_map trivial = test::add_vector_map(e.surface, "f:trivial");
      estimate_trivial_normals(e.surface, trivial);
      max_trivial.push_back(angle_errors(e.surface, trivial, *shape).second);
      EXPECT_EQ(e.summary.fallbacks, 0u);
    }
    const double slope = fitted_rate(steps, max_ii);
    EXPECT_GE(slope, 0.5) << shape->name();
    EXPECT_LT(max_ii.back(), 0.05) << shape->name();
    for (std::size_t i = 0; i < steps.size(); ++i) std::cout << "  h " << steps[i] << " max " << max_ii[i] << "\n";
    for (double e : max_trivial) EXPECT_GT(e, 0.5) << shape->name();  // trivial normals do not converge
    std::cout << shape->name() << ": max angle error of II normals, fitted slope " << slope << "\n";
  }
}

TEST(IntegralInvariants, AreaOfTheSphere) {
  const Sphere_shape sphere;
  Estimated e = ii_on(sphere, 0.02);
  const Scalar_map mu = test::add_scalar_map(e.surface, "f:ii_mu");
  const double area = compute_surfel_measures(e.surface, e.normals(), mu);
  EXPECT_LT(std::abs(area / (4 * M_PI) - 1.0), 0.01);
  const Normal_map trivial = test::add_vector_map(e.surface, "f:trivial");
  estimate_trivial_normals(e.surface, trivial);
  const double trivial_area = compute_surfel_measures(e.surface, trivial, mu);
  EXPECT_LT(std::abs(trivial_area / (6 * M_PI) - 1.0), 0.01);
}

TEST(IntegralInvariants, MeanCurvatureOfSphereOfRadiusTwo) {
  const Sphere_shape sphere(Eigen::Vector3d::Zero(), 2.0);
  double previous = 1e9;
  for (double h : {0.2, 0.1, 0.05}) {
    Estimated e = ii_on(sphere, h);
    double sum = 0;
    for (auto f : e.surface.mesh().faces()) sum += std::abs(e.curvature()[f] - 0.5);
    const double mean_error = sum / double(e.surface.number_of_surfels());
    EXPECT_LT(mean_error, previous) << "h = " << h;
    std::cout << "sphere r = 2, h = " << h << ": mean |H_II - 0.5| = " << mean_error << "\n";
    previous = mean_error;
  }
  EXPECT_LT(previous, 0.07);  // O(h^(1/3)): 0.102, 0.074, 0.060
}

// DGtal 2.1.1's II normals and μ on the unit ball at h = 0.2, R = 2 h^(1/3) (shared data):
// equal to rounding with DGtal's kernel; within 0.02 with the centroid ball of METHOD §3.
TEST(IntegralInvariants, MatchesDGtalOnUnitBall) {
  std::ifstream in(std::string(DLAP_DATA_DIR) + "/dgtal_unit_ball_h0.2.txt");
  ASSERT_TRUE(in.good());
  std::map<std::array<long, 3>, std::array<double, 4>> dgtal;
  std::string line;
  while (std::getline(in, line)) {
    if (line.empty() || line[0] == '#') continue;
    std::istringstream row(line);
    double c[3], t[3], n[3], mu;
    row >> c[0] >> c[1] >> c[2] >> t[0] >> t[1] >> t[2] >> n[0] >> n[1] >> n[2] >> mu;
    dgtal[{std::lround(c[0] / 0.1), std::lround(c[1] / 0.1), std::lround(c[2] / 0.1)}] = {n[0], n[1], n[2], mu};
  }
  const Sphere_shape sphere;
  for (II_kernel kernel : {II_kernel::dgtal, II_kernel::centroid}) {
    Estimated e = ii_on(sphere, 0.2, parameters::ii_kernel(kernel).length_scale(1.0).radius_k(2.0));  // DGtal's R = 2 h^(1/3)
    const Scalar_map mu = test::add_scalar_map(e.surface, "f:ii_mu");
    compute_surfel_measures(e.surface, e.normals(), mu);
    const Normal_map normals = e.normals();
    const auto centroids = e.surface.centroid_map();
    double worst = 0, worst_mu = 0;
    for (auto f : e.surface.mesh().faces()) {
      const auto it = dgtal.find({std::lround(centroids[f].x() / 0.1), std::lround(centroids[f].y() / 0.1),
                                  std::lround(centroids[f].z() / 0.1)});
      ASSERT_NE(it, dgtal.end());
      const Vector_3 d(it->second[0], it->second[1], it->second[2]);
      worst = std::max(worst, std::sqrt((normals[f] - d).squared_length()));
      worst_mu = std::max(worst_mu, std::abs(mu[f] - it->second[3]));
    }
    if (kernel == II_kernel::dgtal) {
      EXPECT_LT(worst, 1e-9);
      EXPECT_LT(worst_mu, 1e-12);
    } else {
      EXPECT_LT(worst, 0.03);
      EXPECT_GT(worst, 1e-3);  // the two kernels do differ
    }
  }
}

TEST(IntegralInvariants, DGtalKernelFastEqualsBruteForce) {
  const Torus_shape torus(Eigen::Vector3d::Zero(), 1.0, 0.4);
  expect_fast_equals_brute_force(Digital_surface(gauss_digitize(torus, 0.05)), parameters::radius(0.3).ii_kernel(II_kernel::dgtal));
}

TEST(IntegralInvariants, BadRadiiAreRejectedAndNoNaN) {
  const Sphere_shape sphere;
  Digital_surface s(gauss_digitize(sphere, 0.1));
  const Normal_map n = test::add_vector_map(s, "f:ii_normal");
  EXPECT_THROW(estimate_ii_normals(s, n, parameters::radius(0.05)), Input_error);   // R < h
  EXPECT_THROW(estimate_ii_normals(s, n, parameters::radius(5.0)), Input_error);    // R > shape
  EXPECT_THROW(estimate_ii_normals(s, n, parameters::radius_k(std::nan(""))), Input_error);
  EXPECT_THROW(estimate_ii_normals(s, n, parameters::radius(-1.0)), Input_error);
  // The same through estimate_normals, which then leaves the surface without normals.
  EXPECT_THROW(estimate_normals(s, Normal_estimator::ii, parameters::radius(0.05)), Input_error);
  EXPECT_FALSE(s.has_normals());
  // The smallest allowed radius (R = h): tiny balls, yet finite unit normals everywhere.
  const Scalar_map H = test::add_scalar_map(s, "f:ii_mean_curvature");
  estimate_ii_normals(s, n, H, parameters::radius(0.1));
  for (auto f : s.mesh().faces()) {
    EXPECT_NEAR(n[f].squared_length(), 1.0, 1e-12);
    EXPECT_TRUE(std::isfinite(H[f]));
    EXPECT_GE(n[f] * s.trivial_normal_map()[f], 0.0);
  }
  // An empty surface has no surfels to estimate on.
  Digital_surface empty;
  EXPECT_THROW(estimate_normals(empty), Input_error);
}

TEST(IntegralInvariants, ParallelAndSequentialAgreeAndCallbackCancels) {
  const Torus_shape torus(Eigen::Vector3d::Zero(), 1.0, 0.4);
  Digital_surface s(gauss_digitize(torus, 0.05));
  const Normal_map a = test::add_vector_map(s, "f:a"), b = test::add_vector_map(s, "f:b");
  estimate_ii_normals(s, a);
  estimate_ii_normals(s, b, parameters::parallel(false));
  for (auto f : s.mesh().faces()) EXPECT_EQ(a[f], b[f]);
  EXPECT_THROW(estimate_ii_normals(s, a, parameters::callback([](double) { return false; })), Error);
}

TEST(PointSetNormals, JetAndVcmAreAccurateAndOutward) {
  const Sphere_shape sphere;
  const double h = 0.05;
  Digital_surface s(gauss_digitize(sphere, h));
  const Normal_map jet = test::add_vector_map(s, "f:jet"), vcm = test::add_vector_map(s, "f:vcm");
  estimate_jet_normals(s, jet);
  estimate_vcm_normals(s, vcm);
  const auto [jet_mean, jet_max] = angle_errors(s, jet, sphere);
  const auto [vcm_mean, vcm_max] = angle_errors(s, vcm, sphere);
  std::cout << "jet: mean " << jet_mean << " max " << jet_max << "; vcm: mean " << vcm_mean << " max " << vcm_max << "\n";
  EXPECT_LT(jet_mean, 0.05);
  EXPECT_LT(vcm_mean, 0.05);
  EXPECT_LT(jet_max, M_PI / 2);  // outward everywhere
  EXPECT_LT(vcm_max, M_PI / 2);
  // estimate_normals keeps these normals in the surface, with the estimator's name, exactly
  // (both estimators are deterministic: the same surface gives the same bits).
  for (const auto& [estimator, expected] : {std::pair{Normal_estimator::jet, jet}, std::pair{Normal_estimator::vcm, vcm}}) {
    const bool is_jet = estimator == Normal_estimator::jet;
    Digital_surface copy = s;
    const Normals_info info = estimate_normals(copy, estimator);
    EXPECT_EQ(info.estimator, is_jet ? "jet" : "vcm");
    EXPECT_DOUBLE_EQ(info.radius, is_jet ? 0.0 : 2.0 * std::cbrt(s.length_scale() * s.length_scale() * h));
    const Normal_map stored = copy.normal_map();
    for (auto f : copy.mesh().faces()) ASSERT_EQ(stored[f], expected[f]);
  }
}

// Jet normals within a radius: the jet is fitted at the surfel itself (CGAL 5.5's radius search
// fitted it at an arbitrary point of the ball: 0.16-0.48 rad mean error here), so a wider ball
// gives better normals on the sphere, and one holding more centroids than the 48 nearest
// (R = 0.2: about 75) gives better normals than they do.
TEST(PointSetNormals, JetNormalsWithinARadiusImproveWithTheRadius) {
  const Sphere_shape sphere;
  Digital_surface s(gauss_digitize(sphere, 0.05));
  const Normal_map nearest = test::add_vector_map(s, "f:nearest");
  estimate_jet_normals(s, nearest);
  const double knn = angle_errors(s, nearest, sphere).first;
  double previous = M_PI;
  for (double R : {0.1, 0.2, 0.3, 0.55}) {
    const Normal_map n = test::add_vector_map(s, ("f:jet" + std::to_string(R)).c_str());
    estimate_jet_normals(s, n, parameters::radius(R));
    const auto [mean, max] = angle_errors(s, n, sphere);
    EXPECT_LT(mean, previous) << R;
    EXPECT_LT(max, M_PI / 2) << R;  // outward everywhere
    if (R >= 0.2) {
      EXPECT_LT(mean, knn) << R;
    }
    previous = mean;
  }
  // A cap keeps the nearest of the centroids within R: 48 of them equal the 48 nearest.
  const Normal_map capped = test::add_vector_map(s, "f:capped");
  estimate_jet_normals(s, capped, parameters::radius(0.55).neighbors(48));
  EXPECT_NEAR(angle_errors(s, capped, sphere).first, knn, 0.05 * knn);
  EXPECT_THROW(estimate_jet_normals(s, capped, parameters::radius(-1.0)), Input_error);
}

TEST(TrueNormals, AreTheShapeNormalsAtTheProjection) {
  const Torus_shape torus(Eigen::Vector3d::Zero(), 1.0, 0.4);
  Digital_surface s(gauss_digitize(torus, 0.1));
  const Normal_map n = test::add_vector_map(s, "f:true_normal");
  estimate_true_normals(s, torus, n);
  EXPECT_NEAR(angle_errors(s, n, torus).second, 0.0, 1e-7);
  // set_true_normals keeps the same normals in the surface.
  EXPECT_EQ(set_true_normals(s, torus).estimator, "true");
  const Normal_map stored = s.normal_map();
  for (auto f : s.mesh().faces()) ASSERT_EQ(stored[f], n[f]);
}

}  // namespace
