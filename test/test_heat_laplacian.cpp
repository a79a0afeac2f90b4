// Tests of heat_laplacian.h: fast path vs dense reference, structure (constants, symmetry,
// A 1 = 0), truncation bound, convergence on the unit sphere, bad input.
#include "dlap/operators/heat_laplacian.h"

#include <gtest/gtest.h>

#include <cmath>
#include <string>

#include "dlap/volume/digitization.h"
#include "dlap/shapes/implicit_shapes.h"
#include "dlap/estimation/normal_estimation.h"
#include "dlap/io/volume_io.h"

namespace {

using namespace dlap;
using Scalar_map = Surface_mesh::Property_map<Face_index, double>;

// A digital surface with μ from II normals (or true normals of `truth` when given).
struct Surface_setup {
  Binary_volume<> volume;
  Digital_surface surface;
  Scalar_map mu() const { return surface.mesh.property_map<Face_index, double>(property_names::measure).first; }
};

Surface_setup make_setup(Binary_volume<> volume, const Implicit_shape* truth = nullptr, const Named_parameters& np = {}) {
  Surface_setup s{std::move(volume), {}};
  s.surface = make_digital_surface(s.volume);
  auto normals = s.surface.mesh.add_property_map<Face_index, Vector_3>(property_names::normal).first;
  if (truth)
    estimate_true_normals(s.surface.mesh, *truth, normals);
  else
    estimate_ii_normals(s.surface.mesh, s.volume, normals, np);
  auto mu = s.surface.mesh.add_property_map<Face_index, double>(property_names::measure).first;
  compute_surfel_measures(s.surface.mesh, s.volume.h(), normals, mu);
  return s;
}

Eigen::MatrixXd test_functions(const Surface_mesh& mesh) {
  const auto centroids = centroid_map(mesh);
  Eigen::MatrixXd f(Eigen::Index(mesh.number_of_faces()), 3);
  for (auto face : mesh.faces()) {
    const Point_3& p = centroids[face];
    const Eigen::Index i = Eigen::Index(std::size_t(face));
    f(i, 0) = p.z();
    f(i, 1) = p.x() * p.x();
    f(i, 2) = std::exp(p.x()) + 0.3 * p.y();
  }
  return f;
}

double max_relative_difference(const Eigen::MatrixXd& a, const Eigen::MatrixXd& b) {
  return (a - b).cwiseAbs().maxCoeff() / std::max(b.cwiseAbs().maxCoeff(), 1e-300);
}

void expect_fast_equals_dense(const Surface_setup& s, const Named_parameters& np) {
  const Heat_laplacian L(s.surface.mesh, s.volume.h(), s.mu(), np);
  const Eigen::MatrixXd f = test_functions(s.surface.mesh);
  const double d = max_relative_difference(L.apply(f), L.apply_dense(f));
  EXPECT_LE(d, 1e-10) << "t = " << L.t();
  // One column at a time gives the same as all at once, and so do face property maps.
  EXPECT_LE(max_relative_difference(L.apply(f.col(1)), L.apply(f).col(1)), 1e-13);
  Surface_mesh mesh = s.surface.mesh;
  auto in = mesh.add_property_map<Face_index, double>("f:in").first;
  auto out = mesh.add_property_map<Face_index, double>("f:out").first;
  for (auto face : mesh.faces()) in[face] = f(Eigen::Index(std::size_t(face)), 1);
  L.apply(mesh, in, out);
  const Eigen::MatrixXd column = L.apply(f.col(1));
  for (auto face : mesh.faces()) ASSERT_EQ(out[face], column(Eigen::Index(std::size_t(face)), 0));
}

TEST(HeatLaplacian, FastEqualsDenseOnSphereTorusAndImage) {
  const Sphere_shape sphere;
  const Torus_shape torus(Eigen::Vector3d(0.1, 0, 0), 1.0, 0.4);
  const Surface_setup ball = make_setup(gauss_digitize(sphere, 0.1));
  const Surface_setup ring = make_setup(gauss_digitize(torus, 0.07), nullptr, parameters::radius_k(1.0));
  Binary_volume<> bunny = read_voxel_image(std::string(DLAP_DATA_DIR) + "/bunny-32.vol");
  bunny.set_geometry(1.0 / 32.0);  // a bunny of unit size
  const Surface_setup image = make_setup(std::move(bunny), nullptr, parameters::radius(0.15));
  for (double alpha : {1.0, 1.0 / 3.0}) {
    for (double c : {0.1, 1.0}) {
      const auto np = parameters::alpha(alpha).t_coefficient(c);
      expect_fast_equals_dense(ball, np);
      expect_fast_equals_dense(ring, np);
      expect_fast_equals_dense(image, np);
    }
  }
}

TEST(HeatLaplacian, ConstantsAreInTheKernelAndTheSymmetricFormIsSymmetric) {
  const Surface_setup ball = make_setup(gauss_digitize(Sphere_shape(), 0.1));
  const Heat_laplacian L(ball.surface.mesh, 0.1, ball.mu(), parameters::alpha(1.0).t_coefficient(1.0));
  const Eigen::MatrixXd ones = Eigen::MatrixXd::Constant(Eigen::Index(L.size()), 1, 2.5);
  EXPECT_LT(L.apply(ones).cwiseAbs().maxCoeff(), 1e-11);
  EXPECT_EQ(L.apply_dense(ones).cwiseAbs().maxCoeff(), 0.0);
  const Eigen::SparseMatrix<double> A = L.symmetric_matrix(1e-14);
  const Eigen::SparseMatrix<double> At = A.transpose();
  EXPECT_LT((A - At).cwiseAbs().sum(), 1e-12 * A.cwiseAbs().sum());
  const Eigen::VectorXd one = Eigen::VectorXd::Ones(A.rows());
  EXPECT_LT((A * one).cwiseAbs().maxCoeff(), 1e-12 * A.diagonal().cwiseAbs().maxCoeff());
  // A = M L_h.
  const Eigen::SparseMatrix<double> Lm = L.sparse_matrix(1e-14);
  const Eigen::MatrixXd f = test_functions(ball.surface.mesh);
  const Eigen::VectorXd Mf = L.measures().cwiseProduct(Lm * f.col(0));
  EXPECT_LT((A * f.col(0) - Mf).cwiseAbs().maxCoeff(), 1e-12 * Mf.cwiseAbs().maxCoeff());
  // Negative semi-definite: f^T A f <= 0.
  for (Eigen::Index c = 0; c < 3; ++c) EXPECT_LE(f.col(c).dot(A * f.col(c)), 0.0);
}

TEST(HeatLaplacian, TruncationStaysWithinTheStatedBound) {
  const Surface_setup ball = make_setup(gauss_digitize(Sphere_shape(), 0.07));
  const Heat_laplacian L(ball.surface.mesh, 0.07, ball.mu(), parameters::alpha(1.0).t_coefficient(0.5));
  const Eigen::MatrixXd f = test_functions(ball.surface.mesh);
  const Eigen::MatrixXd dense = L.apply_dense(f);
  for (double epsilon : {1e-3, 1e-6, 1e-10}) {
    const Eigen::SparseMatrix<double> S = L.sparse_matrix(epsilon);
    const Eigen::MatrixXd sparse = S * f;
    // Each dropped pair has weight below ε: |error(s)| <= C ε Σ_r μ_r |f_r - f_s|.
    const double C = L.normalization();
    for (Eigen::Index c = 0; c < 3; ++c)
      for (Eigen::Index s = 0; s < dense.rows(); ++s) {
        const double bound = C * epsilon * (L.measures().array() * (f.col(c).array() - f(s, c)).abs()).sum();
        ASSERT_LE(std::abs(sparse(s, c) - dense(s, c)), bound * (1 + 1e-9) + 1e-12) << "epsilon " << epsilon;
      }
    if (epsilon == 1e-3) {
      EXPECT_LT(double(S.nonZeros()), 0.5 * double(L.size()) * double(L.size()));
    }
  }
}

TEST(HeatLaplacian, ConvergesOnTheUnitSphereWithTrueNormals) {
  const Sphere_shape sphere;
  std::vector<double> steps{0.1, 0.05, 0.025};
  std::array<std::vector<double>, 3> errors;
  for (double h : steps) {
    const Surface_setup s = make_setup(gauss_digitize(sphere, h), &sphere);
    const Heat_laplacian L(s.surface.mesh, h, s.mu(), parameters::alpha(1.0 / 3.0).t_coefficient(0.1));
    // Tube extension: f = u(ξ(ṡ)); truth Δ_S u at ξ(ṡ) (METHOD §4).
    const auto centroids = centroid_map(s.surface.mesh);
    Eigen::MatrixXd f(Eigen::Index(L.size()), 3), truth(Eigen::Index(L.size()), 3);
    for (auto face : s.surface.mesh.faces()) {
      const Point_3& c = centroids[face];
      const Eigen::Vector3d p = sphere.project(Eigen::Vector3d(c.x(), c.y(), c.z()));
      const Eigen::Index i = Eigen::Index(std::size_t(face));
      f.row(i) << p.z(), p.x() * p.x(), std::exp(p.x());
      truth.row(i) << -2 * p.z(), 2 - 6 * p.x() * p.x(), std::exp(p.x()) * (1 - 2 * p.x() - p.x() * p.x());
    }
    const Eigen::MatrixXd Lf = L.apply(f);
    for (int c = 0; c < 3; ++c) errors[std::size_t(c)].push_back((Lf.col(c) - truth.col(c)).cwiseAbs().maxCoeff());
  }
  for (int c = 0; c < 3; ++c) {
    const auto& e = errors[std::size_t(c)];
    std::cout << "u" << c << ": l_inf " << e[0] << " " << e[1] << " " << e[2] << "\n";
    EXPECT_LT(e[1], e[0]);
    EXPECT_LT(e[2], e[1]);
    const double gamma = std::log(e[0] / e[2]) / std::log(steps[0] / steps[2]);
    EXPECT_GT(gamma, 0.0);
  }
}

TEST(HeatLaplacian, BadInputIsRejected) {
  const Surface_setup ball = make_setup(gauss_digitize(Sphere_shape(), 0.2));
  const auto mu = ball.mu();
  EXPECT_THROW(Heat_laplacian(ball.surface.mesh, 0.2, mu, parameters::t(-1.0)), Input_error);
  EXPECT_THROW(Heat_laplacian(ball.surface.mesh, 0.2, mu, parameters::t(std::nan(""))), Input_error);
  EXPECT_THROW(Heat_laplacian(ball.surface.mesh, 0.2, mu, parameters::alpha(0.0)), Input_error);
  EXPECT_THROW(Heat_laplacian(ball.surface.mesh, 0.2, mu, parameters::t_coefficient(-0.1)), Input_error);
  EXPECT_THROW(Heat_laplacian(ball.surface.mesh, 0.0, mu), Input_error);
  EXPECT_THROW(Heat_laplacian({}, {}, 0.1, 0.1), Input_error);
  const Heat_laplacian L(ball.surface.mesh, 0.2, mu);
  EXPECT_THROW(L.apply(Eigen::MatrixXd::Zero(3, 1)), Input_error);          // wrong size
  Eigen::MatrixXd nan = Eigen::MatrixXd::Zero(Eigen::Index(L.size()), 1);
  nan(0, 0) = std::nan("");
  EXPECT_THROW(L.apply(nan), Input_error);
  EXPECT_THROW(L.sparse_matrix(0.0), Input_error);
  EXPECT_THROW(L.sparse_matrix(1.5), Input_error);
  // The default t is 0.1 h^(1/3).
  EXPECT_NEAR(L.t(), 0.1 * std::cbrt(0.2), 1e-15);
}

}  // namespace

