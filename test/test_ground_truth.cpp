// Tests of include/dlap/shapes/ground_truth.h (METHOD §4): Delta_S u on the sphere (closed forms),
// on the torus (closed forms derived from the parametrisation), and against an
// independent numerical Laplace-Beltrami computed from a parametrisation's metric.
#include <dlap/shapes/ground_truth.h>

#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <functional>
#include <random>
#include <vector>

namespace {

using Eigen::Vector3d;
using Param = std::function<Vector3d(double, double)>;

std::vector<Vector3d> random_points_off_origin(int n, double w, unsigned seed) {
  std::mt19937 gen(seed);
  std::uniform_real_distribution<double> d(-w, w);
  std::vector<Vector3d> out;
  while (int(out.size()) < n) {
    Vector3d p(d(gen), d(gen), d(gen));
    if (p.norm() > 0.1) out.push_back(p);
  }
  return out;
}

// Fourth-order central difference of a scalar function of one variable.
double d1(const std::function<double(double)>& f, double t, double h) {
  return (-f(t + 2 * h) + 8 * f(t + h) - 8 * f(t - h) + f(t - 2 * h)) / (12 * h);
}

// Delta_S f = (1 / sqrt g) d_a (sqrt g g^{ab} d_b f), f = u o X, all derivatives by
// fourth-order differences (step h): independent of F, the normal and H.
double parametric_laplace_beltrami(const Param& X, const dlap::Ambient_function& u, double s, double t,
                                   double h = 5e-3) {
  auto flux = [&](double a, double b, int comp) {
    Vector3d Xs, Xt;
    for (int i = 0; i < 3; ++i) {
      Xs[i] = d1([&](double v) { return X(v, b)[i]; }, a, h);
      Xt[i] = d1([&](double v) { return X(a, v)[i]; }, b, h);
    }
    const double E = Xs.dot(Xs), Fm = Xs.dot(Xt), G = Xt.dot(Xt), det = E * G - Fm * Fm;
    const double fs = d1([&](double v) { return u.value(X(v, b)); }, a, h);
    const double ft = d1([&](double v) { return u.value(X(a, v)); }, b, h);
    const double sq = std::sqrt(det);
    // g^{-1} = [[G, -F], [-F, E]] / det
    return comp == 0 ? sq * (G * fs - Fm * ft) / det : sq * (-Fm * fs + E * ft) / det;
  };
  Vector3d Xs, Xt;
  for (int i = 0; i < 3; ++i) {
    Xs[i] = d1([&](double v) { return X(v, t)[i]; }, s, h);
    Xt[i] = d1([&](double v) { return X(s, v)[i]; }, t, h);
  }
  const double sq = std::sqrt(Xs.squaredNorm() * Xt.squaredNorm() - std::pow(Xs.dot(Xt), 2));
  const double div = d1([&](double v) { return flux(v, t, 0); }, s, h) + d1([&](double v) { return flux(s, v, 1); }, t, h);
  return div / sq;
}

TEST(GroundTruth, UnitSphereClosedForms) {
  const dlap::Sphere_shape s;
  const dlap::Coordinate_function z(2);
  const dlap::Square_function x2(0);
  const dlap::Exp_function ex(0);
  const dlap::Formula_function fz("z"), fx2("x^2"), fex("exp(x)");
  double e_formula = 0;
  for (const Vector3d& q : random_points_off_origin(2000, 2.0, 1)) {
    const Vector3d p = s.project(q);
    const double x = p.x();
    EXPECT_NEAR(dlap::laplace_beltrami(s, z, p), -2 * p.z(), 1e-12);
    EXPECT_NEAR(dlap::laplace_beltrami(s, x2, p), 2 - 6 * x * x, 1e-12);
    EXPECT_NEAR(dlap::laplace_beltrami(s, ex, p), std::exp(x) * (1 - 2 * x - x * x), 1e-12);
    EXPECT_EQ(dlap::laplace_beltrami_at_projection(s, ex, q), dlap::laplace_beltrami(s, ex, p));
    e_formula = std::max({e_formula, std::abs(dlap::laplace_beltrami(s, fz, p) + 2 * p.z()),
                          std::abs(dlap::laplace_beltrami(s, fx2, p) - (2 - 6 * x * x)),
                          std::abs(dlap::laplace_beltrami(s, fex, p) - std::exp(x) * (1 - 2 * x - x * x))});
  }
  std::printf("[ accuracy ] unit sphere, formula u (z, x^2, exp(x)): max |Delta_S error| %.2e\n", e_formula);
  EXPECT_LT(e_formula, 1e-9);
}

TEST(GroundTruth, SphereOfRadiusR) {
  const double r = 2.5;
  const Vector3d c(0.5, -1.0, 2.0);
  const dlap::Sphere_shape s(c, r);
  const dlap::Coordinate_function z(2);
  const dlap::Square_function x2(0);
  for (const Vector3d& q : random_points_off_origin(500, 3.0, 2)) {
    const Vector3d p = s.project(c + q);
    const Vector3d n = (p - c) / r;
    EXPECT_NEAR(dlap::laplace_beltrami(s, z, p), -2 * n.z() / r, 1e-12);
    EXPECT_NEAR(dlap::laplace_beltrami(s, x2, p), 2 - 2 * n.x() * n.x() - 4 * p.x() * n.x() / r, 1e-12);
  }
}

TEST(GroundTruth, TorusClosedForms) {
  // x = (R + r cos t) cos f, y = (R + r cos t) sin f, z = r sin t, rho = R + r cos t:
  // Delta_S = u_tt / r^2 - sin t u_t / (r rho) + u_ff / rho^2, hence
  //   Delta_S z   = -sin t (R + 2 r cos t) / (r rho)
  //   Delta_S x^2 = cos^2 f (4 sin^2 t - 2 rho cos t / r) - 2 cos 2f
  const double R = 2.0, r = 0.8;
  const dlap::Torus_shape tor(Vector3d::Zero(), R, r);
  const dlap::Coordinate_function z(2);
  const dlap::Square_function x2(0);
  std::mt19937 gen(3);
  std::uniform_real_distribution<double> u(0, 2 * M_PI);
  for (int i = 0; i < 2000; ++i) {
    const double t = u(gen), f = u(gen), rho = R + r * std::cos(t);
    const Vector3d p(rho * std::cos(f), rho * std::sin(f), r * std::sin(t));
    const double lz = -std::sin(t) * (R + 2 * r * std::cos(t)) / (r * rho);
    const double lx2 = std::pow(std::cos(f), 2) * (4 * std::pow(std::sin(t), 2) - 2 * rho * std::cos(t) / r) -
                       2 * std::cos(2 * f);
    EXPECT_NEAR(dlap::laplace_beltrami(tor, z, p), lz, 1e-12);
    EXPECT_NEAR(dlap::laplace_beltrami(tor, x2, p), lx2, 1e-12);
  }
}

struct Case {
  const char* what;
  const dlap::Implicit_shape* shape;
  Param X;
  double s_lo, s_hi;  // parameter range of s (t in [0, 2 pi))
  double h;           // difference step in the parameters
};

TEST(GroundTruth, AgainstParametricMetric) {
  const dlap::Torus_shape tor(Vector3d(0.3, -0.2, 0.1), 2.0, 0.8);
  const dlap::Ellipsoid_shape ell(Vector3d(0.5, 0.0, -0.5), Vector3d(1.5, 1.0, 0.6));
  const dlap::Goursat_shape gou;
  const Param torus_X = [&](double s, double t) {
    const double rho = 2.0 + 0.8 * std::cos(s);
    return Vector3d(Vector3d(0.3, -0.2, 0.1) + Vector3d(rho * std::cos(t), rho * std::sin(t), 0.8 * std::sin(s)));
  };
  const Param ell_X = [&](double s, double t) {
    return Vector3d(Vector3d(0.5, 0.0, -0.5) +
                    Vector3d(1.5 * std::cos(s) * std::cos(t), 1.0 * std::cos(s) * std::sin(t), 0.6 * std::sin(s)));
  };
  const Param gou_X = [&](double s, double t) {  // star-shaped: bisection on the ray
    const Vector3d d(std::cos(s) * std::cos(t), std::cos(s) * std::sin(t), std::sin(s));
    double lo = 0, hi = 20;
    for (int it = 0; it < 200; ++it) {
      const double mid = 0.5 * (lo + hi);
      if (mid == lo || mid == hi) break;
      (gou.value(mid * d) <= 0 ? lo : hi) = mid;
    }
    return Vector3d(0.5 * (lo + hi) * d);
  };
  // Goursat: size ~10 and exp(x) up to e^9: a smaller step in the angles
  const Case cases[] = {{"torus", &tor, torus_X, 0.0, 2 * M_PI, 5e-3},
                        {"ellipsoid", &ell, ell_X, -1.2, 1.2, 5e-3},
                        {"goursat", &gou, gou_X, -1.2, 1.2, 1e-3}};
  std::vector<std::unique_ptr<dlap::Ambient_function>> fns;
  for (const char* n : {"z", "x2", "ex", "x*y + sin(z)"}) fns.push_back(dlap::make_ambient_function(n));
  std::mt19937 gen(4);
  for (const Case& c : cases) {
    std::uniform_real_distribution<double> us(c.s_lo, c.s_hi), ut(0, 2 * M_PI);
    double max_err = 0, max_val = 0;
    for (int i = 0; i < 60; ++i) {
      const double s = us(gen), t = ut(gen);
      const Vector3d p = c.X(s, t);
      ASSERT_LT(std::abs(c.shape->value(p)), 1e-9 * c.shape->rounding_scale(p)) << c.what;
      for (const auto& u : fns) {
        const double exact = dlap::laplace_beltrami(*c.shape, *u, p);
        const double num = parametric_laplace_beltrami(c.X, *u, s, t, c.h);
        max_err = std::max(max_err, std::abs(exact - num) / std::max(1.0, std::abs(exact)));
        max_val = std::max(max_val, std::abs(exact));
      }
    }
    std::printf("[ metric   ] %-9s: max relative |Delta_S (§4) - Delta_S (parametric metric)| = %.2e (max |Delta_S u| %.2f)\n",
                c.what, max_err, max_val);
    EXPECT_LT(max_err, 1e-6) << c.what;
  }
}

TEST(GroundTruth, EmbeddingGivesMeanCurvatureVector) {
  // Delta_S x = -2 H n for the embedding (METHOD §7): a check of the sign conventions.
  const dlap::Torus_shape tor(Vector3d::Zero(), 2.0, 0.8);
  const dlap::Goursat_shape gou;
  const dlap::Ellipsoid_shape ell(Vector3d::Zero(), Vector3d(1.5, 1.0, 0.6));
  const dlap::Implicit_shape* shapes[] = {&tor, &gou, &ell};
  for (const dlap::Implicit_shape* sh : shapes)
    for (const Vector3d& q : random_points_off_origin(100, 3.0, 5)) {
      const Vector3d p = sh->project(q);
      const Vector3d n = sh->normal(p);
      const double H = sh->mean_curvature(p);
      for (int a = 0; a < 3; ++a)
        EXPECT_NEAR(dlap::laplace_beltrami(*sh, dlap::Coordinate_function(a), p), -2 * H * n[a], 1e-13) << sh->name();
    }
}

TEST(GroundTruth, FormulaShapeAndFunction) {
  const dlap::Formula_shape f("x^2+y^2+z^2-1");
  const dlap::Formula_function u("exp(x)");
  double e = 0;
  for (const Vector3d& q : random_points_off_origin(300, 2.0, 6)) {
    const Vector3d p = q / q.norm();
    const double x = p.x();
    e = std::max(e, std::abs(dlap::laplace_beltrami(f, u, p) - std::exp(x) * (1 - 2 * x - x * x)));
    EXPECT_LT((f.project(q) - p).norm(), 1e-12);
  }
  std::printf("[ accuracy ] formula sphere and formula exp(x): max |Delta_S error| %.2e\n", e);
  EXPECT_LT(e, 1e-9);
}

}  // namespace
