// Formulas: Formula_function and Formula_shape, evaluated with muParser (a private
// dependency: no muParser header is visible from include/dlap).
//
// Thread safety: a mu::Parser must not be evaluated from two threads at once, so each
// thread keeps its own parsers in a thread-local cache keyed by the formula's unique id;
// entries of destroyed formulas are dropped when a new one is added.
//
// Derivatives: central differences on steps s, s/2, s/4 along each axis (and the
// 4-point stencil for mixed partials), extrapolated twice by Richardson (the error
// expansions are in even powers of s, so the result is O(s^6)).
#include <dlap/shapes/ambient_functions.h>
#include <dlap/support/errors.h>
#include <dlap/shapes/implicit_shapes.h>

#include <muParser.h>

#include <algorithm>
#include <array>
#include <atomic>
#include <cmath>
#include <cstdint>
#include <limits>
#include <sstream>
#include <vector>

namespace dlap {

struct Formula_function::Impl {
  std::string expression;
  double length_scale = 1.0;
  std::uint64_t id = 0;
};

namespace {

std::atomic<std::uint64_t> next_formula_id{1};

struct Thread_parser {
  std::uint64_t id = 0;
  std::weak_ptr<const Formula_function::Impl> owner;
  double x = 0.0, y = 0.0, z = 0.0;
  mu::Parser parser;

