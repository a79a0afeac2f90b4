// Implementation detail of corrected_curvature.h: the sums of two face measures over the balls
// B_r(ṡ) of a digital surface, each face weighted by w_f ≈ Area(f ∩ B) / Area(f) (corrected_
// curvature.h's file comment), over the faces connected to s across edges inside the ball.
//
// The faces are copied packed and in spatial order (surface_walk.h): a ball reads few cache lines
// and consecutive balls share them. On wide balls (a mean radius of at least
// ball_patches_from_steps grid steps) the faces are grouped into patches ball_patch_steps steps
// wide, and a ball takes each patch that lies wholly inside it as one precomputed sum. The faces
// summed are the same; only the order of the additions, hence the last bits, depends on it.
#ifndef DLAP_INTERNAL_BALL_SUMS_H
#define DLAP_INTERNAL_BALL_SUMS_H

#include <CGAL/Surface_mesh.h>

#include <Eigen/Core>
#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <vector>

#include "dlap/internal/surface_walk.h"
#include "dlap/surface/digital_surface.h"

namespace dlap::internal {

/// Balls of a mean radius below this many grid steps walk face by face (patches would rarely be
/// whole inside them: no gain measured at 9 and 13 steps, 1.5x at 21, 1.9x at 34).
constexpr double ball_patches_from_steps = 16.0;
/// The side of the patches' cubes, in grid steps (the fastest of 2, 3, 4, 6, 8 at 21 and 34 steps).
constexpr double ball_patch_steps = 4.0;

class Ball_sums {
 public:
  struct Sums {
    double m0 = 0.0, m1 = 0.0;
    std::size_t faces = 0;  ///< faces with w_f > 0
  };

  /// `m0`, `m1`: the measures of face i; `mean_radius`: the balls' mean radius (it decides the patches).
  Ball_sums(const Digital_surface& surface, const std::vector<double>& m0, const std::vector<double>& m1, double mean_radius) {
    const Surface_mesh& mesh = surface.mesh();
    const std::size_t n = mesh.number_of_faces();
    const double h = surface.sampling_step();
    points_.reserve(mesh.number_of_vertices());
    for (Vertex_index v : mesh.vertices()) points_.push_back(to_eigen(mesh.point(v)));
    {
      const auto centroids = surface.centroid_map();
      std::vector<Eigen::Vector3d> centres(n);
      for (std::size_t i = 0; i < n; ++i) centres[i] = to_eigen(centroids[Face_index(Surface_mesh::size_type(i))]);
      order_ = spatial_order(centres, h);
      faces_.resize(n);
      for (std::size_t k = 0; k < n; ++k) faces_[k].centre = centres[order_[k]];
    }
    next_ = renumbered(quad_neighbours(mesh), order_);
    corners_.resize(n);
    for (std::size_t k = 0; k < n; ++k) {
      const Face_index f(static_cast<Surface_mesh::size_type>(order_[k]));
      Face& face = faces_[k];
      face.m0 = m0[order_[k]];
      face.m1 = m1[order_[k]];
      std::size_t c = 0;
      for (auto hh : CGAL::halfedges_around_face(mesh.halfedge(f), mesh)) {
        corners_[k][c] = std::uint32_t(mesh.target(hh));
        face.radius = std::max(face.radius, (points_[corners_[k][c++]] - face.centre).norm());
      }
    }
    if (mean_radius >= ball_patches_from_steps * h) make_patches(ball_patch_steps * h);
  }

  /// Position k of the spatial order holds face order()[k]: balls visited in this order share
  /// their faces' cache lines.
  const std::vector<std::uint32_t>& order() const { return order_; }

