#include "dlap/shapes/ground_truth.h"

#include <algorithm>
#include <cmath>

namespace dlap {

int unit_sphere_eigenvalue_degree(int index) {
  int l = 0;
  while ((l + 1) * (l + 1) <= index) ++l;
  return l;
}

double unit_sphere_gaussian_kernel_eigenvalue(int l, double t) {
  auto legendre = [l](double s) {
    double a = 1.0, b = s;
    if (l == 0) return 1.0;
    for (int k = 2; k <= l; ++k) {
      const double c = ((2.0 * k - 1.0) * s * b - (k - 1.0) * a) / k;
      a = b, b = c;
    }
    return b;
  };
  const double upper = std::min(1.0 / t, 60.0);  // e^-60: below double precision of the result
  const int intervals = 4000;                     // Simpson, even
  const double du = upper / intervals;
  double sum = 0.0;
  for (int i = 0; i <= intervals; ++i) {
    const double u = i * du, w = (i == 0 || i == intervals) ? 1.0 : (i % 2 ? 4.0 : 2.0);
    sum += w * std::exp(-u) * (legendre(1.0 - 2.0 * t * u) - 1.0);
  }
  return sum * du / 3.0 / t;
}

}  // namespace dlap