  double operator()(double px, double py, double pz) {
    x = px;
    y = py;
    z = pz;
    try {
      return parser.Eval();
    } catch (const mu::Parser::exception_type&) {
      return std::numeric_limits<double>::quiet_NaN();
    }
  }
  double operator()(const Eigen::Vector3d& p) { return (*this)(p.x(), p.y(), p.z()); }
};

// Builds a parser for `expression` bound to the variables of `tp`, and evaluates it once
// so that syntax errors surface here. Throws mu::Parser::exception_type.
void setup_parser(Thread_parser& tp, const std::string& expression) {
  tp.parser.DefineVar("x", &tp.x);
  tp.parser.DefineVar("y", &tp.y);
  tp.parser.DefineVar("z", &tp.z);
  tp.parser.DefineConst("pi", 3.14159265358979323846);
  tp.parser.SetExpr(expression);
  tp.parser.Eval();
}

Thread_parser& parser_for(const std::shared_ptr<const Formula_function::Impl>& impl) {
  thread_local std::vector<std::unique_ptr<Thread_parser>> cache;
  thread_local Thread_parser* last = nullptr;
  if (last != nullptr && last->id == impl->id) return *last;
  for (auto& e : cache)
    if (e->id == impl->id) {
      last = e.get();
      return *e;
    }
  cache.erase(std::remove_if(cache.begin(), cache.end(), [](const auto& e) { return e->owner.expired(); }),
              cache.end());
  auto tp = std::make_unique<Thread_parser>();
  tp->id = impl->id;
  tp->owner = impl;
  try {
    setup_parser(*tp, impl->expression);
  } catch (const mu::Parser::exception_type& e) {  // cannot happen: it parsed in the constructor
    throw Input_error("formula '" + impl->expression + "': " + e.GetMsg());
  }
  cache.push_back(std::move(tp));
  last = cache.back().get();
  return *last;
}

// Base difference step along each axis: 2^-6 max(l, |p_i| / 16), rounded down to a power
// of 2 (so that p_i +- s is usually exact). The factor 2^-6 balances the O(s^6) truncation
// against rounding (eps / s^2 for the Hessian); see doc/implicit_shapes.md.
Eigen::Vector3d base_steps(const Eigen::Vector3d& p, double l) {
  Eigen::Vector3d s;
  for (int i = 0; i < 3; ++i) {
    const double v = 0.015625 * std::max(l, 0.0625 * std::abs(p[i]));
    s[i] = std::ldexp(1.0, std::ilogb(v));
  }
  return s;
}

// Two Richardson steps on values at s, s/2, s/4 with an error expansion in s^2, s^4, ...
double richardson(double d0, double d1, double d2) {
  const double a = (4.0 * d1 - d0) / 3.0, b = (4.0 * d2 - d1) / 3.0;
  return (16.0 * b - a) / 15.0;
}

void numerical_derivatives(Thread_parser& f, const Eigen::Vector3d& p, double l, double& value,
                           Eigen::Vector3d* gradient, Eigen::Matrix3d* hessian) {
  value = f(p);
  const Eigen::Vector3d s = base_steps(p, l);
  std::array<std::array<double, 3>, 3> fp{}, fm{};  // f(p + s_i/2^k e_i), f(p - s_i/2^k e_i)
  for (int i = 0; i < 3; ++i)
    for (int k = 0; k < 3; ++k) {
      const double h = std::ldexp(s[i], -k);
      Eigen::Vector3d q = p;
      q[i] = p[i] + h;
      fp[i][k] = f(q);
      q[i] = p[i] - h;
      fm[i][k] = f(q);
    }
  if (gradient != nullptr)
    for (int i = 0; i < 3; ++i) {
      std::array<double, 3> d{};
      for (int k = 0; k < 3; ++k) d[k] = (fp[i][k] - fm[i][k]) / (2.0 * std::ldexp(s[i], -k));
      (*gradient)[i] = richardson(d[0], d[1], d[2]);
    }
  if (hessian != nullptr) {
    for (int i = 0; i < 3; ++i) {
      std::array<double, 3> d{};
      for (int k = 0; k < 3; ++k) {
        const double h = std::ldexp(s[i], -k);
        d[k] = (fp[i][k] - 2.0 * value + fm[i][k]) / (h * h);
      }
      (*hessian)(i, i) = richardson(d[0], d[1], d[2]);
    }
    for (int i = 0; i < 3; ++i)
      for (int j = i + 1; j < 3; ++j) {
        std::array<double, 3> d{};
        for (int k = 0; k < 3; ++k) {
          const double hi = std::ldexp(s[i], -k), hj = std::ldexp(s[j], -k);
          Eigen::Vector3d q = p;
          q[i] = p[i] + hi;
          q[j] = p[j] + hj;
          const double fpp = f(q);
          q[j] = p[j] - hj;
          const double fpm = f(q);
          q[i] = p[i] - hi;
          const double fmm = f(q);
          q[j] = p[j] + hj;
          const double fmp = f(q);
          d[k] = ((fpp - fpm) - (fmp - fmm)) / (4.0 * hi * hj);
        }
        (*hessian)(i, j) = (*hessian)(j, i) = richardson(d[0], d[1], d[2]);
      }
  }
}

std::string format_point(const Eigen::Vector3d& p) {
  std::ostringstream os;
  os.precision(17);
  os << "(" << p.x() << ", " << p.y() << ", " << p.z() << ")";
  return os.str();
}

}  // namespace

// ------------------------------------------------------------------------ Formula_function

Formula_function::Formula_function(std::string expression, double length_scale) {
  if (!(length_scale > 0.0) || !std::isfinite(length_scale))
    throw Input_error("formula '" + expression + "': the length scale must be a positive finite number");
  if (expression.find_first_not_of(" \t\n\r") == std::string::npos) throw Input_error("formula: empty expression");
  {  // parse once here, so that errors are reported by the constructor
    Thread_parser tp;
    try {
      setup_parser(tp, expression);
    } catch (const mu::Parser::exception_type& e) {
      throw Input_error("formula '" + expression + "' does not parse: " + e.GetMsg() +
                        " (variables x, y, z; functions sin, cos, tan, exp, log, sqrt, abs, ...; power ^)");
    }
    // muParser accepts "a, b" (several results; Eval returns the last) and "x = ..." (an
    // assignment to a variable): neither is a function of x, y, z, and "x^2 - 1,5" (a decimal
    // comma) would silently become the constant 5.
    if (tp.parser.GetNumResults() != 1)
      throw Input_error("formula '" + expression + "' has " + std::to_string(tp.parser.GetNumResults()) +
                        " comma-separated results: give one expression (and a '.' as decimal separator)");
    for (std::size_t i = 0; i < expression.size(); ++i) {
      if (expression[i] != '=') continue;
      const char before = i > 0 ? expression[i - 1] : ' ', after = i + 1 < expression.size() ? expression[i + 1] : ' ';
      const bool comparison = after == '=' || before == '=' || before == '<' || before == '>' || before == '!';
      if (!comparison)
        throw Input_error("formula '" + expression + "' assigns to a variable ('=' at position " + std::to_string(i) +
                          "); use '==' to compare");
    }
  }
  auto impl = std::make_shared<Impl>();
  impl->expression = std::move(expression);
  impl->length_scale = length_scale;
  impl->id = next_formula_id.fetch_add(1);
  impl_ = std::move(impl);
}

Formula_function::~Formula_function() = default;
Formula_function::Formula_function(const Formula_function&) = default;
Formula_function& Formula_function::operator=(const Formula_function&) = default;

std::string Formula_function::name() const { return impl_->expression; }
const std::string& Formula_function::expression() const { return impl_->expression; }
double Formula_function::length_scale() const { return impl_->length_scale; }

double Formula_function::value(const Eigen::Vector3d& p) const { return parser_for(impl_)(p); }

Eigen::Vector3d Formula_function::gradient(const Eigen::Vector3d& p) const {
  double v;
  Eigen::Vector3d g;
  numerical_derivatives(parser_for(impl_), p, impl_->length_scale, v, &g, nullptr);
  return g;
}

Eigen::Matrix3d Formula_function::hessian(const Eigen::Vector3d& p) const {
  double v;
  Eigen::Matrix3d h;
  numerical_derivatives(parser_for(impl_), p, impl_->length_scale, v, nullptr, &h);
  return h;
}

void Formula_function::value_gradient_hessian(const Eigen::Vector3d& p, double& value, Eigen::Vector3d& gradient,
                                              Eigen::Matrix3d& hessian) const {
  numerical_derivatives(parser_for(impl_), p, impl_->length_scale, value, &gradient, &hessian);
}

Eigen::Vector3d Formula_function::rough_gradient(const Eigen::Vector3d& p) const {
  Thread_parser& f = parser_for(impl_);
  const double v = f(p);
  Eigen::Vector3d g;
  for (int i = 0; i < 3; ++i) {
    Eigen::Vector3d q = p;
    const double h = 1e-7 * std::max(impl_->length_scale, std::abs(p[i]));
    q[i] = p[i] + h;
    g[i] = (f(q) - v) / (q[i] - p[i]);
  }
  return g;
}

// ------------------------------------------------------------------------ Formula_shape

namespace {

struct Box_samples {
  bool any_inside = false;
  bool boundary_positive = true;
  Bounding_box inside;  // bounding box of the samples with F <= 0
};

constexpr int grid_n = 64;  // intervals per axis of the sampling grid

// Samples F on the (grid_n + 1)^3 grid of `box`. Throws Input_error at a non-finite value.
Box_samples sample_box(const Formula_function& f, const Bounding_box& box) {
  Box_samples out;
  out.inside.min = Eigen::Vector3d::Constant(std::numeric_limits<double>::infinity());
  out.inside.max = -out.inside.min;
  const Eigen::Vector3d step = box.extent() / grid_n;
  for (int i = 0; i <= grid_n; ++i)
    for (int j = 0; j <= grid_n; ++j)
      for (int k = 0; k <= grid_n; ++k) {
        Eigen::Vector3d p;
        p.x() = i == grid_n ? box.max.x() : box.min.x() + i * step.x();
        p.y() = j == grid_n ? box.max.y() : box.min.y() + j * step.y();
        p.z() = k == grid_n ? box.max.z() : box.min.z() + k * step.z();
        const double v = f.value(p);
        if (!std::isfinite(v))
          throw Input_error("formula '" + f.expression() + "': F is not finite (" + std::to_string(v) + ") at " +
                            format_point(p));
        const bool on_boundary = i == 0 || j == 0 || k == 0 || i == grid_n || j == grid_n || k == grid_n;
        if (v <= 0.0) {
          out.any_inside = true;
          out.inside.min = out.inside.min.cwiseMin(p);
          out.inside.max = out.inside.max.cwiseMax(p);
          if (on_boundary) out.boundary_positive = false;
        }
      }
  return out;
}

Bounding_box intersect(const Bounding_box& a, const Bounding_box& b) {
  return {a.min.cwiseMax(b.min), a.max.cwiseMin(b.max)};
}

Bounding_box search_box(const Formula_function& f) {
  Bounding_box box;
  Box_samples samples;
  bool found = false, any_inside = false;
  for (int k = 0; k <= 20 && !found; ++k) {
    const double s = std::ldexp(1.0, k);
    box = {Eigen::Vector3d::Constant(-s), Eigen::Vector3d::Constant(s)};
    samples = sample_box(f, box);
    any_inside = any_inside || samples.any_inside;
    found = samples.any_inside && samples.boundary_positive;
  }
  if (!found) {
    if (!any_inside)
      throw Input_error("formula '" + f.expression() +
                        "': the shape is empty (no sample with F <= 0 in [-2^20, 2^20]^3); give a bounding box if it "
                        "is thinner than the sampling grid");
    throw Input_error("formula '" + f.expression() +
                      "': no bounding box found (F <= 0 somewhere on the boundary of every box [-s, s]^3, s <= "
                      "2^20): the shape seems unbounded; give a bounding box");
  }
  // Shrink twice to the inside samples plus one grid step, then grow until F > 0 on
  // the sampled boundary (the box found above has that property, so this terminates).
  for (int pass = 0; pass < 2; ++pass) {
    const Eigen::Vector3d step = box.extent() / grid_n;
    const Bounding_box shrunk = intersect({samples.inside.min - step, samples.inside.max + step}, box);
    const Box_samples s2 = sample_box(f, shrunk);
    if (!s2.any_inside) break;
    box = shrunk;
    samples = s2;
  }
  for (int grow = 0; grow < 4 * grid_n && !samples.boundary_positive; ++grow) {
    const Eigen::Vector3d step = box.extent() / grid_n;
    box = {box.min - step, box.max + step};
    samples = sample_box(f, box);
  }
  if (!samples.boundary_positive)
    throw Input_error("formula '" + f.expression() + "': no bounding box found; give one");
  return box;
}

}  // namespace

Formula_shape::Formula_shape(std::string expression, std::optional<Bounding_box> box) : f_(expression) {
  if (box) {
    if (!box->is_valid() || !(box->extent().array() > 0.0).all())
      throw Input_error("formula '" + expression + "': the bounding box must be finite with min < max");
    const Box_samples s = sample_box(f_, *box);
    if (!s.any_inside)
      throw Input_error("formula '" + expression +
                        "': the shape is empty in the given bounding box (no sample with F <= 0 on a 65^3 grid)");
    box_ = *box;
  } else {
    box_ = search_box(f_);
  }
  // Difference steps scale with the shape: half the smallest side of the box.
  f_ = Formula_function(f_.expression(), 0.5 * box_.extent().minCoeff());
}

std::string Formula_shape::name() const { return "formula:" + f_.expression(); }
double Formula_shape::value(const Eigen::Vector3d& p) const { return f_.value(p); }
Eigen::Vector3d Formula_shape::gradient(const Eigen::Vector3d& p) const { return f_.gradient(p); }
Eigen::Matrix3d Formula_shape::hessian(const Eigen::Vector3d& p) const { return f_.hessian(p); }

double Formula_shape::rounding_scale(const Eigen::Vector3d& p) const {
  return std::abs(f_.value(p)) + f_.rough_gradient(p).norm() * (p.norm() + 1.0);
}

}  // namespace dlap
