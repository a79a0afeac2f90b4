/// \file
/// Implicit shapes M = { p : F(p) <= 0 } (METHOD §1, §4, §7): the inside test used by
/// the Gauss digitization, the closest-point projection xi, normals and mean curvature.
///
/// Conventions (METHOD): F < 0 inside, the normal n = grad F / |grad F| points outward,
/// H = (k1 + k2) / 2 = div(n) / 2 is positive on a sphere (unit sphere: H = 1).
/// Every const member function may be called concurrently from several threads.
/// See doc/implicit_shapes.md.
#ifndef DLAP_IMPLICIT_SHAPES_H
#define DLAP_IMPLICIT_SHAPES_H

#include <dlap/shapes/ambient_functions.h>
#include <dlap/volume/bounding_box.h>

#include <Eigen/Core>

#include <memory>
#include <optional>
#include <string>
#include <vector>

namespace dlap {

/// The default voxel size of the built-in shapes and formulas (dlap's tool and Python module):
/// 0.1, for shapes of unit size.
inline constexpr double default_shape_step = 0.1;

/// A shape M = { p : F(p) <= 0 } given by a smooth function F.
class Implicit_shape {
 public:
  virtual ~Implicit_shape() = default;
  /// Short name: "sphere", "torus", ..., or the formula.
  virtual std::string name() const = 0;
  /// F(p).
  virtual double value(const Eigen::Vector3d& p) const = 0;
  /// Gradient of F at p.
  virtual Eigen::Vector3d gradient(const Eigen::Vector3d& p) const = 0;
  /// Hessian matrix of F at p.
  virtual Eigen::Matrix3d hessian(const Eigen::Vector3d& p) const = 0;
  /// A box that contains M.
  virtual Bounding_box bounding_box() const = 0;

  /// Magnitude of the rounding error of value(p): for the built-in shapes, the sum of
  /// the absolute values of the terms of F, each coordinate taken as |p_i| + |c_i| (so
  /// that the rounding of p = h z and of p - c is covered). Default (and Formula_shape):
  /// |F(p)| + |grad F(p)| (|p| + 1), with a rough gradient.
  virtual double rounding_scale(const Eigen::Vector3d& p) const;

  /// §1 inside test, robust to rounding: `F(p) <= tolerance_factor * eps * rounding_scale(p)`
  /// (eps = 2^-52). A lattice point exactly on the surface (in exact arithmetic) is inside;
  /// a point outside by more than about 1e-14 of the shape's size is outside.
  /// NaN values are outside.
  virtual bool contains(const Eigen::Vector3d& p) const;
  /// The factor of contains(): 8 ulps of the terms.
  static constexpr double tolerance_factor = 8.0;

  /// §4 closest point xi(x) of the surface F = 0 (to about 1e-12 for the built-ins).
  /// Generic algorithm (project_generic): (1) damped Newton along grad F from x to a
  /// surface point q0; (2) from q0, a few tangent foot-point iterations (move on the
  /// surface towards the tangent projection of x while |x - q| decreases), then Newton on
  /// q - x + lambda grad F(q) = 0, F(q) = 0, accepted if it converges on the surface, no
  /// farther from x, at a local minimum of the distance (I + lambda Hess F positive
  /// semi-definite on the tangent plane); otherwise tangent iterations to full precision;
  /// (3) if that fails (F not monotone on the way, a saddle reached), the same refinement
  /// from the 8 nearest sign changes of F along 28 rays from x, keeping the nearest local
  /// minimum. The result is a local minimum of the distance: the closest point wherever x
  /// is within the reach of the surface (e.g. at surfel centroids).
  /// Sphere and torus override it with their closed forms.
  virtual Eigen::Vector3d project(const Eigen::Vector3d& x) const;
  /// The generic projection, callable whatever the override.
  Eigen::Vector3d project_generic(const Eigen::Vector3d& x) const;

  /// grad F / |grad F| (outward).
  Eigen::Vector3d normal(const Eigen::Vector3d& p) const;
  /// H of §4: 2H = (|grad F|^2 tr Hess F - grad F^T Hess F grad F) / |grad F|^3.
  double mean_curvature(const Eigen::Vector3d& p) const;
  /// Gaussian curvature K = k1 k2 of the level set through p:
  /// K = (grad F^T adj(Hess F) grad F) / |grad F|^4.
  double gaussian_curvature(const Eigen::Vector3d& p) const;
  /// Principal curvatures k1 <= k2: H -+ sqrt(max(H^2 - K, 0)).
  std::pair<double, double> principal_curvatures(const Eigen::Vector3d& p) const;
};

/// F = |p - c|^2 - r^2.
class Sphere_shape : public Implicit_shape {
 public:
  /// \throws Input_error if radius <= 0 or a parameter is not finite.
  Sphere_shape(Eigen::Vector3d center = Eigen::Vector3d::Zero(), double radius = 1.0);
  std::string name() const override { return "sphere"; }
  double value(const Eigen::Vector3d& p) const override;
  Eigen::Vector3d gradient(const Eigen::Vector3d& p) const override;
  Eigen::Matrix3d hessian(const Eigen::Vector3d& p) const override;
  Bounding_box bounding_box() const override;
  double rounding_scale(const Eigen::Vector3d& p) const override;
  /// c + r (x - c) / |x - c|; at x = c, returns c + r e_z.
  Eigen::Vector3d project(const Eigen::Vector3d& x) const override;
  /// Centre c.
  const Eigen::Vector3d& center() const { return c_; }
  /// Radius r.
  double radius() const { return r_; }

