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
  EXPECT_EQ(a.repaired, b.repaired);
  EXPECT_EQ(a.repairs, b.repairs);
  EXPECT_EQ(a.radii, b.radii);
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

// A ball of radius `ball` inside a shell from `shell_in` to `shell_out` (lengths in units of
// `scale`; the centre off the lattice): across the gap shell_in - ball, the ball's sheet faces
// the shell's inner sheet, and a ball of the default II radius around a surfel of either holds
// both: the thin outside of two parts that nearly touch.
struct Ball_in_shell {
  double ball = 16, shell_in = 18, shell_out = 24, scale = 1;
  Eigen::Vector3d centre() const { return scale * Eigen::Vector3d(0.173, 0.311, 0.237); }
  Bounding_box bounding_box() const {
    const Eigen::Vector3d reach = Eigen::Vector3d::Constant(scale * (std::max(ball, shell_out) + 1));
    return {centre() - reach, centre() + reach};
  }
  bool contains(const Eigen::Vector3d& p) const {
    const double r = (p - centre()).norm() / scale;
    return r <= ball || (r >= shell_in && r <= shell_out);
  }
  // The outward normal of the sheet nearest p: inward on the shell's inner sheet.
  Eigen::Vector3d normal(const Eigen::Vector3d& p) const {
    const Eigen::Vector3d d = (p - centre()).normalized();
    const double r = (p - centre()).norm() / scale;
    const bool inner_sheet = r > 0.5 * (ball + shell_in) && r < 0.5 * (shell_in + shell_out);
    return inner_sheet ? Eigen::Vector3d(-d) : d;
  }
};

// Surfels whose normal points to the wrong side: n̂ · n_s < 0, and those pointing into the
// object (ṡ + h n̂ inside, ṡ - h n̂ outside: the voxels whose centres are nearest).
std::pair<std::size_t, std::size_t> wrong_sides(const Digital_surface& s, const Normal_map& normals) {
  const auto centroids = s.centroid_map();
  const auto trivial = s.trivial_normal_map();
  const double h = s.h();
  auto inside = [&](const Point_3& p) {
    const Lattice_point z{int(std::lround((p.x() - s.grid().origin[0]) / h)), int(std::lround((p.y() - s.grid().origin[1]) / h)),
                          int(std::lround((p.z() - s.grid().origin[2]) / h))};
    return s.volume().contains(z);
  };
  std::size_t flipped = 0, inward = 0;
  for (auto f : s.mesh().faces()) {
    flipped += normals[f] * trivial[f] < 0 ? 1 : 0;
    const Point_3& c = centroids[f];
    inward += inside(c + h * normals[f]) && !inside(c - h * normals[f]) ? 1 : 0;
  }
  return {flipped, inward};
}

// Mean angle between the estimated normals and the true ones, over the faces `only` accepts.
template <class Shape, class Only>
double mean_angle_error(const Digital_surface& s, const Normal_map& normals, const Shape& shape, Only only) {
  const auto centroids = s.centroid_map();
  double sum = 0;
  std::size_t count = 0;
  for (auto f : s.mesh().faces()) {
    if (!only(f)) continue;
    const Point_3& c = centroids[f];
    const Eigen::Vector3d truth = shape.normal(Eigen::Vector3d(c.x(), c.y(), c.z()));
    sum += std::acos(std::clamp(normals[f].x() * truth[0] + normals[f].y() * truth[1] + normals[f].z() * truth[2], -1.0, 1.0));
    ++count;
  }
  return sum / double(std::max<std::size_t>(count, 1));
}

TEST(NormalRepair, NormalsAcrossAThinGapNeverPointInward) {
  const Ball_in_shell shape;  // a gap of 2 voxels; the default R is 5.9 voxels
  Digital_surface s(gauss_digitize(shape, 1.0));
  const Normal_map plain = test::add_vector_map(s, "f:plain"), repaired = test::add_vector_map(s, "f:repaired");
  const II_summary before = estimate_ii_normals(s, plain, parameters::normal_repair(false));
  const II_summary after = estimate_ii_normals(s, repaired);
  const std::size_t n = s.number_of_surfels();
  // Without the repair the ball holds the facing sheet: many normals are flipped (27 %).
  EXPECT_GT(wrong_sides(s, plain).first, n / 10);
  EXPECT_EQ(before.repaired + before.oriented_by_trivial, 0u);
  const auto [flipped, inward] = wrong_sides(s, repaired);
  EXPECT_EQ(flipped, 0u);
  EXPECT_EQ(inward, 0u);
  EXPECT_GT(after.repaired, n / 10);
  EXPECT_DOUBLE_EQ(after.smallest_radius, Scale_rule_defaults::ii_smallest_radius_steps);
  // The per-surfel record agrees with the counts; a repaired normal came from a smaller ball.
  ASSERT_EQ(after.repairs.size(), n);
  std::size_t smaller = 0, trivial = 0;
  for (std::size_t i = 0; i < n; ++i) {
    const Normal_repair k = after.repairs[i];
    smaller += k == Normal_repair::smaller_ball ? 1 : 0;
    trivial += k == Normal_repair::trivial ? 1 : 0;
    if (k == Normal_repair::none) {
      EXPECT_EQ(after.radii[i], after.radius);
    }
    if (k == Normal_repair::smaller_ball) {
      EXPECT_LT(after.radii[i], after.radius);
      EXPECT_GE(after.radii[i], after.smallest_radius);
    }
  }
  EXPECT_EQ(smaller, after.repaired);
  EXPECT_EQ(trivial, after.fallbacks);
  // The repaired normals are at least as good as those of the ball alone, without the shell,
  // estimated everywhere with the smallest ball (a repaired normal comes from a ball that large
  // or larger, on one sheet).
  const auto is_repaired = [&](Face_index f) { return after.repairs[std::size_t(f)] == Normal_repair::smaller_ball; };
  const double repaired_error = mean_angle_error(s, repaired, shape, is_repaired);
  Ball_in_shell alone = shape;
  alone.shell_in = alone.shell_out = 0;  // no shell (no lattice point at the centre itself)
  Digital_surface lone(gauss_digitize(alone, 1.0));
  const Normal_map smallest = test::add_vector_map(lone, "f:smallest");
  estimate_ii_normals(lone, smallest, parameters::radius(after.smallest_radius));
  const double lone_error = mean_angle_error(lone, smallest, alone, [](Face_index) { return true; });
  EXPECT_LE(repaired_error, lone_error);
  std::cout << "mean angle error: repaired " << repaired_error << ", the lone ball at R = " << after.smallest_radius << ": "
            << lone_error << ", unrepaired " << mean_angle_error(s, plain, shape, is_repaired) << "\n";
}

