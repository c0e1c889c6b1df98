// Ipopt's vector kernels that the reference BLAS makes slow: the index of the largest magnitude
// (every norm Ipopt's convergence test and line search take), the copy and the scalar fill,
// y += alpha x and x = alpha x. libipopt calls these wrappers through its PLT, as it does its
// clocks (ipopt_clock.cpp), so these definitions in the program take their place. Each returns
// exactly what Ipopt's wrapper over the reference BLAS returns (IpBlas.cpp, BLAS 3.11): the same
// index on ties and NaNs, the same bits (an element-wise product and sum, never fused: the project
// builds for baseline x86-64), so a solve takes the same iterations to the same digits
// (docs/decisions.md, "Ipopt's vector kernels").
#include <IpBlas.hpp>

#include <algorithm>
#include <cmath>
#include <cstring>

#if defined(__SSE2__)
#include <emmintrin.h>
#endif

namespace Ipopt {
namespace {

// BLAS's first element of a vector of n at stride inc (inc < 0 runs from its far end).
const Number* first(const Number* x, Index n, Index inc) {
  return inc >= 0 ? x : x + static_cast<std::ptrdiff_t>(n - 1) * -inc;
}
Number* first(Number* x, Index n, Index inc) {
  return inc >= 0 ? x : x + static_cast<std::ptrdiff_t>(n - 1) * -inc;
}

// The largest |x[i]| over 0 < i < n, at least m, skipping NaNs (m is not one).
Number max_magnitude(Index n, const Number* x, Number m) {
  Index i = 1;
#if defined(__SSE2__)
  if (n >= 9) {
    const __m128d sign = _mm_set1_pd(-0.0);
    __m128d a = _mm_set1_pd(m), b = a;
    // maxpd(v, a) is v where v > a, else a: a NaN in v leaves a as it was.
    for (; i + 4 <= n; i += 4) {
      a = _mm_max_pd(_mm_andnot_pd(sign, _mm_loadu_pd(x + i)), a);
      b = _mm_max_pd(_mm_andnot_pd(sign, _mm_loadu_pd(x + i + 2)), b);
    }
    a = _mm_max_pd(a, b);
    double lanes[2];
    _mm_storeu_pd(lanes, a);
    m = std::max(lanes[0], lanes[1]);
  }
#endif
  for (; i < n; ++i)
    if (std::abs(x[i]) > m) m = std::abs(x[i]);
  return m;
}

}  // namespace

// BLAS's IDAMAX: the 1-based index of the first element of largest magnitude, NaNs skipped
// after the first element (a NaN there is the answer), 0 for no elements or inc <= 0.
Index IpBlasIdamax(Index size, const Number* x, Index incX) {
  if (size < 1 || incX <= 0) return 0;
  if (size == 1) return 1;
  if (incX != 1) {
    Index best = 1;
    Number m = std::abs(x[0]);
    for (Index i = 1; i < size; ++i)
      if (std::abs(x[static_cast<std::ptrdiff_t>(i) * incX]) > m) {
        best = i + 1;
        m = std::abs(x[static_cast<std::ptrdiff_t>(i) * incX]);
      }
    return best;
  }
  const Number m0 = std::abs(x[0]);
  if (std::isnan(m0)) return 1;
  const Number m = max_magnitude(size, x, m0);
  for (Index i = 0; i < size; ++i)
    if (std::abs(x[i]) == m) return i + 1;
  return 1;  // not reached: m is one of the magnitudes
}

// Ipopt's copy: BLAS's DCOPY for incX > 0, else x[0] into every element of y.
void IpBlasDcopy(Index size, const Number* x, Index incX, Number* y, Index incY) {
  if (size <= 0) return;
  if (incX > 0) {
    if (incX == 1 && incY == 1) {
      std::memmove(y, x, static_cast<std::size_t>(size) * sizeof(Number));
      return;
    }
    Number* to = first(y, size, incY);
    for (Index i = 0; i < size; ++i)
      to[static_cast<std::ptrdiff_t>(i) * incY] = x[static_cast<std::ptrdiff_t>(i) * incX];
    return;
  }
  if (incY == 1) {
    std::fill_n(y, size, *x);
    return;
  }
  for (Index i = 0; i < size; ++i) y[static_cast<std::ptrdiff_t>(i) * incY] = *x;
}

// Ipopt's y += alpha x: BLAS's DAXPY for incX > 0 (nothing when alpha is 0), else alpha x[0]
// added to every element of y.
void IpBlasDaxpy(Index size, Number alpha, const Number* x, Index incX, Number* y, Index incY) {
  if (size <= 0) return;
  if (incX > 0) {
    if (alpha == 0.0) return;
    if (incX == 1 && incY == 1) {
      for (Index i = 0; i < size; ++i) y[i] = y[i] + alpha * x[i];
      return;
    }
    const Number* from = first(x, size, incX);
    Number* to = first(y, size, incY);
    for (Index i = 0; i < size; ++i)
      to[static_cast<std::ptrdiff_t>(i) * incY] =
          to[static_cast<std::ptrdiff_t>(i) * incY] +
          alpha * from[static_cast<std::ptrdiff_t>(i) * incX];
    return;
  }
  const Number ax = alpha * *x;
  if (incY == 1) {
    for (Index i = 0; i < size; ++i) y[i] = y[i] + ax;
    return;
  }
  for (Index i = 0; i < size; ++i)
    y[static_cast<std::ptrdiff_t>(i) * incY] = y[static_cast<std::ptrdiff_t>(i) * incY] + ax;
}

// BLAS's DSCAL: x = alpha x, nothing for alpha 1 (BLAS 3.11 returns before the loop).
void IpBlasDscal(Index size, Number alpha, Number* x, Index incX) {
  if (size <= 0 || incX <= 0 || alpha == 1.0) return;
  if (incX == 1) {
    for (Index i = 0; i < size; ++i) x[i] = alpha * x[i];
    return;
  }
  for (Index i = 0; i < size; ++i)
    x[static_cast<std::ptrdiff_t>(i) * incX] = alpha * x[static_cast<std::ptrdiff_t>(i) * incX];
}

}  // namespace Ipopt
