// Built-in implicit shapes and ambient functions, the generic projection (§4) and the
// factories. Formula_shape and Formula_function (muParser) live in formula.cpp.
#include <dlap/shapes/ambient_functions.h>
#include <dlap/support/errors.h>
#include <dlap/shapes/implicit_shapes.h>

#include <Eigen/Geometry>
#include <Eigen/LU>

#include <algorithm>
#include <cmath>
#include <limits>
#include <sstream>
#include <vector>

namespace dlap {

namespace {

constexpr double eps = std::numeric_limits<double>::epsilon();

void require_finite(double v, const char* what, const char* shape) {
  if (!std::isfinite(v)) throw Input_error(std::string(shape) + ": " + what + " must be a finite number");
}

void require_finite(const Eigen::Vector3d& v, const char* what, const char* shape) {
  if (!v.allFinite()) throw Input_error(std::string(shape) + ": " + what + " must be finite");
}

// |p_i| + |c_i|: bounds the magnitude of the terms p_i, c_i and p_i - c_i.
Eigen::Vector3d term_magnitude(const Eigen::Vector3d& p, const Eigen::Vector3d& c) {
  return p.cwiseAbs() + c.cwiseAbs();
}

// Damped Newton along grad F from q to a point of F = 0 (|F| decreases at every step;
// steps are at most L/4). Returns the last point reached.
Eigen::Vector3d surface_point(const Implicit_shape& s, Eigen::Vector3d q, double L) {
  double f = s.value(q);
  for (int it = 0; it < 200 && f != 0.0 && std::isfinite(f); ++it) {
    const Eigen::Vector3d g = s.gradient(q);
    const double g2 = g.squaredNorm();
    Eigen::Vector3d step;
    if (g2 > 0.0 && std::isfinite(g2))
      step = (-f / g2) * g;
    else  // a critical point of F: leave it in a fixed direction
      step = 1e-3 * L * Eigen::Vector3d(0.8, 0.48, 0.36);
    const double n = step.norm();
    if (n > 0.25 * L) step *= 0.25 * L / n;
    Eigen::Vector3d qn = q + step;
    double fn = s.value(qn);
    int k = 0;
    while (!(std::abs(fn) < std::abs(f)) && k < 40) {
      step *= 0.5;
      qn = q + step;
      fn = s.value(qn);
      ++k;
    }
    if (!(std::abs(fn) < std::abs(f))) break;  // at the rounding floor
    q = qn;
    f = fn;
    if (step.norm() <= 4 * eps * (q.norm() + L)) break;
  }
  return q;
}

// Tangent foot-point iterations: move q on the surface towards the tangent projection of
// x while |x - q| decreases. Stops when the tangent component of x - q is below tol.
Eigen::Vector3d tangent_iterations(const Implicit_shape& s, const Eigen::Vector3d& x, Eigen::Vector3d q, double L,
                                   double tol, int max_it) {
  double d = (x - q).norm();
  for (int it = 0; it < max_it; ++it) {
    const Eigen::Vector3d g = s.gradient(q);
    const double gn = g.norm();
    if (!(gn > 0.0) || !std::isfinite(gn)) break;
    const Eigen::Vector3d n = g / gn;
    const Eigen::Vector3d v = x - q;
    Eigen::Vector3d t = v - v.dot(n) * n;
    if (t.norm() <= tol) break;
    bool accepted = false;
    for (int k = 0; k < 30; ++k) {
      const Eigen::Vector3d qn = surface_point(s, q + t, L);
      const double dn = (x - qn).norm();
      if (dn < d) {
        q = qn;
        d = dn;
        accepted = true;
        break;
      }
      t *= 0.5;
    }
    if (!accepted) break;
  }
  return q;
}

// Newton on G(q, lambda) = (q - x + lambda grad F(q), F(q)) = 0. Returns false if it
// diverges or does not converge.
bool lagrange_newton(const Implicit_shape& s, const Eigen::Vector3d& x, Eigen::Vector3d& q, double L) {
  Eigen::Vector3d g = s.gradient(q);
  double g2 = g.squaredNorm();
  if (!(g2 > 0.0)) return false;
  double lambda = (x - q).dot(g) / g2;
  double step = 0.0;
  for (int it = 0; it < 40; ++it) {
    g = s.gradient(q);
    const Eigen::Matrix3d hs = s.hessian(q);
    Eigen::Matrix4d J;
    J.topLeftCorner<3, 3>() = Eigen::Matrix3d::Identity() + lambda * hs;
    J.topRightCorner<3, 1>() = g;
    J.bottomLeftCorner<1, 3>() = g.transpose();
    J(3, 3) = 0.0;
    Eigen::Vector4d r;
    r.head<3>() = q - x + lambda * g;
    r(3) = s.value(q);
    const Eigen::Vector4d delta = J.fullPivLu().solve(-r);
    if (!delta.allFinite()) return false;
    step = delta.head<3>().norm();
    if (step > 0.5 * L) return false;
    q += delta.head<3>();
    lambda += delta(3);
    if (step <= 2 * eps * (q.norm() + L)) return true;
  }
  // linear convergence (numerical Hessian of a formula) may stop above the threshold
  return step <= 1e-10 * L;
}

// Second-order condition of a local minimum of |x - q|^2 / 2 on F = 0: the Hessian of the
// Lagrangian, I + lambda Hess F(q), is positive semi-definite on the tangent plane.
bool is_local_minimum(const Implicit_shape& s, const Eigen::Vector3d& x, const Eigen::Vector3d& q) {
  const Eigen::Vector3d g = s.gradient(q);
  const double g2 = g.squaredNorm();
  if (!(g2 > 0.0)) return false;
  const double lambda = (x - q).dot(g) / g2;
  const Eigen::Vector3d n = g / std::sqrt(g2);
  const Eigen::Vector3d a = (std::abs(n.x()) < 0.6 ? Eigen::Vector3d::UnitX() : Eigen::Vector3d::UnitY());
  const Eigen::Vector3d t1 = (a - a.dot(n) * n).normalized(), t2 = n.cross(t1);
  const Eigen::Matrix3d M = Eigen::Matrix3d::Identity() + lambda * s.hessian(q);
  const double m11 = t1.dot(M * t1), m22 = t2.dot(M * t2), m12 = t1.dot(M * t2);
  const double mean = 0.5 * (m11 + m22), dev = std::hypot(0.5 * (m11 - m22), m12);
  return mean - dev >= -1e-9;
}

struct Refined {
  Eigen::Vector3d q;
  bool ok = false;  // on the surface and a local minimum of the distance
};

// From a start near the surface to a foot point: a few tangent iterations, then Newton;
// if Newton fails, tangent iterations to full precision.
Refined refine(const Implicit_shape& s, const Eigen::Vector3d& x, const Eigen::Vector3d& q0, double L) {
  auto on_surface = [&](const Eigen::Vector3d& q) {
    return q.allFinite() && std::abs(s.value(q)) <= 256 * eps * s.rounding_scale(q);
  };
  Eigen::Vector3d q = tangent_iterations(s, x, surface_point(s, q0, L), L, 1e-6 * L, 20);
  Eigen::Vector3d qn = q;
  if (lagrange_newton(s, x, qn, L) && on_surface(qn) && (x - qn).norm() <= (x - q).norm() + 1e-9 * L &&
      is_local_minimum(s, x, qn))
    return {qn, true};
  q = tangent_iterations(s, x, q, L, 1e-15 * L, 500);
  qn = q;
  if (lagrange_newton(s, x, qn, L) && on_surface(qn) && (x - qn).norm() <= (x - q).norm() + 1e-9 * L &&
      is_local_minimum(s, x, qn))
    return {qn, true};
  return {q, on_surface(q) && is_local_minimum(s, x, q)};
}

// Surface points along rays from x (26 lattice directions and +-grad F(x)): march with
// step L/64 to the first sign change of F, then bisect.
std::vector<Eigen::Vector3d> ray_probes(const Implicit_shape& s, const Eigen::Vector3d& x, const Bounding_box& box,
                                        double L) {
  std::vector<Eigen::Vector3d> dirs;
  for (int i = -1; i <= 1; ++i)
    for (int j = -1; j <= 1; ++j)
      for (int k = -1; k <= 1; ++k)
        if (i != 0 || j != 0 || k != 0) dirs.push_back(Eigen::Vector3d(i, j, k).normalized());
  const Eigen::Vector3d g = s.gradient(x);
  if (g.allFinite() && g.norm() > 0.0) {
    dirs.push_back(g.normalized());
    dirs.push_back(-g.normalized());
  }
  const double reach = (x - 0.5 * (box.min + box.max)).norm() + L;
  const int n_steps = 512;
  const double delta = std::max(L / 64, reach / n_steps);
  const bool inside0 = s.value(x) <= 0.0;
  std::vector<Eigen::Vector3d> hits;
  for (const Eigen::Vector3d& d : dirs) {
    double a = 0.0;
    for (int k = 1; k <= n_steps && k * delta <= reach + delta; ++k) {
      const double b = k * delta;
      if ((s.value(x + b * d) <= 0.0) != inside0) {
        double lo = a, hi = b;  // sign of x + lo d is that of x
        for (int it = 0; it < 200; ++it) {
          const double mid = 0.5 * (lo + hi);
          if (mid == lo || mid == hi) break;
          ((s.value(x + mid * d) <= 0.0) == inside0 ? lo : hi) = mid;
        }
        hits.push_back(x + hi * d);
        break;
      }
      a = b;
    }
  }
  return hits;
}

}  // namespace

// ------------------------------------------------------------------------ Implicit_shape

double Implicit_shape::rounding_scale(const Eigen::Vector3d& p) const {
  return std::abs(value(p)) + gradient(p).norm() * (p.norm() + 1.0);
}

bool Implicit_shape::contains(const Eigen::Vector3d& p) const {
  const double f = value(p);
  if (f <= 0.0) return true;
  if (!(f < std::numeric_limits<double>::infinity())) return false;  // +inf or NaN
  return f <= tolerance_factor * eps * rounding_scale(p);
}

Eigen::Vector3d Implicit_shape::project(const Eigen::Vector3d& x) const { return project_generic(x); }

Eigen::Vector3d Implicit_shape::project_generic(const Eigen::Vector3d& x) const {
  const Bounding_box box = bounding_box();
  double L = box.extent().norm();
  if (!(L > 0.0) || !std::isfinite(L)) L = 1.0;
  // (1) the surface point reached by Newton along grad F, refined to a foot point
  const Eigen::Vector3d q0 = surface_point(*this, x, L);
  Refined best = refine(*this, x, q0, L);
  if (best.ok) return best.q;
  // (2) fallback (F not monotone on the way, or a saddle of the distance was reached):
  //     refine from the nearest ray hits, keep the nearest local minimum
  std::vector<Eigen::Vector3d> hits = ray_probes(*this, x, box, L);
  std::sort(hits.begin(), hits.end(),
            [&](const Eigen::Vector3d& a, const Eigen::Vector3d& b) { return (x - a).norm() < (x - b).norm(); });
  const std::size_t n_tries = std::min<std::size_t>(hits.size(), 8);
  for (std::size_t i = 0; i < n_tries; ++i) {
    const Refined r = refine(*this, x, hits[i], L);
    if (r.ok && (!best.ok || (x - r.q).norm() < (x - best.q).norm())) best = r;
  }
  if (!best.ok && !hits.empty()) return hits.front();
  return best.q;
}

Eigen::Vector3d Implicit_shape::normal(const Eigen::Vector3d& p) const { return gradient(p).normalized(); }

double Implicit_shape::mean_curvature(const Eigen::Vector3d& p) const {
  const Eigen::Vector3d g = gradient(p);
  const Eigen::Matrix3d hs = hessian(p);
  const double gn = g.norm();
  return (g.squaredNorm() * hs.trace() - g.dot(hs * g)) / (2.0 * gn * gn * gn);
}

double Implicit_shape::gaussian_curvature(const Eigen::Vector3d& p) const {
  const Eigen::Vector3d g = gradient(p);
  const Eigen::Matrix3d hs = hessian(p);
  Eigen::Matrix3d adj;  // adjugate (transpose of the cofactor matrix; hs is symmetric)
  adj(0, 0) = hs(1, 1) * hs(2, 2) - hs(1, 2) * hs(2, 1);
  adj(0, 1) = hs(0, 2) * hs(2, 1) - hs(0, 1) * hs(2, 2);
  adj(0, 2) = hs(0, 1) * hs(1, 2) - hs(0, 2) * hs(1, 1);
  adj(1, 0) = hs(1, 2) * hs(2, 0) - hs(1, 0) * hs(2, 2);
  adj(1, 1) = hs(0, 0) * hs(2, 2) - hs(0, 2) * hs(2, 0);
  adj(1, 2) = hs(0, 2) * hs(1, 0) - hs(0, 0) * hs(1, 2);
  adj(2, 0) = hs(1, 0) * hs(2, 1) - hs(1, 1) * hs(2, 0);
  adj(2, 1) = hs(0, 1) * hs(2, 0) - hs(0, 0) * hs(2, 1);
  adj(2, 2) = hs(0, 0) * hs(1, 1) - hs(0, 1) * hs(1, 0);
  const double g2 = g.squaredNorm();
  return g.dot(adj * g) / (g2 * g2);
}

std::pair<double, double> Implicit_shape::principal_curvatures(const Eigen::Vector3d& p) const {
  const double H = mean_curvature(p), K = gaussian_curvature(p);
  const double d = std::sqrt(std::max(H * H - K, 0.0));
  return {H - d, H + d};
}

// ------------------------------------------------------------------------ Sphere

Sphere_shape::Sphere_shape(Eigen::Vector3d center, double radius) : c_(center), r_(radius) {
  require_finite(c_, "center", "sphere");
  require_finite(r_, "radius", "sphere");
  if (!(r_ > 0.0)) throw Input_error("sphere: radius must be > 0 (got " + std::to_string(r_) + ")");
}

double Sphere_shape::value(const Eigen::Vector3d& p) const {
  const double dx = p.x() - c_.x(), dy = p.y() - c_.y(), dz = p.z() - c_.z();
  return dx * dx + dy * dy + dz * dz - r_ * r_;
}

Eigen::Vector3d Sphere_shape::gradient(const Eigen::Vector3d& p) const { return 2.0 * (p - c_); }

Eigen::Matrix3d Sphere_shape::hessian(const Eigen::Vector3d&) const { return 2.0 * Eigen::Matrix3d::Identity(); }

Bounding_box Sphere_shape::bounding_box() const {
  const Eigen::Vector3d r = Eigen::Vector3d::Constant(r_);
  return {c_ - r, c_ + r};
}

double Sphere_shape::rounding_scale(const Eigen::Vector3d& p) const {
  return term_magnitude(p, c_).squaredNorm() + r_ * r_;
}

Eigen::Vector3d Sphere_shape::project(const Eigen::Vector3d& x) const {
  const Eigen::Vector3d d = x - c_;
  const double n = d.norm();
  if (!(n > 0.0)) return c_ + Eigen::Vector3d(0.0, 0.0, r_);
  return c_ + (r_ / n) * d;
}

// ------------------------------------------------------------------------ Ellipsoid

Ellipsoid_shape::Ellipsoid_shape(Eigen::Vector3d center, Eigen::Vector3d semi_axes) : c_(center), a_(semi_axes) {
  require_finite(c_, "center", "ellipsoid");
  require_finite(a_, "semi-axes", "ellipsoid");
  if (!(a_.array() > 0.0).all()) throw Input_error("ellipsoid: semi-axes must be > 0");
}

double Ellipsoid_shape::value(const Eigen::Vector3d& p) const {
  const double u = (p.x() - c_.x()) / a_.x(), v = (p.y() - c_.y()) / a_.y(), w = (p.z() - c_.z()) / a_.z();
  return u * u + v * v + w * w - 1.0;
}

Eigen::Vector3d Ellipsoid_shape::gradient(const Eigen::Vector3d& p) const {
  return 2.0 * (p - c_).cwiseQuotient(a_.cwiseProduct(a_));
}

Eigen::Matrix3d Ellipsoid_shape::hessian(const Eigen::Vector3d&) const {
  return (2.0 * a_.cwiseProduct(a_).cwiseInverse()).asDiagonal();
}

Bounding_box Ellipsoid_shape::bounding_box() const { return {c_ - a_, c_ + a_}; }

double Ellipsoid_shape::rounding_scale(const Eigen::Vector3d& p) const {
  return term_magnitude(p, c_).cwiseQuotient(a_).squaredNorm() + 1.0;
}

// ------------------------------------------------------------------------ Torus

Torus_shape::Torus_shape(Eigen::Vector3d center, double major_radius, double minor_radius)
    : c_(center), R_(major_radius), r_(minor_radius) {
  require_finite(c_, "center", "torus");
  require_finite(R_, "major radius", "torus");
  require_finite(r_, "minor radius", "torus");
  if (!(r_ > 0.0) || !(r_ < R_))
    throw Input_error("torus: radii must satisfy 0 < minor < major (got major " + std::to_string(R_) + ", minor " +
                      std::to_string(r_) + "); horn and spindle tori are not smooth surfaces");
}

double Torus_shape::value(const Eigen::Vector3d& p) const {
  const double dx = p.x() - c_.x(), dy = p.y() - c_.y(), dz = p.z() - c_.z();
  const double rho2 = dx * dx + dy * dy;
  const double A = rho2 + dz * dz + (R_ * R_ - r_ * r_);
  return A * A - 4.0 * R_ * R_ * rho2;
}

Eigen::Vector3d Torus_shape::gradient(const Eigen::Vector3d& p) const {
  const Eigen::Vector3d d = p - c_;
  const double A = d.squaredNorm() + R_ * R_ - r_ * r_;
  Eigen::Vector3d g = 4.0 * A * d;
  g.x() -= 8.0 * R_ * R_ * d.x();
  g.y() -= 8.0 * R_ * R_ * d.y();
  return g;
}

Eigen::Matrix3d Torus_shape::hessian(const Eigen::Vector3d& p) const {
  const Eigen::Vector3d d = p - c_;
  const double A = d.squaredNorm() + R_ * R_ - r_ * r_;
  Eigen::Matrix3d h = 8.0 * d * d.transpose() + 4.0 * A * Eigen::Matrix3d::Identity();
  h(0, 0) -= 8.0 * R_ * R_;
  h(1, 1) -= 8.0 * R_ * R_;
  return h;
}

Bounding_box Torus_shape::bounding_box() const {
  const Eigen::Vector3d e(R_ + r_, R_ + r_, r_);
  return {c_ - e, c_ + e};
}

double Torus_shape::rounding_scale(const Eigen::Vector3d& p) const {
  const Eigen::Vector3d q = term_magnitude(p, c_);
  const double qxy = q.x() * q.x() + q.y() * q.y();
  const double A = qxy + q.z() * q.z() + R_ * R_ + r_ * r_;
  return A * A + 4.0 * R_ * R_ * qxy;
}

Eigen::Vector3d Torus_shape::project(const Eigen::Vector3d& x) const {
  const Eigen::Vector3d d = x - c_;
  const double rho = std::hypot(d.x(), d.y());
  const Eigen::Vector3d dir = rho > 0.0 ? Eigen::Vector3d(d.x() / rho, d.y() / rho, 0.0) : Eigen::Vector3d::UnitX();
  const Eigen::Vector3d q = R_ * dir;  // closest point of the core circle (relative to c)
  const Eigen::Vector3d w = d - q;
  const double wn = w.norm();
  if (!(wn > 0.0)) return c_ + q + r_ * dir;
  return c_ + q + (r_ / wn) * w;
}

// ------------------------------------------------------------------------ Goursat

Goursat_shape::Goursat_shape(double a, double b, double c) : a_(a), b_(b), c_(c) {
  require_finite(a_, "a", "goursat");
  require_finite(b_, "b", "goursat");
  require_finite(c_, "c", "goursat");
  if (!(a_ > 0.0)) throw Input_error("goursat: a must be > 0 (the shape is unbounded otherwise)");
  const double m = std::min(0.0, -b_ * b_ / (4.0 * a_));
  if (!(c_ + 3.0 * m < 0.0)) throw Input_error("goursat: the shape is empty (min F = c + 3 min(0, -b^2/(4a)) >= 0)");
}

double Goursat_shape::value(const Eigen::Vector3d& p) const {
  const double x2 = p.x() * p.x(), y2 = p.y() * p.y(), z2 = p.z() * p.z();
  return a_ * (x2 * x2 + y2 * y2 + z2 * z2) + b_ * (x2 + y2 + z2) + c_;
}

Eigen::Vector3d Goursat_shape::gradient(const Eigen::Vector3d& p) const {
  return (4.0 * a_ * p.array().cube() + 2.0 * b_ * p.array()).matrix();
}

Eigen::Matrix3d Goursat_shape::hessian(const Eigen::Vector3d& p) const {
  return (12.0 * a_ * p.array().square() + 2.0 * b_).matrix().asDiagonal();
}

Bounding_box Goursat_shape::bounding_box() const {
  const double m = std::min(0.0, -b_ * b_ / (4.0 * a_));
  const double cc = c_ + 2.0 * m;  // < 0
  const double t = (-b_ + std::sqrt(b_ * b_ - 4.0 * a_ * cc)) / (2.0 * a_);
  const double e = std::sqrt(t) * (1.0 + 1e-12);
  return {Eigen::Vector3d::Constant(-e), Eigen::Vector3d::Constant(e)};
}

double Goursat_shape::rounding_scale(const Eigen::Vector3d& p) const {
  const Eigen::Array3d s = p.array().square();
  return std::abs(a_) * s.square().sum() + std::abs(b_) * s.sum() + std::abs(c_);
}

// ------------------------------------------------------------------------ make_shape

std::unique_ptr<Implicit_shape> make_shape(const std::string& name, const std::vector<double>& params) {
  for (double v : params)
    if (!std::isfinite(v)) throw Input_error("shape '" + name + "': parameters must be finite numbers (got NaN or inf)");
  const std::size_t n = params.size();
  auto bad_count = [&](const std::string& forms) {
    return Input_error("shape '" + name + "': wrong number of parameters (" + std::to_string(n) + "); accepted: " + forms);
  };
  const auto& P = params;
  if (name == "sphere") {
    if (n == 0) return std::make_unique<Sphere_shape>();
    if (n == 1) return std::make_unique<Sphere_shape>(Eigen::Vector3d::Zero(), P[0]);
    if (n == 4) return std::make_unique<Sphere_shape>(Eigen::Vector3d(P[0], P[1], P[2]), P[3]);
    throw bad_count("sphere [], [r] or [cx cy cz r]");
  }
  if (name == "ellipsoid") {
    if (n == 3) return std::make_unique<Ellipsoid_shape>(Eigen::Vector3d::Zero(), Eigen::Vector3d(P[0], P[1], P[2]));
    if (n == 6)
      return std::make_unique<Ellipsoid_shape>(Eigen::Vector3d(P[0], P[1], P[2]), Eigen::Vector3d(P[3], P[4], P[5]));
    throw bad_count("ellipsoid [a b c] or [cx cy cz a b c]");
  }
  if (name == "torus") {
    if (n == 2) return std::make_unique<Torus_shape>(Eigen::Vector3d::Zero(), P[0], P[1]);
    if (n == 5) return std::make_unique<Torus_shape>(Eigen::Vector3d(P[0], P[1], P[2]), P[3], P[4]);
    throw bad_count("torus [R r] or [cx cy cz R r] (0 < r < R)");
  }
  if (name == "goursat") {
    if (n == 0) return std::make_unique<Goursat_shape>();
    if (n == 3) return std::make_unique<Goursat_shape>(P[0], P[1], P[2]);
    throw bad_count("goursat [] or [a b c] (F = a sum x^4 + b sum x^2 + c)");
  }
  throw Input_error("unknown shape '" + name +
                    "'; accepted: sphere [] | [r] | [cx cy cz r], ellipsoid [a b c] | [cx cy cz a b c], "
                    "torus [R r] | [cx cy cz R r], goursat [] | [a b c]");
}

// ------------------------------------------------------------------------ ambient functions

namespace {
void require_axis(int axis, const char* what) {
  if (axis < 0 || axis > 2) throw Input_error(std::string(what) + ": axis must be 0, 1 or 2");
}
const char* axis_name(int axis) { return axis == 0 ? "x" : axis == 1 ? "y" : "z"; }
}  // namespace

Coordinate_function::Coordinate_function(int axis) : axis_(axis) { require_axis(axis, "Coordinate_function"); }
std::string Coordinate_function::name() const { return axis_name(axis_); }
double Coordinate_function::value(const Eigen::Vector3d& p) const { return p[axis_]; }
Eigen::Vector3d Coordinate_function::gradient(const Eigen::Vector3d&) const { return Eigen::Vector3d::Unit(axis_); }
Eigen::Matrix3d Coordinate_function::hessian(const Eigen::Vector3d&) const { return Eigen::Matrix3d::Zero(); }

Square_function::Square_function(int axis) : axis_(axis) { require_axis(axis, "Square_function"); }
std::string Square_function::name() const { return std::string(axis_name(axis_)) + "2"; }
double Square_function::value(const Eigen::Vector3d& p) const { return p[axis_] * p[axis_]; }
Eigen::Vector3d Square_function::gradient(const Eigen::Vector3d& p) const {
  return 2.0 * p[axis_] * Eigen::Vector3d::Unit(axis_);
}
Eigen::Matrix3d Square_function::hessian(const Eigen::Vector3d&) const {
  Eigen::Matrix3d h = Eigen::Matrix3d::Zero();
  h(axis_, axis_) = 2.0;
  return h;
}

Exp_function::Exp_function(int axis) : axis_(axis) { require_axis(axis, "Exp_function"); }
std::string Exp_function::name() const { return std::string("e") + axis_name(axis_); }
double Exp_function::value(const Eigen::Vector3d& p) const { return std::exp(p[axis_]); }
Eigen::Vector3d Exp_function::gradient(const Eigen::Vector3d& p) const {
  return std::exp(p[axis_]) * Eigen::Vector3d::Unit(axis_);
}
Eigen::Matrix3d Exp_function::hessian(const Eigen::Vector3d& p) const {
  Eigen::Matrix3d h = Eigen::Matrix3d::Zero();
  h(axis_, axis_) = std::exp(p[axis_]);
  return h;
}

std::unique_ptr<Ambient_function> make_ambient_function(const std::string& spec) {
  if (spec.find_first_not_of(" \t\n\r") == std::string::npos) throw Input_error("empty function specification");
  static const char* axes[3] = {"x", "y", "z"};
  for (int i = 0; i < 3; ++i) {
    if (spec == axes[i]) return std::make_unique<Coordinate_function>(i);
    if (spec == std::string(axes[i]) + "2") return std::make_unique<Square_function>(i);
    if (spec == std::string("e") + axes[i]) return std::make_unique<Exp_function>(i);
  }
  return std::make_unique<Formula_function>(spec);
}

}  // namespace dlap
