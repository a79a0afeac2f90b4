// Tests of support/scale_rules.h and of the scale consistency it gives every estimator: the
// rules themselves (the article's at L = 1, homogeneous of degree 1 and 2), the measured length
// L = 3V/A (the radius of a ball), and the same voxels at three voxel sizes, or a mesh in
// millimetres and in metres, giving results that scale exactly like the input.
#include "dlap/support/scale_rules.h"

#include <gtest/gtest.h>

#include <cmath>
#include <string>
#include <vector>

#include "dlap/applications/spectrum.h"
#include "dlap/estimation/mean_curvature_estimators.h"
#include "dlap/estimation/normal_estimation.h"
#include "dlap/io/mesh_input.h"
#include "dlap/io/volume_io.h"
#include "dlap/operators/heat_laplacian.h"
#include "dlap/volume/digitization.h"
#include "fixtures.h"

namespace {

using namespace dlap;

TEST(ScaleRules, AreTheArticlesRulesAtUnitLength) {
  EXPECT_DOUBLE_EQ(scaled_radius(2.0, 0.125, 1.0), 1.0);             // R = 2 h^(1/3)
  EXPECT_DOUBLE_EQ(scaled_time(0.5, 1.0 / 3.0, 0.125, 1.0), 0.25);  // t = c h^(1/3)
  EXPECT_DOUBLE_EQ(scaled_time(0.1, 0.5, 0.04, 1.0), 0.02);         // t = c h^(1/2)
  EXPECT_DOUBLE_EQ(ii_radius(0.008), 0.4);
  EXPECT_DOUBLE_EQ(heat_kernel_time(0.125, parameters::t_coefficient(0.5)), 0.25);
}

TEST(ScaleRules, ScaleLikeLengthsAndAreas) {
  for (double s : {1e-3, 0.37, 25.0, 4096.0}) {
    EXPECT_NEAR(scaled_radius(2.0, s * 0.02, s * 3.0), s * scaled_radius(2.0, 0.02, 3.0), 1e-14 * s);
    EXPECT_NEAR(scaled_time(0.3, 0.25, s * 0.02, s * 3.0), s * s * scaled_time(0.3, 0.25, 0.02, 3.0), 1e-14 * s * s);
  }
  // A radius in voxels grows like (L/h)^(2/3): a sphere of 64 voxels gets 4 times the radius in
  // voxels of one of 8 voxels.
  EXPECT_NEAR(scaled_radius(1.0, 1.0, 64.0) / scaled_radius(1.0, 1.0, 8.0), 4.0, 1e-12);
}

TEST(ScaleRules, RejectNonPositiveLengths) {
  EXPECT_THROW(scaled_radius(2.0, 0.1, 0.0), Input_error);
  EXPECT_THROW(scaled_radius(2.0, 0.1, -1.0), Input_error);
  EXPECT_THROW(scaled_time(0.3, 1.0 / 3.0, 0.1, std::nan("")), Input_error);
  EXPECT_THROW(heat_kernel_time(0.1, parameters::length_scale(0.0)), Input_error);
  EXPECT_THROW(ii_radius(0.1, parameters::length_scale(-2.0)), Input_error);
  EXPECT_THROW(volume_to_area_length(10, 0, 1.0), Input_error);
}

// 3V/A with the digital area divided by 3/2 tends to the radius of a digitized ball (the
// digital area of ∂B_r tends to ∫ |n|_1 dA = (3/2) 4π r²).
TEST(ScaleRules, LengthScaleOfADigitizedBallTendsToItsRadius) {
  for (double h : {1.0 / 8, 1.0 / 16, 1.0 / 32, 1.0 / 64}) {
    const Digital_surface s(gauss_digitize(Sphere_shape(Eigen::Vector3d::Zero(), 2.0), 2.0 * h));
    EXPECT_NEAR(s.length_scale(), 2.0, 0.02) << "h = " << h;
  }
}

// Ĥ of every estimator on the surface of `volume` (II normals, defaults: L measured).
std::vector<std::vector<double>> all_estimates(const Binary_volume<>& volume, double& area, Eigen::VectorXd& eigenvalues) {
  Digital_surface surface(volume);
  area = estimate_normals(surface, Normal_estimator::ii).area;
  std::vector<std::vector<double>> all;
  for (const std::string& name : mean_curvature_estimator_names()) {
    auto H = test::add_scalar_map(surface, ("f:H_" + name).c_str());
    estimate_mean_curvature(name, surface, {}, H);
    std::vector<double> values;
    for (Face_index f : surface.mesh().faces()) values.push_back(H[f]);
    all.push_back(values);
  }
  Spectrum_options options;
  options.count = 4;
  eigenvalues = heat_laplacian_eigenpairs(Heat_laplacian(surface), options).values;
  return all;
}

// The same voxels with voxels of side 1, 10^-3 and 37.5: H scales by 1/s, areas by s², the
// eigenvalues of L_h by 1/s², for every estimator, to rounding.
TEST(ScaleRules, TheVoxelSizeScalesEveryEstimateExactly) {
  Binary_volume<> volume = read_voxel_image(std::string(DLAP_DATA_DIR) + "/bunny-32.vol", Voxel_selection{});
  double area1 = 0;
  Eigen::VectorXd lambda1;
  const auto H1 = all_estimates(volume, area1, lambda1);
  for (double s : {1e-3, 37.5}) {
    volume.set_geometry(s, {-3.0 * s, 1.5 * s, 0.0});
    double area = 0;
    Eigen::VectorXd lambda;
    const auto H = all_estimates(volume, area, lambda);
    EXPECT_NEAR(area / (s * s), area1, 1e-9 * area1) << "s = " << s;
    for (Eigen::Index i = 0; i < lambda1.size(); ++i)
      EXPECT_NEAR(lambda[i] * s * s, lambda1[i], 1e-7 * std::abs(lambda1[lambda1.size() - 1])) << "s = " << s << ", λ" << i;
    for (std::size_t e = 0; e < H1.size(); ++e) {
      double worst = 0, largest = 0;
      for (std::size_t f = 0; f < H1[e].size(); ++f) {
        worst = std::max(worst, std::abs(H[e][f] * s - H1[e][f]));
        largest = std::max(largest, std::abs(H1[e][f]));
      }
      EXPECT_LT(worst, 1e-9 * largest) << mean_curvature_estimator_names()[e] << ", s = " << s;
    }
  }
}

// tref.off in its units and the same mesh with every coordinate divided by 1000 (millimetres
// to metres): at the default step (longest side / 64) the same voxels, and H × 1000.
TEST(ScaleRules, AMeshInMetresGivesTheVoxelsAndCurvaturesOfItInMillimetres) {
  Surface_mesh millimetres = read_closed_mesh(std::string(DLAP_DATA_DIR) + "/tref.off");
  Surface_mesh metres = millimetres;
  for (auto v : metres.vertices()) {
    const Point_3 p = metres.point(v);
    metres.point(v) = Point_3(p.x() / 1000, p.y() / 1000, p.z() / 1000);
  }
  const Mesh_shape mm(std::move(millimetres)), m(std::move(metres));
  const Binary_volume<> vmm = gauss_digitize(mm, mm.bounding_box().extent().maxCoeff() / 64);
  const Binary_volume<> vm = gauss_digitize(m, m.bounding_box().extent().maxCoeff() / 64);
  ASSERT_EQ(vmm.dims(), vm.dims());
  std::size_t different = 0;
  for (std::size_t i = 0; i < vmm.size(); ++i) different += vmm.at(i) != vm.at(i) ? 1 : 0;
  EXPECT_EQ(different, 0u);
  EXPECT_GT(vmm.count(), 1000u);
  for (const char* name : {"cnc", "lh"}) {
    Digital_surface smm(vmm), sm(vm);
    estimate_normals(smm, Normal_estimator::ii);
    estimate_normals(sm, Normal_estimator::ii);
    auto Hmm = test::add_scalar_map(smm, "f:H"), Hm = test::add_scalar_map(sm, "f:H");
    estimate_mean_curvature(name, smm, {}, Hmm);
    estimate_mean_curvature(name, sm, {}, Hm);
    double worst = 0, largest = 0;
    for (Face_index f : smm.mesh().faces()) {
      worst = std::max(worst, std::abs(Hm[f] / 1000 - Hmm[f]));
      largest = std::max(largest, std::abs(Hmm[f]));
    }
    EXPECT_LT(worst, 1e-9 * largest) << name;
  }
}

}  // namespace