TEST(NormalRepair, BallsOnOneSheetAreLeftAsTheyWere) {
  // On smooth shapes thicker than the ball every estimate is consistent: the repair changes
  // nothing, to the bit.
  const Sphere_shape sphere;
  const Ellipsoid_shape ellipsoid(Eigen::Vector3d::Zero(), Eigen::Vector3d(1.0, 0.8, 0.6));
  for (const Implicit_shape* shape : {static_cast<const Implicit_shape*>(&sphere), static_cast<const Implicit_shape*>(&ellipsoid)}) {
    for (const double h : {0.1, 0.04}) {
      Digital_surface s(gauss_digitize(*shape, h));
      const Normal_map a = test::add_vector_map(s, "f:a"), b = test::add_vector_map(s, "f:b");
      const II_summary on = estimate_ii_normals(s, a), off = estimate_ii_normals(s, b, parameters::normal_repair(false));
      EXPECT_EQ(on.repaired + on.oriented_by_trivial + on.fallbacks, 0u) << shape->name() << " h " << h;
      for (auto f : s.mesh().faces()) ASSERT_EQ(a[f], b[f]);
    }
  }
}

TEST(NormalRepair, IsExactUnderScaling) {
  // The same voxels at voxel size 1 and 1/4 (a power of two: the lattice is the same): the same
  // repairs, radii scaled by 1/4, the same normals.
  Ball_in_shell big, small;
  big.shell_in = 19;
  small = big;
  small.scale = 0.25;
  Digital_surface a(gauss_digitize(big, 1.0)), b(gauss_digitize(small, 0.25));
  ASSERT_EQ(a.number_of_surfels(), b.number_of_surfels());
  const Normal_map na = test::add_vector_map(a, "f:n"), nb = test::add_vector_map(b, "f:n");
  const II_summary sa = estimate_ii_normals(a, na), sb = estimate_ii_normals(b, nb);
  EXPECT_GT(sa.repaired, 0u);
  EXPECT_EQ(sa.repaired, sb.repaired);
  EXPECT_EQ(sa.oriented_by_trivial, sb.oriented_by_trivial);
  EXPECT_EQ(sa.fallbacks, sb.fallbacks);
  EXPECT_NEAR(sb.smallest_radius, 0.25 * sa.smallest_radius, 1e-15);
  for (std::size_t i = 0; i < a.number_of_surfels(); ++i) {
    ASSERT_EQ(sa.repairs[i], sb.repairs[i]);
    ASSERT_NEAR(sb.radii[i], 0.25 * sa.radii[i], 1e-12);
    ASSERT_LE(std::sqrt((na[Digital_surface::face(i)] - nb[Digital_surface::face(i)]).squared_length()), 1e-12);
  }
}

TEST(NormalRepair, FastEqualsBruteForceAndIsStoredWithTheNormals) {
  Ball_in_shell shape;
  shape.ball = 8, shape.shell_in = 10, shape.shell_out = 13;
  Digital_surface s(gauss_digitize(shape, 1.0));
  expect_fast_equals_brute_force(s, {});
  // estimate_normals keeps the per-surfel record with the normals; other normals clear it.
  const Normals_info info = estimate_normals(s);
  EXPECT_GT(info.repaired, 0u);
  ASSERT_EQ(s.normal_repairs().size(), s.number_of_surfels());
  std::size_t ones = 0;
  for (std::uint8_t k : s.normal_repairs()) ones += k == std::uint8_t(Normal_repair::smaller_ball) ? 1 : 0;
  EXPECT_EQ(ones, info.repaired);
  estimate_normals(s, Normal_estimator::trivial);
  EXPECT_TRUE(s.normal_repairs().empty());
  EXPECT_TRUE(s.normal_radii().empty());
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