 private:
  Eigen::Vector3d c_;
  double r_;
};

/// Axis aligned: F = sum_i ((p_i - c_i) / a_i)^2 - 1.
class Ellipsoid_shape : public Implicit_shape {
 public:
  /// \throws Input_error if a semi-axis is <= 0 or a parameter is not finite.
  Ellipsoid_shape(Eigen::Vector3d center, Eigen::Vector3d semi_axes);
  std::string name() const override { return "ellipsoid"; }
  double value(const Eigen::Vector3d& p) const override;
  Eigen::Vector3d gradient(const Eigen::Vector3d& p) const override;
  Eigen::Matrix3d hessian(const Eigen::Vector3d& p) const override;
  Bounding_box bounding_box() const override;
  double rounding_scale(const Eigen::Vector3d& p) const override;
  /// Centre c.
  const Eigen::Vector3d& center() const { return c_; }
  /// Semi-axes a.
  const Eigen::Vector3d& semi_axes() const { return a_; }

 private:
  Eigen::Vector3d c_, a_;
};

/// Torus of axis z: F = (|d|^2 + R^2 - r^2)^2 - 4 R^2 (d_x^2 + d_y^2), d = p - c.
/// Parametrisation: d = ((R + r cos t) cos f, (R + r cos t) sin f, r sin t).
class Torus_shape : public Implicit_shape {
 public:
  /// \throws Input_error unless 0 < minor_radius < major_radius (a horn or spindle
  ///         torus is not a smooth surface), or if a parameter is not finite.
  Torus_shape(Eigen::Vector3d center, double major_radius, double minor_radius);
  std::string name() const override { return "torus"; }
  double value(const Eigen::Vector3d& p) const override;
  Eigen::Vector3d gradient(const Eigen::Vector3d& p) const override;
  Eigen::Matrix3d hessian(const Eigen::Vector3d& p) const override;
  Bounding_box bounding_box() const override;
  double rounding_scale(const Eigen::Vector3d& p) const override;
  /// Closed form: q = the closest point of the core circle, xi = q + r (x - q) / |x - q|.
  /// On the axis the azimuth 0 is chosen; on the core circle the outer point.
  Eigen::Vector3d project(const Eigen::Vector3d& x) const override;
  /// Centre c.
  const Eigen::Vector3d& center() const { return c_; }
  /// Major radius R.
  double major_radius() const { return R_; }
  /// Minor radius r.
  double minor_radius() const { return r_; }

 private:
  Eigen::Vector3d c_;
  double R_, r_;
};

/// Goursat surface (METHOD §7): F = a (x^4 + y^4 + z^4) + b (x^2 + y^2 + z^2) + c,
/// default a = 0.03, b = -2, c = -8.
class Goursat_shape : public Implicit_shape {
 public:
  /// \throws Input_error unless a > 0 (bounded), min F = c + 3 min(0, -b^2 / (4a)) < 0
  ///         (M has interior points) and all are finite.
  explicit Goursat_shape(double a = 0.03, double b = -2.0, double c = -8.0);
  std::string name() const override { return "goursat"; }
  double value(const Eigen::Vector3d& p) const override;
  Eigen::Vector3d gradient(const Eigen::Vector3d& p) const override;
  Eigen::Matrix3d hessian(const Eigen::Vector3d& p) const override;
  /// Tight: |x_i| <= sqrt(t), t the largest root of a t^2 + b t + c - 2 m, m = min over s
  /// of (a s^2 + b s) (the other two coordinates at their most negative contribution).
  Bounding_box bounding_box() const override;
  double rounding_scale(const Eigen::Vector3d& p) const override;
  /// Coefficient a.
  double a() const { return a_; }
  /// Coefficient b.
  double b() const { return b_; }
  /// Coefficient c.
  double c() const { return c_; }

 private:
  double a_, b_, c_;
};

/// F given by a muParser formula in x, y, z (see Formula_function for the syntax and
/// the numerical derivatives).
///
/// Bounding box, if not given: boxes [-s, s]^3, s = 1, 2, 4, ... 2^20, are sampled (a
/// 65^3 grid and a 65^2 grid on each face) until F > 0 at every boundary sample and
/// F <= 0 at some grid sample; the box is then shrunk twice to the samples with F <= 0
/// plus one grid step, and grown by grid steps until F > 0 on its sampled boundary.
/// Parts of M thinner than the grid step (box side / 64) may be missed.
/// A given box is checked the same way (finite F at the samples, some sample inside).
class Formula_shape : public Implicit_shape {
 public:
  /// \throws Input_error if the formula does not parse, if F is NaN or infinite at a
  ///         sample, if no sample has F <= 0 (empty shape), if no box is found (M
  ///         unbounded or larger than 2^20), or if the given box is invalid.
  explicit Formula_shape(std::string expression, std::optional<Bounding_box> box = {});
  std::string name() const override;
  /// The formula as given.
  const std::string& expression() const { return f_.expression(); }
  double value(const Eigen::Vector3d& p) const override;
  Eigen::Vector3d gradient(const Eigen::Vector3d& p) const override;
  Eigen::Matrix3d hessian(const Eigen::Vector3d& p) const override;
  Bounding_box bounding_box() const override { return box_; }
  double rounding_scale(const Eigen::Vector3d& p) const override;
  /// F as an ambient function.
  const Formula_function& function() const { return f_; }

 private:
  Formula_function f_;
  Bounding_box box_;
};

/// Builds a built-in shape: "sphere" [] (unit), [r] or [cx cy cz r]; "ellipsoid"
/// [a b c] or [cx cy cz a b c]; "torus" [R r] or [cx cy cz R r]; "goursat" [] or [a b c].
/// \throws Input_error for an unknown name or a wrong parameter count (the message lists
///         the accepted forms), or invalid values (see the constructors).
std::unique_ptr<Implicit_shape> make_shape(const std::string& name, const std::vector<double>& params);

}  // namespace dlap

#endif
