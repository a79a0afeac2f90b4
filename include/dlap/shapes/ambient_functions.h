/// \file
/// Ambient smooth functions u: R^3 -> R, the test functions of METHOD §4 and §8
/// (u in {z, x^2, e^x}) and user formulas.
///
/// Conventions: `gradient` is the column vector of first partials, `hessian` the
/// symmetric matrix of second partials, both in world coordinates. Every const member
/// function may be called concurrently from several threads.
///
/// Formulas are parsed with muParser (a private dependency of the library: no muParser
/// header is included here). Their derivatives are numerical: central differences with
/// two Richardson extrapolation steps (steps s, s/2, s/4); see doc/implicit_shapes.md
/// for the scheme and its measured accuracy.
#ifndef DLAP_AMBIENT_FUNCTIONS_H
#define DLAP_AMBIENT_FUNCTIONS_H

#include <Eigen/Core>

#include <memory>
#include <string>

namespace dlap {

/// An ambient smooth function u: R^3 -> R.
class Ambient_function {
 public:
  virtual ~Ambient_function() = default;
  /// Short name: "x", "z2", "ex", or the formula.
  virtual std::string name() const = 0;
  /// u(p).
  virtual double value(const Eigen::Vector3d& p) const = 0;
  /// Gradient of u at p.
  virtual Eigen::Vector3d gradient(const Eigen::Vector3d& p) const = 0;
  /// Hessian matrix of u at p.
  virtual Eigen::Matrix3d hessian(const Eigen::Vector3d& p) const = 0;
  /// Laplacian `tr(hessian(p))` (METHOD's sign: Delta = div grad).
  double laplacian(const Eigen::Vector3d& p) const { return hessian(p).trace(); }
};

/// u(p) = p[axis]. Names "x", "y", "z".
class Coordinate_function : public Ambient_function {
 public:
  /// \throws Input_error unless 0 <= axis <= 2.
  explicit Coordinate_function(int axis);
  std::string name() const override;
  double value(const Eigen::Vector3d& p) const override;
  Eigen::Vector3d gradient(const Eigen::Vector3d& p) const override;
  Eigen::Matrix3d hessian(const Eigen::Vector3d& p) const override;
  /// The coordinate index (0, 1, 2 for x, y, z).
  int axis() const { return axis_; }

 private:
  int axis_;
};

/// u(p) = p[axis]^2. Names "x2", "y2", "z2".
class Square_function : public Ambient_function {
 public:
  /// \throws Input_error unless 0 <= axis <= 2.
  explicit Square_function(int axis);
  std::string name() const override;
  double value(const Eigen::Vector3d& p) const override;
  Eigen::Vector3d gradient(const Eigen::Vector3d& p) const override;
  Eigen::Matrix3d hessian(const Eigen::Vector3d& p) const override;
  /// The coordinate index (0, 1, 2 for x, y, z).
  int axis() const { return axis_; }

 private:
  int axis_;
};

/// u(p) = exp(p[axis]). Names "ex", "ey", "ez".
class Exp_function : public Ambient_function {
 public:
  /// \throws Input_error unless 0 <= axis <= 2.
  explicit Exp_function(int axis);
  std::string name() const override;
  double value(const Eigen::Vector3d& p) const override;
  Eigen::Vector3d gradient(const Eigen::Vector3d& p) const override;
  Eigen::Matrix3d hessian(const Eigen::Vector3d& p) const override;
  /// The coordinate index (0, 1, 2 for x, y, z).
  int axis() const { return axis_; }

 private:
  int axis_;
};

/// A muParser expression in the variables x, y, z (constants `_pi`, `_e` and `pi`;
/// muParser's functions sin, cos, exp, sqrt, abs, ...; `^` is the power).
///
/// value(): the parser's result (NaN or inf where the expression is undefined; no
/// exception is thrown while evaluating). gradient() and hessian(): numerical, central
/// differences on steps s, s/2, s/4 with s = 2^-6 max(length_scale, |p_i| / 16) (rounded down to a power of 2),
/// extrapolated twice (Richardson; error O(s^6)). Exact (up to rounding) for polynomials
/// of degree <= 5 (gradient) and <= 7 (Hessian); measured errors in doc/implicit_shapes.md.
///
/// Thread safety: muParser's evaluation is not reentrant, so each thread evaluates
/// with its own parser (a thread-local cache keyed by the formula's identity, built
/// on first use in that thread).
class Formula_function : public Ambient_function {
 public:
  /// \param expression  the formula, e.g. "exp(x)*sin(y) + z^2".
  /// \param length_scale the feature size used to choose the difference step (> 0).
  /// \throws Input_error if the expression does not parse (unknown variable or function,
  ///         syntax error) or if length_scale is not a positive finite number.
  explicit Formula_function(std::string expression, double length_scale = 1.0);
  ~Formula_function() override;
  /// Copies share the parsed formula (immutable).
  Formula_function(const Formula_function&);
  /// Copies share the parsed formula (immutable).
  Formula_function& operator=(const Formula_function&);

  /// The expression as given.
  std::string name() const override;
  /// The expression as given.
  const std::string& expression() const;
  /// The feature size given to the constructor.
  double length_scale() const;
  double value(const Eigen::Vector3d& p) const override;
  Eigen::Vector3d gradient(const Eigen::Vector3d& p) const override;
  Eigen::Matrix3d hessian(const Eigen::Vector3d& p) const override;
  /// Value, gradient and Hessian together (cheaper than the three calls: 55 evaluations).
  void value_gradient_hessian(const Eigen::Vector3d& p, double& value, Eigen::Vector3d& gradient,
                              Eigen::Matrix3d& hessian) const;
  /// A cheap first-order gradient (forward differences, 3 extra evaluations, relative
  /// accuracy about 1e-7): enough for rounding tolerances and step sizes.
  Eigen::Vector3d rough_gradient(const Eigen::Vector3d& p) const;

  struct Impl;

 private:
  std::shared_ptr<const Impl> impl_;
};

/// Builds a function from its name: "x", "y", "z" (coordinates), "x2", "y2", "z2"
/// (squares), "ex", "ey", "ez" (exponentials); anything else is parsed as a formula.
/// \throws Input_error for an empty spec or a formula that does not parse.
std::unique_ptr<Ambient_function> make_ambient_function(const std::string& spec);

}  // namespace dlap

#endif
