// Tests of include/dlap/shapes/implicit_shapes.h: the §1 inside test under rounding, the §4
// projection xi, normals and mean curvature, Formula_shape and make_shape.
#include <dlap/support/errors.h>
#include <dlap/shapes/implicit_shapes.h>

#include <gtest/gtest.h>

#include <Eigen/Geometry>

#include <cmath>
#include <cstdint>
#include <cstdio>
#include <random>
#include <thread>
#include <vector>

namespace {

using dlap::Implicit_shape;
using Eigen::Matrix3d;
using Eigen::Vector3d;

std::vector<Vector3d> random_points(int n, const Vector3d& lo, const Vector3d& hi, unsigned seed) {
  std::mt19937 gen(seed);
  std::uniform_real_distribution<double> u(0.0, 1.0);
  std::vector<Vector3d> out;
  for (int i = 0; i < n; ++i) out.emplace_back(lo + (hi - lo).cwiseProduct(Vector3d(u(gen), u(gen), u(gen))));
  return out;
}

// The §4 checks of a projection: on the surface, x - xi parallel to grad F(xi).
void expect_foot_point(const Implicit_shape& s, const Vector3d& x, const Vector3d& xi, double tol) {
  EXPECT_LE(std::abs(s.value(xi)), 1e3 * std::numeric_limits<double>::epsilon() * s.rounding_scale(xi))
      << "F(xi) at x = " << x.transpose();
  const Vector3d n = s.normal(xi);
  const Vector3d v = x - xi;
  EXPECT_LE(v.cross(n).norm(), tol * std::max(1.0, v.norm())) << "x - xi not normal at x = " << x.transpose();
}

// ---------------------------------------------------------------- §1 rounding

TEST(ImplicitShapes, SphereLatticePointOnSurfaceIsInside) {
  const dlap::Sphere_shape s;
  const double h = 0.1;
  const Vector3d p(h * 6, h * 8, h * 0);
  EXPECT_GT(s.value(p), 0.0) << "the rounding problem of METHOD §1 is expected here";
  EXPECT_TRUE(s.contains(p));
  EXPECT_FALSE(s.contains(p * (1 + 1e-9)));
  EXPECT_TRUE(s.contains(p * (1 - 1e-9)));
  EXPECT_FALSE(s.contains(Vector3d(h * 6, h * 8, 1e-9) + 1e-9 * s.normal(p)));
  // the same point through a Formula_shape (value identical, tolerance from the rough gradient)
  const dlap::Formula_shape f("x^2+y^2+z^2-1");
  EXPECT_TRUE(f.contains(p));
  EXPECT_FALSE(f.contains(p * (1 + 1e-9)));
}

// Exhaustive check over lattice boxes: a point is inside iff the exact rational F <= 0.
// `exact_sign(z)` returns the sign of F(h z) in integer arithmetic.
template <class Exact>
void check_lattice(const Implicit_shape& s, int N, const Exact& exact_sign, int expected_min_on_surface) {
  const double h = 1.0 / N;
  const dlap::Bounding_box b = s.bounding_box();
  const Eigen::Vector3i lo = (b.min / h).array().floor().cast<int>() - 1;
  const Eigen::Vector3i hi = (b.max / h).array().ceil().cast<int>() + 1;
  int on_surface = 0, wrong = 0, wrong_perturbed = 0;
  for (int i = lo.x(); i <= hi.x(); ++i)
    for (int j = lo.y(); j <= hi.y(); ++j)
      for (int k = lo.z(); k <= hi.z(); ++k) {
        const Vector3d p(h * i, h * j, h * k);
        const int sign = exact_sign(std::int64_t(i), std::int64_t(j), std::int64_t(k));
        if (s.contains(p) != (sign <= 0)) {
          if (++wrong < 5) ADD_FAILURE() << s.name() << ": wrong at z = " << i << " " << j << " " << k;
        }
        if (sign == 0) {
          ++on_surface;
          const Vector3d n = s.normal(p);
          if (s.contains(p + 1e-9 * n) || !s.contains(p - 1e-9 * n)) ++wrong_perturbed;
        }
      }
  EXPECT_EQ(wrong, 0) << s.name();
  EXPECT_EQ(wrong_perturbed, 0) << s.name();
  EXPECT_GE(on_surface, expected_min_on_surface) << s.name();
  std::printf("[ lattice  ] %s at h = 1/%d: %d lattice points exactly on the surface, all inside\n", s.name().c_str(), N,
              on_surface);
}

TEST(ImplicitShapes, SphereLatticeExhaustive) {
  {  // unit sphere, h = 0.1 and h = 1/65 (65^2 = 16^2 + 63^2 = 25^2 + 60^2 = ...)
    const dlap::Sphere_shape s;
    for (int N : {10, 65})
      check_lattice(
          s, N,
          [N](std::int64_t i, std::int64_t j, std::int64_t k) {
            const std::int64_t v = i * i + j * j + k * k - std::int64_t(N) * N;
            return (v > 0) - (v < 0);
          },
          6);
  }
  {  // center (0.3, -0.2, 0.5), radius 1.3, h = 0.1 (all in tenths)
    const dlap::Sphere_shape s(Vector3d(0.3, -0.2, 0.5), 1.3);
    check_lattice(
        s, 10,
        [](std::int64_t i, std::int64_t j, std::int64_t k) {
          const std::int64_t a = i - 3, b = j + 2, c = k - 5;
          const std::int64_t v = a * a + b * b + c * c - 169;
          return (v > 0) - (v < 0);
        },
        6);
  }
}

TEST(ImplicitShapes, EllipsoidLatticeExhaustive) {
  // semi-axes (0.3, 0.5, 0.7) (not exact in binary), center (0.25, -0.5, 0), h = 0.01:
  // (18, 40, 0) + center is on it (x/a = 0.6, y/b = 0.8).
  const dlap::Ellipsoid_shape e(Vector3d(0.25, -0.5, 0.0), Vector3d(0.3, 0.5, 0.7));
  check_lattice(
      e, 100,
      [](std::int64_t i, std::int64_t j, std::int64_t k) {
        // sum ((z - C)/N / (A/10))^2 = 1  <=>  sum (z - C)^2 * 100 * prod_{j != i} A_j^2 = N^2 prod A^2
        const std::int64_t A[3] = {3, 5, 7};
        const std::int64_t d[3] = {i - 25, j + 50, k};
        const std::int64_t P = 9 * 25 * 49;
        std::int64_t lhs = 0;
        for (int m = 0; m < 3; ++m) lhs += d[m] * d[m] * 100 * (P / (A[m] * A[m]));
        const std::int64_t v = lhs - std::int64_t(10000) * P;
        return (v > 0) - (v < 0);
      },
      8);
  // semi-axes (3, 2, 1), h = 0.1: (1.8, 1.6, 0) is on it.
  const dlap::Ellipsoid_shape e2(Vector3d::Zero(), Vector3d(3, 2, 1));
  EXPECT_TRUE(e2.contains(Vector3d(0.1 * 18, 0.1 * 16, 0.0)));
  EXPECT_FALSE(e2.contains(Vector3d(0.1 * 18, 0.1 * 16, 0.0) * (1 + 1e-9)));
}

TEST(ImplicitShapes, TorusLatticeExhaustive) {
  {  // R = 2, r = 1, h = 0.04: (1.56, 2.08, 0.8) = (39, 52, 20) h is on it (cos t = 0.6).
    const dlap::Torus_shape t(Vector3d::Zero(), 2.0, 1.0);
    EXPECT_TRUE(t.contains(Vector3d(0.04 * 39, 0.04 * 52, 0.04 * 20)));
    check_lattice(
        t, 25,
        [](std::int64_t i, std::int64_t j, std::int64_t k) {
          const std::int64_t N2 = 625, s = i * i + j * j + k * k;
          const std::int64_t A = s + N2 * 3;
          const std::int64_t v = A * A - 16 * N2 * (i * i + j * j);
          return (v > 0) - (v < 0);
        },
        8);
  }
  {  // center (0.2, -0.4, 0.12) = (5, -10, 3) h, R = 2.5, r = 1.5 (in halves: Q = 2)
    const dlap::Torus_shape t(Vector3d(0.2, -0.4, 0.12), 2.5, 1.5);
    check_lattice(
        t, 25,
        [](std::int64_t i, std::int64_t j, std::int64_t k) {
          // (Q^2 |d|^2 + N^2 (Rn^2 - rn^2))^2 = 4 Rn^2 Q^2 N^2 (dx^2 + dy^2), Rn = 5, rn = 3, Q = 2
          const std::int64_t dx = i - 5, dy = j + 10, dz = k - 3, N2 = 625;
          const std::int64_t A = 4 * (dx * dx + dy * dy + dz * dz) + N2 * 16;
          const std::int64_t v = A * A - 4 * 25 * 4 * N2 * (dx * dx + dy * dy);
          return (v > 0) - (v < 0);
        },
        8);
  }
}

TEST(ImplicitShapes, GoursatContainsIsConsistent) {
  const dlap::Goursat_shape g;
  EXPECT_TRUE(g.contains(Vector3d::Zero()));
  // on the x axis: 0.03 x^4 - 2 x^2 - 8 = 0 at x^2 = (2 + sqrt(4.96)) / 0.06
  const double x = std::sqrt((2 + std::sqrt(4.96)) / 0.06);
  EXPECT_NEAR(x, 8.4, 0.05);
  EXPECT_TRUE(g.contains(Vector3d(x * (1 - 1e-9), 0, 0)));
  EXPECT_FALSE(g.contains(Vector3d(x * (1 + 1e-9), 0, 0)));
  EXPECT_FALSE(g.contains(Vector3d(std::nan(""), 0, 0)));
}

// ---------------------------------------------------------------- bounding boxes

TEST(ImplicitShapes, BoundingBoxesContainTheShapes) {
  std::vector<std::unique_ptr<Implicit_shape>> shapes;
  shapes.push_back(std::make_unique<dlap::Sphere_shape>(Vector3d(1, 2, 3), 0.5));
  shapes.push_back(std::make_unique<dlap::Ellipsoid_shape>(Vector3d(-1, 0, 1), Vector3d(3, 2, 1)));
  shapes.push_back(std::make_unique<dlap::Torus_shape>(Vector3d(0, 1, 0), 2.0, 0.5));
  shapes.push_back(std::make_unique<dlap::Goursat_shape>());
  for (const auto& s : shapes) {
    const dlap::Bounding_box b = s->bounding_box();
    ASSERT_TRUE(b.is_valid());
    const Vector3d m = 0.25 * b.extent();
    int inside = 0;
    for (const Vector3d& p : random_points(20000, b.min - m, b.max + m, 3)) {
      if (!s->contains(p)) continue;
      ++inside;
      EXPECT_TRUE((p.array() >= b.min.array()).all() && (p.array() <= b.max.array()).all()) << s->name();
    }
    EXPECT_GT(inside, 100) << s->name();
  }
  // the Goursat box is tight: F = 0 at (e, sqrt(b / 2a)..) with the other two coordinates
  // at the minimum of a s^2 + b s
  const dlap::Goursat_shape g;
  const double e = g.bounding_box().max.x(), y = std::sqrt(2.0 / 0.06);
  EXPECT_NEAR(g.value(Vector3d(e, y, y)), 0.0, 1e-9);
  std::printf("[ goursat  ] bounding box half-width %.6f (the shape reaches %.4f along the axes)\n", e,
              std::sqrt((2 + std::sqrt(4.96)) / 0.06));
}

// ---------------------------------------------------------------- §4 projection

TEST(ImplicitShapes, SphereProjection) {
  const dlap::Sphere_shape unit;
  for (const Vector3d& x : random_points(2000, Vector3d::Constant(-3), Vector3d::Constant(3), 5)) {
    if (x.norm() < 1e-3) continue;
    const Vector3d xi = unit.project(x);
    EXPECT_LT((xi - x / x.norm()).norm(), 1e-15 * 4);
    const Vector3d xg = unit.project_generic(x);
    EXPECT_LT((xg - x / x.norm()).norm(), 1e-12) << x.transpose();
    expect_foot_point(unit, x, xg, 1e-12);
  }
  EXPECT_NEAR(unit.project(Vector3d::Zero()).norm(), 1.0, 1e-15);
  const dlap::Sphere_shape s(Vector3d(1, -2, 0.5), 2.5);
  for (const Vector3d& x : random_points(500, Vector3d::Constant(-5), Vector3d::Constant(5), 6)) {
    const Vector3d d = x - s.center();
    EXPECT_LT((s.project_generic(x) - (s.center() + 2.5 * d / d.norm())).norm(), 1e-12);
  }
}

TEST(ImplicitShapes, TorusProjectionClosedFormVsGeneric) {
  const double R = 2.0, r = 0.75;
  const dlap::Torus_shape t(Vector3d(0.5, -1.0, 0.25), R, r);
  std::vector<Vector3d> pts = random_points(3000, Vector3d(-3.5, -4.5, -1.5), Vector3d(4.5, 3.5, 2.0), 8);
  // near the axis, inside the tube and near its core circle
  std::mt19937 gen(9);
  std::uniform_real_distribution<double> u(0.0, 1.0);
  for (int i = 0; i < 1000; ++i) {
    const double phi = 2 * M_PI * u(gen), th = 2 * M_PI * u(gen);
    const double rho = i < 300 ? 1e-4 + 0.3 * u(gen) : R;                   // near the axis
    const double rr = i < 300 ? 0.0 : (i < 700 ? r * (0.05 + 0.9 * u(gen))  // inside the tube
                                               : r * (1.0 + 0.5 * u(gen)));  // just outside
    const double z = i < 300 ? 2 * (u(gen) - 0.5) : rr * std::sin(th);
    const double rad = i < 300 ? rho : R + rr * std::cos(th);
    pts.push_back(t.center() + Vector3d(rad * std::cos(phi), rad * std::sin(phi), z));
  }
  int checked = 0;
  double max_err = 0;
  for (const Vector3d& x : pts) {
    const Vector3d d = x - t.center();
    const double rho = std::hypot(d.x(), d.y());
    if (rho < 1e-6 || std::hypot(rho - R, d.z()) < 1e-3 * r) continue;  // axis and core circle: ambiguous
    const Vector3d xc = t.project(x);
    const Vector3d xg = t.project_generic(x);
    max_err = std::max(max_err, (xc - xg).norm());
    EXPECT_LT((xc - xg).norm(), 1e-12) << "x = " << x.transpose();
    expect_foot_point(t, x, xc, 1e-12);
    expect_foot_point(t, x, xg, 1e-12);
    ++checked;
  }
  EXPECT_GT(checked, 3500);
  std::printf("[ torus    ] closed form vs generic projection: max |difference| %.2e over %d points\n", max_err,
              checked);
}

// Eberly's 1-D bisection on the Lagrange parameter t: xi_i = a_i^2 d_i / (t + a_i^2),
// sum (a_i d_i / (t + a_i^2))^2 = 1, the root t > -min a_i^2 (all d_i != 0).
Vector3d eberly_closest_point(const Vector3d& a, const Vector3d& c, const Vector3d& x) {
  const Vector3d d = x - c;
  const Vector3d a2 = a.cwiseProduct(a);
  auto G = [&](double t) {
    double s = 0;
    for (int i = 0; i < 3; ++i) {
      const double q = a[i] * d[i] / (t + a2[i]);
      s += q * q;
    }
    return s - 1.0;
  };
  int m;
  a2.minCoeff(&m);
  double lo = -a2[m] + a[m] * std::abs(d[m]), hi = -a2[m] + a.cwiseProduct(d).norm();
  for (int it = 0; it < 400; ++it) {
    const double mid = 0.5 * (lo + hi);
    if (mid == lo || mid == hi) break;
    (G(mid) > 0 ? lo : hi) = mid;
  }
  const double t = 0.5 * (lo + hi);
  Vector3d xi;
  for (int i = 0; i < 3; ++i) xi[i] = c[i] + a2[i] * d[i] / (t + a2[i]);
  return xi;
}

TEST(ImplicitShapes, EllipsoidProjectionVsEberly) {
  const Vector3d a(3.0, 2.0, 1.0), c(0.5, -0.25, 1.0);
  const dlap::Ellipsoid_shape e(c, a);
  std::vector<Vector3d> pts;
  // outside anywhere (the closest point is unique), and inside within half the reach
  for (const Vector3d& x : random_points(3000, c - 2 * a, c + 2 * a, 12))
    if (e.value(x) > 0) pts.push_back(x);
  std::mt19937 gen(13);
  std::uniform_real_distribution<double> u(0.0, 1.0);
  const double reach = 1.0 / 3.0;  // min radius of curvature c^2 / a
  for (int i = 0; i < 1500; ++i) {
    const double th = std::acos(2 * u(gen) - 1), ph = 2 * M_PI * u(gen);
    const Vector3d s = c + a.cwiseProduct(Vector3d(std::sin(th) * std::cos(ph), std::sin(th) * std::sin(ph), std::cos(th)));
    pts.push_back(s + (i < 750 ? -0.5 : 0.5) * reach * u(gen) * e.normal(s));
  }
  double max_err = 0;
  int checked = 0;
  for (const Vector3d& x : pts) {
    if (((x - c).array().abs() < 1e-3).any()) continue;  // Eberly's formula needs d_i != 0
    const Vector3d xe = eberly_closest_point(a, c, x);
    ASSERT_LT(std::abs(e.value(xe)), 1e-13);
    const Vector3d xg = e.project(x);
    max_err = std::max(max_err, (xe - xg).norm());
    EXPECT_LT((xe - xg).norm(), 1e-12) << "x = " << x.transpose();
    expect_foot_point(e, x, xg, 1e-12);
    ++checked;
  }
  EXPECT_GT(checked, 2500);
  std::printf("[ ellipsoid] generic projection vs Eberly: max |difference| %.2e over %d points\n", max_err, checked);
}

// Goursat: star-shaped about 0; the surface point in direction u by bisection on the ray.
Vector3d goursat_ray_point(const dlap::Goursat_shape& g, const Vector3d& u) {
  double lo = 0, hi = 20;
  for (int it = 0; it < 200; ++it) {
    const double mid = 0.5 * (lo + hi);
    if (mid == lo || mid == hi) break;
    (g.value(mid * u) <= 0 ? lo : hi) = mid;
  }
  return lo * u;
}

std::vector<Vector3d> sphere_directions(int n_theta, int n_phi) {
  std::vector<Vector3d> out;
  for (int i = 0; i < n_theta; ++i)
    for (int j = 0; j < n_phi; ++j) {
      const double th = M_PI * (i + 0.5) / n_theta, ph = 2 * M_PI * j / n_phi;
      out.emplace_back(std::sin(th) * std::cos(ph), std::sin(th) * std::sin(ph), std::cos(th));
    }
  return out;
}

TEST(ImplicitShapes, GoursatProjectionGeneric) {
  const dlap::Goursat_shape g;
  std::vector<Vector3d> samples;  // dense surface samples
  for (const Vector3d& u : sphere_directions(150, 300)) samples.push_back(goursat_ray_point(g, u));
  std::mt19937 gen(17);
  std::uniform_real_distribution<double> u01(0.0, 1.0);
  int checked = 0;
  for (int i = 0; i < 400; ++i) {
    const double th = std::acos(2 * u01(gen) - 1), ph = 2 * M_PI * u01(gen);
    const Vector3d s = goursat_ray_point(g, Vector3d(std::sin(th) * std::cos(ph), std::sin(th) * std::sin(ph), std::cos(th)));
    const Vector3d x = s + (u01(gen) - 0.5) * 0.6 * g.normal(s);  // |offset| <= 0.3 < 1 / max |k|
    const Vector3d xi = g.project(x);
    expect_foot_point(g, x, xi, 1e-12);
    double best = 1e300;
    for (const Vector3d& q : samples) best = std::min(best, (x - q).norm());
    EXPECT_LE((x - xi).norm(), best + 1e-12) << "not the closest point, x = " << x.transpose();
    ++checked;
  }
  // far points too: the result is still a foot point
  for (const Vector3d& x : random_points(300, Vector3d::Constant(-12), Vector3d::Constant(12), 18))
    expect_foot_point(g, x, g.project(x), 1e-11);
  EXPECT_EQ(checked, 400);
}

// ---------------------------------------------------------------- normals and curvature

TEST(ImplicitShapes, SphereNormalAndCurvature) {
  for (double r : {0.5, 1.0, 3.0}) {
    const dlap::Sphere_shape s(Vector3d(0.1, 0.2, -0.3), r);
    for (const Vector3d& x : random_points(200, Vector3d::Constant(-4), Vector3d::Constant(4), 19)) {
      const Vector3d p = s.project(x);
      EXPECT_LT((s.normal(p) - (p - s.center()) / r).norm(), 1e-14);
      EXPECT_NEAR(s.mean_curvature(p), 1.0 / r, 1e-14 / r);
      EXPECT_NEAR(s.gaussian_curvature(p), 1.0 / (r * r), 1e-13 / (r * r));
      const auto [k1, k2] = s.principal_curvatures(p);
      EXPECT_NEAR(k1, 1.0 / r, 1e-6);
      EXPECT_NEAR(k2, 1.0 / r, 1e-6);
    }
  }
}

TEST(ImplicitShapes, TorusNormalAndCurvatureClosedForm) {
  const double R = 3.0, r = 1.25;
  const dlap::Torus_shape t(Vector3d(1, 0, -1), R, r);
  std::mt19937 gen(21);
  std::uniform_real_distribution<double> u(0.0, 2 * M_PI);
  for (int i = 0; i < 500; ++i) {
    const double th = u(gen), ph = u(gen);
    const Vector3d n(std::cos(th) * std::cos(ph), std::cos(th) * std::sin(ph), std::sin(th));
    const Vector3d p = t.center() + Vector3d((R + r * std::cos(th)) * std::cos(ph), (R + r * std::cos(th)) * std::sin(ph),
                                             r * std::sin(th));
    EXPECT_LT((t.normal(p) - n).norm(), 1e-13);
    const double H = (R + 2 * r * std::cos(th)) / (2 * r * (R + r * std::cos(th)));
    EXPECT_NEAR(t.mean_curvature(p), H, 1e-13);
    EXPECT_NEAR(t.gaussian_curvature(p), std::cos(th) / (r * (R + r * std::cos(th))), 1e-13);
    const auto [k1, k2] = t.principal_curvatures(p);
    EXPECT_NEAR(k1 + k2, 2 * H, 1e-12);
  }
  // sign convention: outer equator H = (1/r + 1/(R+r)) / 2 > 0; inner equator
  // H = (1/r - 1/(R-r)) / 2, negative iff R < 2r
  EXPECT_NEAR(t.mean_curvature(t.center() + Vector3d(R + r, 0, 0)), 0.5 * (1 / r + 1 / (R + r)), 1e-14);
  EXPECT_NEAR(t.mean_curvature(t.center() + Vector3d(R - r, 0, 0)), 0.5 * (1 / r - 1 / (R - r)), 1e-14);
  EXPECT_GT(t.mean_curvature(t.center() + Vector3d(R - r, 0, 0)), 0.0);  // R = 3 > 2r = 2.5
  const dlap::Torus_shape fat(Vector3d::Zero(), 2.0, 1.25);
  EXPECT_LT(fat.mean_curvature(Vector3d(0.75, 0, 0)), 0.0);
}

TEST(ImplicitShapes, EllipsoidCurvatureIndependentFormula) {
  const Vector3d a(3.0, 2.0, 1.0), c(0.5, -0.25, 1.0);
  const dlap::Ellipsoid_shape e(c, a);
  for (const Vector3d& x : random_points(500, c - 2 * a, c + 2 * a, 23)) {
    const Vector3d p = e.project(x);
    const Vector3d d = p - c;
    const Vector3d q = d.cwiseQuotient(a.cwiseProduct(a));  // d_i / a_i^2
    const double s = q.squaredNorm(), abc2 = std::pow(a.prod(), 2);
    // H = (a^2 + b^2 + c^2 - |d|^2) / (2 (abc)^2 s^(3/2)), K = 1 / ((abc)^2 s^2)
    const double H = (a.squaredNorm() - d.squaredNorm()) / (2 * abc2 * std::pow(s, 1.5));
    EXPECT_NEAR(e.mean_curvature(p), H, 1e-12);
    EXPECT_NEAR(e.gaussian_curvature(p), 1 / (abc2 * s * s), 1e-12);
    EXPECT_LT((e.normal(p) - q.normalized()).norm(), 1e-14);
  }
}

TEST(ImplicitShapes, GoursatCurvatureRange) {
  // METHOD §7 says H spans roughly -0.11 to 0.29 on the Goursat surface.
  const dlap::Goursat_shape g;
  double hmin = 1e300, hmax = -1e300;
  for (const Vector3d& u : sphere_directions(200, 400)) {
    const double H = g.mean_curvature(goursat_ray_point(g, u));
    hmin = std::min(hmin, H);
    hmax = std::max(hmax, H);
  }
  // Closed forms at the extremes. On an axis, p = (x0, 0, 0): 2H = 4b / |F_x| (the two
  // tangent directions have F_yy = F_zz = 2b). On a diagonal, p = t (1, 1, 1): all F_i = G,
  // F_ii = K, so H = K / (sqrt(3) G).
  const double x0 = std::sqrt((2 + std::sqrt(4.96)) / 0.06);
  const double H_axis = 2 * -2.0 / (4 * 0.03 * x0 * x0 * x0 - 4 * x0);
  const double t = std::sqrt((6 + std::sqrt(36 + 4 * 0.09 * 8)) / 0.18);
  const double G = 4 * 0.03 * t * t * t - 4 * t, K = 12 * 0.03 * t * t - 4;
  const double H_diag = K / (std::sqrt(3.0) * G);
  EXPECT_NEAR(g.value(Vector3d(t, t, t)), 0.0, 1e-11);
  EXPECT_NEAR(g.mean_curvature(Vector3d(x0, 0, 0)), H_axis, 1e-13);
  EXPECT_NEAR(g.mean_curvature(Vector3d(t, t, t)), H_diag, 1e-13);
  std::printf("[ goursat  ] mean curvature range on the surface: [%.4f, %.4f]; closed forms: axis %.4f, diagonal %.4f\n",
              hmin, hmax, H_axis, H_diag);
  EXPECT_NEAR(hmin, H_axis, 1e-3);
  EXPECT_NEAR(hmax, H_diag, 1e-3);
  // METHOD's "roughly -0.11 to 0.29": the minimum agrees, the maximum is about 0.345
  EXPECT_NEAR(hmin, -0.11, 0.01);
}

// ---------------------------------------------------------------- Formula_shape

TEST(FormulaShape, AgreesWithSphere) {
  const dlap::Formula_shape f("x^2+y^2+z^2-1");
  const dlap::Sphere_shape s;
  double eg = 0, eh = 0, eH = 0, ep = 0;
  for (const Vector3d& x : random_points(1000, Vector3d::Constant(-1.5), Vector3d::Constant(1.5), 29)) {
    EXPECT_EQ(f.value(x), s.value(x));
    EXPECT_EQ(f.contains(x), s.contains(x));
    eg = std::max(eg, (f.gradient(x) - s.gradient(x)).norm());
    eh = std::max(eh, (f.hessian(x) - s.hessian(x)).norm());
    if (x.norm() < 0.1) continue;
    const Vector3d p = s.project(x);
    eH = std::max(eH, std::abs(f.mean_curvature(p) - 1.0));
    ep = std::max(ep, (f.project(x) - p).norm());
  }
  std::printf("[ formula  ] sphere: max error gradient %.2e Hessian %.2e H %.2e projection %.2e\n", eg, eh, eH, ep);
  // central differences are exact on quadratics: only rounding, about eps |F| / s for the
  // gradient and eps |F| / (s/4)^2 (times the Richardson weights) for the Hessian
  EXPECT_LT(eg, 1e-12);
  EXPECT_LT(eh, 1e-9);
  EXPECT_LT(eH, 1e-10);
  EXPECT_LT(ep, 1e-12);
  // the searched box is roughly [-1, 1]^3
  const dlap::Bounding_box b = f.bounding_box();
  std::printf("[ formula  ] searched box of the unit sphere: [%.4f, %.4f] x [%.4f, %.4f] x [%.4f, %.4f]\n", b.min.x(),
              b.max.x(), b.min.y(), b.max.y(), b.min.z(), b.max.z());
  EXPECT_TRUE((b.min.array() <= -1.0).all() && (b.max.array() >= 1.0).all());
  EXPECT_TRUE((b.min.array() >= -1.1).all() && (b.max.array() <= 1.1).all());
}

TEST(FormulaShape, AgreesWithTorus) {
  // R = 2, r = 1: (|p|^2 + 3)^2 - 16 (x^2 + y^2)
  const dlap::Formula_shape f("(x^2+y^2+z^2+3)^2-16*(x^2+y^2)");
  const dlap::Torus_shape t(Vector3d::Zero(), 2.0, 1.0);
  double eg = 0, eh = 0, eH = 0, ep = 0;
  for (const Vector3d& x : random_points(1000, Vector3d(-3.5, -3.5, -1.5), Vector3d(3.5, 3.5, 1.5), 31)) {
    EXPECT_NEAR(f.value(x), t.value(x), 1e-13 * t.rounding_scale(x));
    const double gs = t.gradient(x).norm() + 1;
    eg = std::max(eg, (f.gradient(x) - t.gradient(x)).norm() / gs);
    eh = std::max(eh, (f.hessian(x) - t.hessian(x)).norm() / (t.hessian(x).norm() + 1));
    const Vector3d d = x;
    if (std::hypot(d.x(), d.y()) < 1e-3 || std::hypot(std::hypot(d.x(), d.y()) - 2, d.z()) < 1e-2) continue;
    const Vector3d p = t.project(x);
    eH = std::max(eH, std::abs(f.mean_curvature(p) - t.mean_curvature(p)));
    ep = std::max(ep, (f.project(x) - p).norm());
  }
  std::printf("[ formula  ] torus: max relative error gradient %.2e Hessian %.2e; H %.2e projection %.2e\n", eg, eh, eH,
              ep);
  // quartic: the extrapolated differences are exact up to rounding of the terms (~300 here)
  EXPECT_LT(eg, 3e-11);
  EXPECT_LT(eh, 1e-9);
  EXPECT_LT(eH, 1e-9);
  EXPECT_LT(ep, 1e-11);
  const dlap::Bounding_box b = f.bounding_box();
  EXPECT_TRUE((b.min.array() <= Eigen::Array3d(-3, -3, -1)).all() && (b.max.array() >= Eigen::Array3d(3, 3, 1)).all());
  EXPECT_TRUE((b.min.array() >= Eigen::Array3d(-3.3, -3.3, -1.2)).all());
}

TEST(FormulaShape, BoxSearchOffCenter) {
  const dlap::Formula_shape f("(x-10)^2 + (y+3)^2/4 + z^2 - 1");
  const dlap::Bounding_box b = f.bounding_box();
  EXPECT_TRUE((b.min.array() <= Eigen::Array3d(9, -5, -1)).all() && (b.max.array() >= Eigen::Array3d(11, -1, 1)).all());
  EXPECT_TRUE((b.min.array() >= Eigen::Array3d(8.8, -5.3, -1.2)).all() &&
              (b.max.array() <= Eigen::Array3d(11.2, -0.7, 1.2)).all());
  // a given box is kept
  const dlap::Bounding_box given{Vector3d::Constant(-2), Vector3d::Constant(2)};
  EXPECT_EQ(dlap::Formula_shape("x^2+y^2+z^2-1", given).bounding_box().max, given.max);
}

std::string error_of(const std::string& expr, std::optional<dlap::Bounding_box> box = {}) {
  try {
    dlap::Formula_shape f(expr, box);
  } catch (const dlap::Input_error& e) {
    return e.what();
  }
  return "";
}

TEST(FormulaShape, BadFormulasThrow) {
  for (const char* bad : {"x+", "foo(x)", "x^2+y^2+w^2-1", "", "sqrt(-1-x^2)", "x^2+y^2+z^2+1", "z", "x^2+y^2-1",
                          "(x^2+y^2+z^2-1)/0"}) {
    const std::string m = error_of(bad);
    EXPECT_FALSE(m.empty()) << "no Input_error for '" << bad << "'";
    std::printf("[ message  ] '%s' -> %s\n", bad, m.c_str());
  }
  EXPECT_NE(error_of("x+").find("does not parse"), std::string::npos);
  EXPECT_NE(error_of("sqrt(-1-x^2)").find("not finite"), std::string::npos);
  EXPECT_NE(error_of("x^2+y^2+z^2+1").find("empty"), std::string::npos);
  EXPECT_NE(error_of("z").find("unbounded"), std::string::npos);
  const dlap::Bounding_box far{Vector3d::Constant(5), Vector3d::Constant(6)};
  EXPECT_NE(error_of("x^2+y^2+z^2-1", far).find("empty"), std::string::npos);
  const dlap::Bounding_box flat{Vector3d::Constant(-1), Vector3d(1, 1, -1)};
  EXPECT_FALSE(error_of("x^2+y^2+z^2-1", flat).empty());
  EXPECT_FALSE(error_of("sqrt(x)+y^2+z^2-1", dlap::Bounding_box{Vector3d::Constant(-2), Vector3d::Constant(2)}).empty());
}

TEST(FormulaShape, ConcurrentEvaluation) {
  const dlap::Formula_shape f("x^4 + y^4 + z^4 - x^2 - y^2 - z^2 + 0.25*sin(3*x*y) - 1");
  const dlap::Bounding_box b = f.bounding_box();
  const auto pts = random_points(300, b.min, b.max, 37);
  std::vector<double> v0;
  std::vector<char> c0;
  std::vector<Vector3d> g0, p0;
  for (const auto& p : pts) {
    v0.push_back(f.value(p));
    c0.push_back(f.contains(p));
    g0.push_back(f.gradient(p));
    p0.push_back(f.project(p));
  }
  std::vector<int> bad(4, 0);
  std::vector<std::thread> th;
  for (int t = 0; t < 4; ++t)
    th.emplace_back([&, t] {
      for (std::size_t i = 0; i < pts.size(); ++i) {
        const std::size_t k = (i + 71 * t) % pts.size();
        if (f.value(pts[k]) != v0[k] || f.contains(pts[k]) != bool(c0[k]) || f.gradient(pts[k]) != g0[k] ||
            f.project(pts[k]) != p0[k])
          ++bad[t];
      }
    });
  for (auto& x : th) x.join();
  for (int t = 0; t < 4; ++t) EXPECT_EQ(bad[t], 0) << "thread " << t;
}

// ---------------------------------------------------------------- make_shape

TEST(MakeShape, NamesAndParameters) {
  EXPECT_EQ(dlap::make_shape("sphere", {})->name(), "sphere");
  EXPECT_EQ(dynamic_cast<dlap::Sphere_shape&>(*dlap::make_shape("sphere", {2.0})).radius(), 2.0);
  const auto s = dlap::make_shape("sphere", {1, 2, 3, 4});
  EXPECT_EQ(dynamic_cast<dlap::Sphere_shape&>(*s).center(), Vector3d(1, 2, 3));
  EXPECT_EQ(dlap::make_shape("ellipsoid", {3, 2, 1})->name(), "ellipsoid");
  EXPECT_EQ(dlap::make_shape("ellipsoid", {0, 0, 0, 3, 2, 1})->name(), "ellipsoid");
  EXPECT_EQ(dlap::make_shape("torus", {2, 1})->name(), "torus");
  EXPECT_EQ(dlap::make_shape("torus", {0, 0, 0, 2, 1})->name(), "torus");
  EXPECT_EQ(dlap::make_shape("goursat", {})->name(), "goursat");
  EXPECT_EQ(dynamic_cast<dlap::Goursat_shape&>(*dlap::make_shape("goursat", {0.05, -1, -4})).a(), 0.05);

  const double nan = std::nan("");
  using P = std::vector<double>;
  const std::pair<const char*, P> bad[] = {
      {"cube", {}},          {"Sphere", {}},         {"sphere", {1, 2}},        {"sphere", {0}},
      {"sphere", {-1}},      {"sphere", {nan}},      {"sphere", {0, 0, nan, 1}}, {"ellipsoid", {}},
      {"ellipsoid", {1, 0, 1}}, {"ellipsoid", {1, 2}}, {"torus", {}},             {"torus", {1, 1}},
      {"torus", {1, 2}},     {"torus", {2, 0}},      {"torus", {2, nan}},       {"torus", {2, 1, 0}},
      {"goursat", {1}},      {"goursat", {-1, 0, -1}}, {"goursat", {1, 0, 1}},  {"sphere", {HUGE_VAL}}};
  for (const auto& [name, params] : bad) EXPECT_THROW(dlap::make_shape(name, params), dlap::Input_error) << name;
  try {
    dlap::make_shape("cube", {});
  } catch (const dlap::Input_error& e) {
    const std::string m = e.what();
    for (const char* n : {"sphere", "ellipsoid", "torus", "goursat"}) EXPECT_NE(m.find(n), std::string::npos) << m;
  }
  try {
    dlap::make_shape("torus", {1, 2});
  } catch (const dlap::Input_error& e) {
    EXPECT_NE(std::string(e.what()).find("minor < major"), std::string::npos) << e.what();
  }
}

}  // namespace
