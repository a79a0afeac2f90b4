// Tests of include/dlap/shapes/ambient_functions.h: the built-in functions, the factory, and the
// numerical derivatives and thread safety of Formula_function.
#include <dlap/shapes/ambient_functions.h>
#include <dlap/support/errors.h>

#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <random>
#include <thread>
#include <vector>

namespace {

using dlap::Ambient_function;
using dlap::Formula_function;
using Eigen::Matrix3d;
using Eigen::Vector3d;

std::vector<Vector3d> random_points(int n, double half_width, unsigned seed) {
  std::mt19937 gen(seed);
  std::uniform_real_distribution<double> d(-half_width, half_width);
  std::vector<Vector3d> out;
  for (int i = 0; i < n; ++i) out.emplace_back(d(gen), d(gen), d(gen));
  return out;
}

TEST(AmbientFunctions, BuiltinsAreExact) {
  const Vector3d p(0.3, -1.7, 2.5);
  for (int a = 0; a < 3; ++a) {
    dlap::Coordinate_function c(a);
    dlap::Square_function s(a);
    dlap::Exp_function e(a);
    EXPECT_EQ(c.value(p), p[a]);
    EXPECT_EQ(c.gradient(p), Vector3d::Unit(a));
    EXPECT_EQ(c.hessian(p), Matrix3d::Zero());
    EXPECT_EQ(s.value(p), p[a] * p[a]);
    EXPECT_EQ(s.gradient(p), 2 * p[a] * Vector3d::Unit(a));
    EXPECT_EQ(s.hessian(p)(a, a), 2.0);
    EXPECT_EQ(s.laplacian(p), 2.0);
    EXPECT_EQ(e.value(p), std::exp(p[a]));
    EXPECT_EQ(e.gradient(p)[a], std::exp(p[a]));
    EXPECT_EQ(e.hessian(p)(a, a), std::exp(p[a]));
    EXPECT_EQ(e.hessian(p).sum(), std::exp(p[a]));
  }
  EXPECT_THROW(dlap::Coordinate_function(3), dlap::Input_error);
  EXPECT_THROW(dlap::Square_function(-1), dlap::Input_error);
}

TEST(AmbientFunctions, FactoryNames) {
  const char* names[] = {"x", "y", "z", "x2", "y2", "z2", "ex", "ey", "ez"};
  const Vector3d p(0.5, -0.25, 2.0);
  for (const char* n : names) {
    auto u = dlap::make_ambient_function(n);
    EXPECT_EQ(u->name(), n);
    EXPECT_EQ(dynamic_cast<Formula_function*>(u.get()), nullptr) << n;
  }
  EXPECT_EQ(dlap::make_ambient_function("z")->value(p), 2.0);
  EXPECT_EQ(dlap::make_ambient_function("y2")->value(p), 0.0625);
  EXPECT_EQ(dlap::make_ambient_function("ex")->value(p), std::exp(0.5));
  auto f = dlap::make_ambient_function("x*y+z");
  ASSERT_NE(dynamic_cast<Formula_function*>(f.get()), nullptr);
  EXPECT_EQ(f->value(p), 0.5 * -0.25 + 2.0);
  EXPECT_THROW(dlap::make_ambient_function(""), dlap::Input_error);
  EXPECT_THROW(dlap::make_ambient_function("  "), dlap::Input_error);
  EXPECT_THROW(dlap::make_ambient_function("x+"), dlap::Input_error);
  EXPECT_THROW(dlap::make_ambient_function("foo(x)"), dlap::Input_error);
  EXPECT_THROW(dlap::make_ambient_function("w*x"), dlap::Input_error);
  EXPECT_THROW(dlap::make_ambient_function("(x"), dlap::Input_error);
}

TEST(AmbientFunctions, ParseErrorMessageIsClear) {
  try {
    Formula_function f("x+");
    FAIL() << "no exception";
  } catch (const dlap::Input_error& e) {
    const std::string m = e.what();
    EXPECT_NE(m.find("'x+'"), std::string::npos) << m;
    EXPECT_NE(m.find("does not parse"), std::string::npos) << m;
  }
  EXPECT_THROW(Formula_function("x", 0.0), dlap::Input_error);
  EXPECT_THROW(Formula_function("x", std::nan("")), dlap::Input_error);
}

TEST(AmbientFunctions, FormulaValuesAndConstants) {
  Formula_function f("sin(x) * exp(y) + z^3 - pi");
  const Vector3d p(0.7, -0.2, 1.3);
  EXPECT_NEAR(f.value(p), std::sin(0.7) * std::exp(-0.2) + 1.3 * 1.3 * 1.3 - M_PI, 1e-15);
  Formula_function g("sqrt(x)");
  EXPECT_TRUE(std::isnan(g.value(Vector3d(-1, 0, 0))));  // no exception while evaluating
  Formula_function copy = f;
  EXPECT_EQ(copy.value(p), f.value(p));
  EXPECT_EQ(copy.expression(), f.expression());
}

// Measured accuracy of the numerical derivatives against analytic ones (documented in
// doc/implicit_shapes.md). Errors are relative to max(1, |exact entry|).
struct Analytic {
  const char* expr;
  double (*f)(const Vector3d&);
  Vector3d (*g)(const Vector3d&);
  Matrix3d (*h)(const Vector3d&);
};

TEST(AmbientFunctions, NumericalDerivativeAccuracy) {
  const Analytic cases[] = {
      {"exp(x)*sin(y) + z^3",
       [](const Vector3d& p) { return std::exp(p.x()) * std::sin(p.y()) + p.z() * p.z() * p.z(); },
       [](const Vector3d& p) {
         return Vector3d(std::exp(p.x()) * std::sin(p.y()), std::exp(p.x()) * std::cos(p.y()), 3 * p.z() * p.z());
       },
       [](const Vector3d& p) {
         const double e = std::exp(p.x()), s = std::sin(p.y()), c = std::cos(p.y());
         Matrix3d h;
         h << e * s, e * c, 0, e * c, -e * s, 0, 0, 0, 6 * p.z();
         return h;
       }},
      {"cos(x*y) + y*z^2",
       [](const Vector3d& p) { return std::cos(p.x() * p.y()) + p.y() * p.z() * p.z(); },
       [](const Vector3d& p) {
         const double s = std::sin(p.x() * p.y());
         return Vector3d(-p.y() * s, -p.x() * s + p.z() * p.z(), 2 * p.y() * p.z());
       },
       [](const Vector3d& p) {
         const double s = std::sin(p.x() * p.y()), c = std::cos(p.x() * p.y());
         const double x = p.x(), y = p.y(), z = p.z();
         Matrix3d h;
         h << -y * y * c, -s - x * y * c, 0, -s - x * y * c, -x * x * c, 2 * z, 0, 2 * z, 2 * y;
         return h;
       }},
      {"1/(1+x^2+y^2+z^2)",
       [](const Vector3d& p) { return 1 / (1 + p.squaredNorm()); },
       [](const Vector3d& p) {
         const double q = 1 + p.squaredNorm();
         return Vector3d(-2 * p / (q * q));
       },
       [](const Vector3d& p) {
         const double q = 1 + p.squaredNorm();
         return Matrix3d(8 * p * p.transpose() / (q * q * q) - 2 * Matrix3d::Identity() / (q * q));
       }},
  };
  for (const auto& c : cases) {
    Formula_function f(c.expr);
    double eg = 0, eh = 0;
    for (const Vector3d& p : random_points(500, 2.0, 7)) {
      EXPECT_NEAR(f.value(p), c.f(p), 1e-14 * std::max(1.0, std::abs(c.f(p))));
      const Vector3d g = f.gradient(p), ge = c.g(p);
      const Matrix3d h = f.hessian(p), he = c.h(p);
      for (int i = 0; i < 3; ++i) {
        eg = std::max(eg, std::abs(g[i] - ge[i]) / std::max(1.0, std::abs(ge[i])));
        for (int j = 0; j < 3; ++j) eh = std::max(eh, std::abs(h(i, j) - he(i, j)) / std::max(1.0, std::abs(he(i, j))));
      }
      double v;
      Vector3d g2;
      Matrix3d h2;
      f.value_gradient_hessian(p, v, g2, h2);
      EXPECT_EQ(v, f.value(p));
      EXPECT_EQ(g2, g);
      EXPECT_EQ(h2, h);
      EXPECT_LT((f.rough_gradient(p) - ge).norm(), 1e-5 * std::max(1.0, ge.norm()));
    }
    std::printf("[ accuracy ] %-22s gradient %.2e  Hessian %.2e (max relative error, 500 points in [-2,2]^3)\n", c.expr,
                eg, eh);
    EXPECT_LT(eg, 1e-12) << c.expr;
    EXPECT_LT(eh, 5e-10) << c.expr;
  }
}

TEST(AmbientFunctions, FormulaIsThreadSafe) {
  Formula_function f("exp(x)*sin(y*z) + x^4 - y/(2+cos(z))");
  const auto pts = random_points(400, 1.5, 11);
  std::vector<double> v0;
  std::vector<Vector3d> g0;
  std::vector<Matrix3d> h0;
  for (const auto& p : pts) {
    v0.push_back(f.value(p));
    g0.push_back(f.gradient(p));
    h0.push_back(f.hessian(p));
  }
  const int n_threads = 4;
  std::vector<int> mismatches(n_threads, 0);
  std::vector<std::thread> threads;
  for (int t = 0; t < n_threads; ++t)
    threads.emplace_back([&, t] {
      // each thread also uses a formula of its own, interleaved, to exercise the cache
      Formula_function own("x + " + std::to_string(t));
      for (int rep = 0; rep < 5; ++rep)
        for (std::size_t i = 0; i < pts.size(); ++i) {
          const std::size_t k = (i * 7 + t * 13) % pts.size();
          if (f.value(pts[k]) != v0[k] || f.gradient(pts[k]) != g0[k] || f.hessian(pts[k]) != h0[k]) ++mismatches[t];
          if (own.value(pts[k]) != pts[k].x() + t) ++mismatches[t];
        }
    });
  for (auto& th : threads) th.join();
  for (int t = 0; t < n_threads; ++t) EXPECT_EQ(mismatches[t], 0) << "thread " << t;
}

TEST(AmbientFunctions, ManyFormulasInOneThread) {
  // Destroyed formulas must never be confused with new ones (the cache is keyed by id).
  for (int i = 0; i < 300; ++i) {
    Formula_function f("x*" + std::to_string(i));
    EXPECT_EQ(f.value(Vector3d(2, 0, 0)), 2.0 * i);
  }
}

}  // namespace
