// CGAL's point-set normal estimators on surfel centroids (kept in one translation unit:
// these headers are slow to compile).
#include <CGAL/Monge_via_jet_fitting.h>
#include <CGAL/jet_estimate_normals.h>
#include <CGAL/property_map.h>

#include <Eigen/Eigenvalues>
#include <algorithm>
#include <array>

#include <cmath>
#include <tuple>
#include <utility>
#include <vector>

#include "dlap/internal/cell_grid.h"
#include "dlap/support/parallel.h"
#include "dlap/estimation/normal_estimation.h"
#include "dlap/estimation/voronoi_covariance.h"

namespace dlap {
namespace {

// The face index travels with each point: CGAL's estimators may reorder the range.
using Point_with_normal = std::tuple<Point_3, Vector_3, std::size_t>;
using Point_map = CGAL::Nth_of_tuple_property_map<0, Point_with_normal>;
using Normal_map = CGAL::Nth_of_tuple_property_map<1, Point_with_normal>;

std::vector<Point_with_normal> centroids_of(const Digital_surface& surface) {
  if (surface.number_of_surfels() < 6) throw Input_error("too few surfels for a point-set normal estimator");
  const auto centroids = surface.centroid_map();
  std::vector<Point_with_normal> points;
  points.reserve(surface.number_of_surfels());
  for (Face_index f : surface.mesh().faces()) points.emplace_back(centroids[f], Vector_3(0, 0, 0), std::size_t(f));
  return points;
}

// Unit normals, flipped towards the sum of the trivial normals of the surfel and of its four
// edge neighbours (CGAL's estimators leave the sign free; the surfel's own trivial normal alone
// can be orthogonal to the true one, e.g. a side surfel at a pole of a sphere). A degenerate
// estimate falls back to the trivial normal.
void store_oriented(const Digital_surface& digital_surface, const std::vector<Point_with_normal>& points,
                    Surface_mesh::Property_map<Face_index, Vector_3> normals) {
  const auto trivial = digital_surface.trivial_normal_map();
  const Surface_mesh& surface = digital_surface.mesh();
  for (const Point_with_normal& p : points) {
    const Face_index f{Surface_mesh::size_type(std::get<2>(p))};
    Vector_3 n = std::get<1>(p);
    const double length = std::sqrt(n.squared_length());
    if (!(length > 0) || !std::isfinite(length)) {
      normals[f] = trivial[f];
      continue;
    }
    n = n / length;
    Vector_3 outward = trivial[f];
    for (auto h : CGAL::halfedges_around_face(surface.halfedge(f), surface))
      outward = outward + trivial[surface.face(surface.opposite(h))];
    normals[f] = n * outward < 0 ? -n : n;
  }
}

// Degree-2 jets at every point from its neighbours within R (at most `cap` of them, the
// nearest, when cap > 0; the 6 nearest of the 27 cells when fewer are within R). CGAL 5.5's
// jet_estimate_normals with a neighbor_radius fits the Monge form at the first point of its
// sphere search, in tree order, not at the query (its k-nearest search returns the query
// first): the normal of another point of the ball. Here the query always comes first.
void jet_normals_within_radius(std::vector<Point_with_normal>& points, double R, int cap) {
  if (!(R > 0) || !std::isfinite(R)) throw Input_error("jet fitting: the radius must be a positive finite number");
  auto cell_of = [R](const Point_3& p) {
    return internal::Cell_grid::Cell{long(std::floor(p.x() / R)), long(std::floor(p.y() / R)), long(std::floor(p.z() / R))};
  };
  const internal::Cell_grid grid(points.size(), [&](std::size_t i) { return cell_of(std::get<0>(points[i])); });
  constexpr std::size_t fewest = 6;  // the coefficients of a degree-2 jet
  internal::parallel_for_ranges(points.size(), 256, [&](std::size_t first, std::size_t last) {
    std::vector<std::pair<double, std::size_t>> within, others;
    std::vector<Point_3> fit;
    for (std::size_t i = first; i < last; ++i) {
      const Point_3& p = std::get<0>(points[i]);
      within.clear();
      others.clear();
      grid.for_each_around(cell_of(p), [&](std::size_t j) {
        if (j == i) return;
        const double d2 = CGAL::squared_distance(p, std::get<0>(points[j]));
        (d2 <= R * R ? within : others).emplace_back(d2, j);
      });
      std::size_t take = within.size();
      if (cap > 0 && take > std::size_t(cap)) {
        std::nth_element(within.begin(), within.begin() + cap, within.end());
        take = std::size_t(cap);
      }
      if (take + 1 < fewest) {
        const std::size_t more = std::min(fewest - 1 - take, others.size());
        std::partial_sort(others.begin(), others.begin() + long(more), others.end());
        within.resize(take);
        within.insert(within.end(), others.begin(), others.begin() + long(more));
        take = within.size();
      }
      fit.assign(1, p);
      for (std::size_t k = 0; k < take; ++k) fit.push_back(std::get<0>(points[within[k].second]));
      if (fit.size() < fewest) {
        std::get<1>(points[i]) = Vector_3(0, 0, 0);  // store_oriented falls back to the trivial normal
        continue;
      }
      CGAL::Monge_via_jet_fitting<Kernel> jet;
      std::get<1>(points[i]) = jet(fit.begin(), fit.end(), 2, 1).normal_direction();
    }
  });
}

}  // namespace

void estimate_jet_normals(const Digital_surface& surface, Digital_surface::Normal_map normals,
                          const Named_parameters& np) {
  std::vector<Point_with_normal> points = centroids_of(surface);
  // 48 neighbours on cubes; on anisotropic voxels, as many as cover the same area as 48 cubes'
  // faces of the largest voxel size (the rules' h): a count alone would shrink the
  // neighbourhood where the sampling is finer.
  int default_k = 48;
  if (!surface.grid().is_isotropic()) {
    const double h = surface.sampling_step();
    default_k = int(std::lround(48.0 * h * h * double(surface.number_of_surfels()) / surface.digital_area()));
  }
  const int k = np.neighbors_or(np.radius_value() ? 0 : default_k);
  if (k < 6 && !(np.radius_value() && k == 0)) throw Input_error("jet fitting needs at least 6 neighbours");
  if (np.radius_value()) {
    jet_normals_within_radius(points, *np.radius_value(), k);
  } else {
    const auto maps = CGAL::parameters::point_map(Point_map()).normal_map(Normal_map());
    CGAL::jet_estimate_normals<CGAL::Parallel_if_available_tag>(points, unsigned(k), maps);
  }
  store_oriented(surface, points, normals);
}

// CGAL 5.5's vcm_estimate_normals is not used: its neighbour-count convolution sums into
// covariance arrays it never zeroes (internal::vcm_convolve), and its Voronoi covariances
// (compute_vcm) go through a quickhull that corrupts the heap on the cospherical centroids of
// digital surfaces (voronoi_covariance.h). The covariances come from voronoi_covariances and
// are averaged over the centroids within the convolution radius here, with a uniform grid of
// cells of that size.
void estimate_vcm_normals(const Digital_surface& surface, Digital_surface::Normal_map normals,
                          const Named_parameters& np) {
  std::vector<Point_with_normal> points = centroids_of(surface);
  const double R = ii_radius(surface.sampling_step(), with_length_scale_of(surface, np));
  const double r = R / 2;  // convolution radius
  std::vector<Point_3> sites;
  sites.reserve(points.size());
  for (const auto& point : points) sites.push_back(std::get<0>(point));
  const std::vector<Covariance_3> covariances = voronoi_covariances(sites, R);

  auto cell_of = [r](const Point_3& p) {
    return internal::Cell_grid::Cell{long(std::floor(p.x() / r)), long(std::floor(p.y() / r)), long(std::floor(p.z() / r))};
  };
  const internal::Cell_grid grid(points.size(), [&](std::size_t i) { return cell_of(std::get<0>(points[i])); });
  internal::parallel_for_ranges(points.size(), 256, [&](std::size_t first, std::size_t last) {
    for (std::size_t i = first; i < last; ++i) {
      const Point_3& p = std::get<0>(points[i]);
      std::array<double, 6> sum{0, 0, 0, 0, 0, 0};
      grid.for_each_around(cell_of(p), [&](std::size_t j) {
        if (CGAL::squared_distance(p, std::get<0>(points[j])) <= r * r)
          for (int k = 0; k < 6; ++k) sum[k] += covariances[j][k];
      });
      Eigen::Matrix3d m;
      m << sum[0], sum[1], sum[2], sum[1], sum[3], sum[4], sum[2], sum[4], sum[5];
      const Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> solver(m);
      const Eigen::Vector3d n = solver.eigenvectors().col(2);  // Voronoi cells stretch along the normal
      std::get<1>(points[i]) = Vector_3(n[0], n[1], n[2]);
    }
  });
  store_oriented(surface, points, normals);
}

}  // namespace dlap
