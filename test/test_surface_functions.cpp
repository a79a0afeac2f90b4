// Tests of include/dlap/surface/surface_functions.h on the digitized unit sphere: centroids, u(ṡ),
// the tube extension u(ξ(ṡ)) and Δ_S u(ξ(ṡ)) against the closed forms of METHOD §4
// (ξ(x) = x / |x|; Δ_S z = -2z, Δ_S x^2 = 2 - 6x^2, Δ_S e^x = e^x (1 - 2x - x^2)).
#include <dlap/surface/digital_surface.h>
#include <dlap/volume/digitization.h>
#include <dlap/surface/surface_functions.h>

#include <gtest/gtest.h>

#include <cmath>

namespace {

using Eigen::Vector3d;

struct Sphere_fixture : ::testing::Test {
  static void SetUpTestSuite() {
    surface = new dlap::Digital_surface(dlap::gauss_digitize(shape, 0.1));
  }
  static void TearDownTestSuite() { delete surface; }
  static inline const dlap::Sphere_shape shape{};
  static inline dlap::Digital_surface* surface = nullptr;
};

TEST_F(Sphere_fixture, CentroidsAreTheFaceCentroidsInFaceOrder) {
  const dlap::Digital_surface& s = *surface;
  const Eigen::MatrixXd x = dlap::centroid_coordinates(s);
  ASSERT_EQ(x.rows(), 1902);
  ASSERT_EQ(x.cols(), 3);
  const auto centroid = s.centroid_map();
  for (dlap::Face_index f : s.mesh().faces()) {
    const Eigen::Index i = Eigen::Index(std::size_t(f));
    EXPECT_EQ(x(i, 0), centroid[f].x());
    EXPECT_EQ(x(i, 1), centroid[f].y());
    EXPECT_EQ(x(i, 2), centroid[f].z());
    // On the lattice (h/2) Z^3 with exactly one odd coordinate, and near the sphere.
    int odd = 0;
    for (int a = 0; a < 3; ++a) {
      const double q = x(i, a) / 0.05;
      EXPECT_NEAR(q, std::round(q), 1e-9);
      odd += std::abs(long(std::llround(q))) % 2;
    }
    EXPECT_EQ(odd, 1);
    EXPECT_LT(std::abs(x.row(i).norm() - 1.0), 0.1);
  }
}

TEST_F(Sphere_fixture, AmbientValuesAtCentroids) {
  const dlap::Digital_surface& s = *surface;
  const Eigen::MatrixXd x = dlap::centroid_coordinates(s);
  const auto z = dlap::make_ambient_function("z"), x2 = dlap::make_ambient_function("x2"),
             ex = dlap::make_ambient_function("ex");
  const Eigen::VectorXd fz = dlap::ambient_on_surfels(s, *z), fx2 = dlap::ambient_on_surfels(s, *x2),
                        fex = dlap::ambient_on_surfels(s, *ex);
  ASSERT_EQ(fz.size(), x.rows());
  for (Eigen::Index i = 0; i < x.rows(); ++i) {
    EXPECT_EQ(fz[i], x(i, 2));
    EXPECT_EQ(fx2[i], x(i, 0) * x(i, 0));
    EXPECT_DOUBLE_EQ(fex[i], std::exp(x(i, 0)));
  }
}

TEST_F(Sphere_fixture, TubeExtensionIsTheValueAtTheRadialProjection) {
  const dlap::Digital_surface& s = *surface;
  const Eigen::MatrixXd x = dlap::centroid_coordinates(s);
  const auto z = dlap::make_ambient_function("z"), x2 = dlap::make_ambient_function("x2"),
             ex = dlap::make_ambient_function("ex");
  const Eigen::VectorXd fz = dlap::tube_extension(s, shape, *z), fx2 = dlap::tube_extension(s, shape, *x2),
                        fex = dlap::tube_extension(s, shape, *ex);
  const auto formula = dlap::make_ambient_function("x*y+z");
  const Eigen::VectorXd ff = dlap::tube_extension(s, shape, *formula);
  for (Eigen::Index i = 0; i < x.rows(); ++i) {
    const Vector3d p = Vector3d(x.row(i).transpose()).normalized();
    EXPECT_NEAR(fz[i], p.z(), 1e-14);
    EXPECT_NEAR(fx2[i], p.x() * p.x(), 1e-14);
    EXPECT_NEAR(fex[i], std::exp(p.x()), 1e-14);
    EXPECT_NEAR(ff[i], p.x() * p.y() + p.z(), 1e-12);
  }
  // The extension differs from the value at the centroid by O(h) (|ṡ| - 1 is up to ~h).
  const Eigen::VectorXd at_centroids = dlap::ambient_on_surfels(s, *z);
  EXPECT_GT((fz - at_centroids).cwiseAbs().maxCoeff(), 1e-3);
  EXPECT_LT((fz - at_centroids).cwiseAbs().maxCoeff(), 0.1);
}

TEST_F(Sphere_fixture, TrueLaplaceBeltramiMatchesTheClosedForms) {
  const dlap::Digital_surface& s = *surface;
  const Eigen::MatrixXd x = dlap::centroid_coordinates(s);
  const auto z = dlap::make_ambient_function("z"), x2 = dlap::make_ambient_function("x2"),
             ex = dlap::make_ambient_function("ex");
  const Eigen::VectorXd lz = dlap::true_laplace_beltrami(s, shape, *z),
                        lx2 = dlap::true_laplace_beltrami(s, shape, *x2),
                        lex = dlap::true_laplace_beltrami(s, shape, *ex);
  // A formula's derivatives are numerical (Richardson): same values to about 1e-8.
  const auto ex_formula = dlap::make_ambient_function("exp(x)");
  const Eigen::VectorXd lf = dlap::true_laplace_beltrami(s, shape, *ex_formula);
  for (Eigen::Index i = 0; i < x.rows(); ++i) {
    const Vector3d p = Vector3d(x.row(i).transpose()).normalized();
    EXPECT_NEAR(lz[i], -2 * p.z(), 1e-12);
    EXPECT_NEAR(lx2[i], 2 - 6 * p.x() * p.x(), 1e-12);
    EXPECT_NEAR(lex[i], std::exp(p.x()) * (1 - 2 * p.x() - p.x() * p.x()), 1e-12);
    EXPECT_NEAR(lf[i], lex[i], 1e-7);
  }
}

TEST(SurfaceFunctions, SphereOfRadiusTwoOffCentre) {
  // Δ_S z = -2 (z - c_z) / r^2 on the sphere of centre c and radius r.
  const dlap::Sphere_shape ball(Vector3d(0.1, -0.2, 0.3), 2.0);
  const dlap::Digital_surface s(dlap::gauss_digitize(ball, 0.2));
  const auto z = dlap::make_ambient_function("z");
  const Eigen::VectorXd f = dlap::tube_extension(s, ball, *z);
  const Eigen::VectorXd l = dlap::true_laplace_beltrami(s, ball, *z);
  ASSERT_EQ(f.size(), Eigen::Index(s.number_of_surfels()));
  for (Eigen::Index i = 0; i < f.size(); ++i) EXPECT_NEAR(l[i], -2 * (f[i] - 0.3) / 4.0, 1e-12);
}

TEST(SurfaceFunctions, AnEmptySurfaceIsAnError) {
  const dlap::Digital_surface empty;
  const dlap::Sphere_shape ball;
  const auto z = dlap::make_ambient_function("z");
  EXPECT_THROW(dlap::centroid_coordinates(empty), dlap::Input_error);
  EXPECT_THROW(dlap::ambient_on_surfels(empty, *z), dlap::Input_error);
  EXPECT_THROW(dlap::tube_extension(empty, ball, *z), dlap::Input_error);
  EXPECT_THROW(dlap::true_laplace_beltrami(empty, ball, *z), dlap::Input_error);
}

}  // namespace
