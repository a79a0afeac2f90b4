// Tests of sheet_heat_laplacian.h: L_h's rows summed over each surfel's own sheet, against
// L_h's lattice convolution where the kernel sees one sheet, and against L_h of each part
// alone where it sees two.
#include "dlap/operators/sheet_heat_laplacian.h"

#include <gtest/gtest.h>

#include <map>
#include <numeric>

#include "dlap/estimation/normal_estimation.h"
#include "dlap/operators/heat_laplacian.h"
#include "dlap/surface/surface_functions.h"
#include "dlap/volume/digitization.h"
#include "fixtures.h"

namespace {

using namespace dlap;

// Voxels of side 1 inside a ball of radius `ball`, or in the shell from `shell_in` to
// `shell_out` (0: none) around the same centre, off the lattice.
struct Ball_and_shell {
  double ball = 10, shell_in = 0, shell_out = 0;
  Bounding_box bounding_box() const {
    const double r = std::max(ball, shell_out) + 1;
    return {Eigen::Vector3d::Constant(-r), Eigen::Vector3d::Constant(r)};
  }
  bool contains(const Eigen::Vector3d& p) const {
    const double r = (p - Eigen::Vector3d(0.173, 0.311, 0.237)).norm();
    return (ball > 0 && r <= ball) || (r >= shell_in && r <= shell_out);
  }
};

std::vector<std::size_t> all_rows(const Digital_surface& s) {
  std::vector<std::size_t> rows(s.number_of_surfels());
  std::iota(rows.begin(), rows.end(), std::size_t(0));
  return rows;
}

TEST(SheetHeatLaplacian, EqualsLhWhereTheKernelSeesOneSheet) {
  // A lone ball: every surfel of the kernel's ball is reached along the surface.
  Digital_surface s(gauss_digitize(Ball_and_shell{}, 1.0));
  estimate_normals(s);
  const double t = 3.0;  // σ = 2.4 voxels on a ball of radius 10
  const Heat_laplacian L(s, parameters::t(t));
  const Eigen::MatrixXd x = centroid_coordinates(s);
  const Eigen::MatrixXd full = L.apply(x);
  Sheet_rows_summary summary;
  const Eigen::MatrixXd sheet = sheet_restricted_heat_laplacian_rows(s, t, all_rows(s), x, {}, &summary);
  EXPECT_LE((sheet - full).cwiseAbs().maxCoeff(), 1e-9 * full.cwiseAbs().maxCoeff());
  EXPECT_EQ(summary.rows, s.number_of_surfels());
  EXPECT_NEAR(summary.reach, std::sqrt(4 * t * std::log(1e12)), 1e-12);
  EXPECT_GT(summary.least_reached, 100u);
  // Rows by index, in any order, and one at a time in sequence: the same values.
  const std::vector<std::size_t> some{7, 3, 500};
  const Eigen::MatrixXd picked = sheet_restricted_heat_laplacian_rows(s, t, some, x, parameters::parallel(false));
  for (std::size_t k = 0; k < some.size(); ++k)
    EXPECT_LE((picked.row(Eigen::Index(k)) - sheet.row(Eigen::Index(some[k]))).cwiseAbs().maxCoeff(), 1e-15);
}

TEST(SheetHeatLaplacian, LeavesOutTheFacingSheetOfAThinGap) {
  // A ball of radius 10 in a shell from 12 to 15: the kernel (σ = 2.4 voxels) of a surfel of
  // the ball holds the shell's inner sheet, 2 voxels away. Restricted to the sheet, a row is
  // that of L_h on the ball alone (same surfels, same measures: trivial normals, μ = 1).
  Digital_surface both(gauss_digitize(Ball_and_shell{10, 12, 15}, 1.0)), alone(gauss_digitize(Ball_and_shell{10, 0, 0}, 1.0));
  estimate_normals(both, Normal_estimator::trivial);
  estimate_normals(alone, Normal_estimator::trivial);
  const double t = 3.0;
  const Eigen::MatrixXd x_both = centroid_coordinates(both), x_alone = centroid_coordinates(alone);
  const Eigen::MatrixXd lone = Heat_laplacian(alone, parameters::t(t)).apply(x_alone);
  const Eigen::MatrixXd full = Heat_laplacian(both, parameters::t(t)).apply(x_both);
  const Eigen::MatrixXd sheet = sheet_restricted_heat_laplacian_rows(both, t, all_rows(both), x_both);
  std::map<std::array<int, 3>, std::size_t> index_alone;
  const auto q_alone = alone.half_lattice(), q_both = both.half_lattice();
  for (std::size_t i = 0; i < q_alone.size(); ++i) index_alone[q_alone[i]] = i;
  std::size_t matched = 0;
  double worst_sheet = 0, least_full = std::numeric_limits<double>::infinity();
  for (std::size_t i = 0; i < q_both.size(); ++i) {
    const auto found = index_alone.find(q_both[i]);
    if (found == index_alone.end()) continue;  // a surfel of the shell
    ++matched;
    const Eigen::RowVectorXd truth = lone.row(Eigen::Index(found->second));
    worst_sheet = std::max(worst_sheet, (sheet.row(Eigen::Index(i)) - truth).norm() / truth.norm());
    least_full = std::min(least_full, (full.row(Eigen::Index(i)) - truth).norm() / truth.norm());
  }
  EXPECT_EQ(matched, alone.number_of_surfels());
  EXPECT_LE(worst_sheet, 1e-9);
  EXPECT_GT(least_full, 0.05);  // L_h itself adds the shell at every surfel of the ball
}

TEST(SheetHeatLaplacian, BadArgumentsAreRefused) {
  Digital_surface s(gauss_digitize(Ball_and_shell{4, 0, 0}, 1.0));
  estimate_normals(s, Normal_estimator::trivial);
  const Eigen::MatrixXd x = centroid_coordinates(s);
  EXPECT_THROW(sheet_restricted_heat_laplacian_rows(s, 0.0, {0}, x), Input_error);
  EXPECT_THROW(sheet_restricted_heat_laplacian_rows(s, 1.0, {s.number_of_surfels()}, x), Input_error);
  EXPECT_THROW(sheet_restricted_heat_laplacian_rows(s, 1.0, {0}, Eigen::MatrixXd(3, 3)), Input_error);
  EXPECT_THROW(sheet_restricted_heat_laplacian_rows(s, 1.0, {0}, x, parameters::tolerance(2.0)), Input_error);
  EXPECT_THROW(sheet_restricted_heat_laplacian_rows(s, 1.0, all_rows(s), x, parameters::callback([](double) { return false; })),
               Error);
  EXPECT_EQ(sheet_restricted_heat_laplacian_rows(s, 1.0, {}, x).rows(), 0);
}

}  // namespace