namespace {

// Off-lattice operator: on the surfel centroids with μ as weights it is L_h itself.
TEST(PointHeatLaplacian, AgreesWithTheLatticeOperatorAndTruncatesWithinTheBound) {
  const Surface_setup ball = make_setup(dlap::gauss_digitize(dlap::Sphere_shape(), 0.1));
  const dlap::Heat_laplacian L(ball.surface.mesh, 0.1, ball.mu(), dlap::parameters::t(0.02));
  std::vector<Eigen::Vector3d> points;
  for (const auto& q : L.half_lattice()) points.push_back(0.05 * Eigen::Vector3d(q[0], q[1], q[2]));
  const std::vector<double> weights(L.measures().data(), L.measures().data() + L.size());
  const Eigen::MatrixXd f = test_functions(ball.surface.mesh);
  const Eigen::MatrixXd reference = L.apply(f);
  const dlap::Point_heat_laplacian all(points, weights, L.t());
  EXPECT_LE(max_relative_difference(all.apply(f), reference), 1e-10);
  const dlap::Point_heat_laplacian cut(points, weights, L.t(), 1e-6);
  // Each dropped weight is below ε: |error| <= C ε Σ a |f_r - f_s|, at most ~1e-6 relative here.
  EXPECT_LE(max_relative_difference(cut.apply(f), reference), 1e-5);
  EXPECT_GT(max_relative_difference(cut.apply(f), reference), 0.0);
  EXPECT_THROW(dlap::Point_heat_laplacian(points, {}, 0.1), dlap::Input_error);
  EXPECT_THROW(dlap::Point_heat_laplacian(points, weights, -1.0), dlap::Input_error);
  EXPECT_THROW(all.apply(Eigen::MatrixXd::Zero(2, 1)), dlap::Input_error);
}

}  // namespace