  /// The sums over B_r of the face at position k (its centre ṡ), with a walk of this thread.
  Sums at(std::size_t k, double r, Surface_walk& walk) const {
    Sums sums;
    const Eigen::Vector3d p = faces_[k].centre;
    auto enter = [&](std::uint32_t f) {
      const double w = weight(p, f, r);
      if (w <= 0.0) return false;
      sums.m0 += w * faces_[f].m0;
      sums.m1 += w * faces_[f].m1;
      return true;
    };
    if (patches_.patch_of.empty()) {
      sums.faces = walk.walk(next_, std::uint32_t(k), enter);
      return sums;
    }
    // A patch is whole inside when its farthest point is, with the margin of weight().
    auto whole = [&](std::uint32_t q) {
      const double inner = r - patch_sums_[q].radius;
      return inner > 0.25 * r && (patch_sums_[q].centre - p).squaredNorm() < inner * inner * (1.0 - 1e-9);
    };
    auto take = [&](std::uint32_t q) { sums.m0 += patch_sums_[q].m0, sums.m1 += patch_sums_[q].m1; };
    sums.faces = walk.walk(next_, patches_, std::uint32_t(k), whole, take, enter);
    return sums;
  }

 private:
  struct Face {
    Eigen::Vector3d centre;
    double radius = 0.0;  // of the farthest vertex from the centre
    double m0 = 0.0, m1 = 0.0;
  };

  // Area(f ∩ B) / Area(f), a ramp between the nearest and farthest of f's centre and vertices.
  // Far from the sphere |x − p| = R the squared distance decides alone, with a margin that no
  // rounding of the exact tests reaches: the same weights without a square root for most faces.
  double weight(const Eigen::Vector3d& p, std::size_t f, double R) const {
    const Face& face = faces_[f];
    const double d2 = (face.centre - p).squaredNorm();
    const double inner = R - face.radius, outer = R + face.radius;
    if (inner > 0.25 * R && d2 < inner * inner * (1.0 - 1e-9)) return 1.0;
    if (d2 > outer * outer * (1.0 + 1e-9)) return 0.0;
    const double d_centre = std::sqrt(d2);
    if (d_centre + face.radius <= R) return 1.0;
    if (d_centre - face.radius >= R) return 0.0;
    double d_min = d_centre, d_max = d_min;
    for (const std::uint32_t v : corners_[f]) {
      const double d = (points_[v] - p).norm();
      d_min = std::min(d_min, d);
      d_max = std::max(d_max, d);
    }
    if (d_max <= R) return 1.0;
    if (d_min >= R) return 0.0;
    return (R - d_min) / (d_max - d_min);
  }

  void make_patches(double block) {
    patches_ = surface_patches(next_, [&](std::size_t k) { return faces_[k].centre; }, block);
    patch_sums_.assign(patches_.size(), Patch_sum{});
    for (std::size_t q = 0; q < patches_.size(); ++q) {
      Patch_sum& sum = patch_sums_[q];
      const std::uint32_t begin = patches_.first_face[q], end = patches_.first_face[q + 1];
      for (std::uint32_t k = begin; k < end; ++k) sum.centre += faces_[patches_.faces[k]].centre;
      sum.centre /= double(end - begin);
      for (std::uint32_t k = begin; k < end; ++k) {
        const Face& face = faces_[patches_.faces[k]];
        sum.radius = std::max(sum.radius, (face.centre - sum.centre).norm() + face.radius);
        sum.m0 += face.m0;
        sum.m1 += face.m1;
      }
    }
  }

  struct Patch_sum {
    Eigen::Vector3d centre = Eigen::Vector3d::Zero();
    double radius = 0.0;  // of the farthest point of its faces from the centre
    double m0 = 0.0, m1 = 0.0;
  };

  std::vector<Eigen::Vector3d> points_;
  std::vector<std::uint32_t> order_;
  std::vector<Face> faces_;
  Quad_neighbours next_;
  std::vector<std::array<std::uint32_t, 4>> corners_;
  Surface_patches patches_;
  std::vector<Patch_sum> patch_sums_;
};

}  // namespace dlap::internal

#endif
