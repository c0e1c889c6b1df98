// ipopt_blas.cpp's replacements for Ipopt's BLAS wrappers against the reference BLAS they
// replace: the same index, the same bits, on ties, NaNs, infinities, strides and every length
// about the vector loop's bounds.
#include <IpBlas.hpp>
#include <catch2/catch.hpp>

#include <cmath>
#include <cstdint>
#include <cstring>
#include <limits>
#include <vector>

extern "C" {
int idamax_(const int* n, const double* x, const int* inc);
void dcopy_(const int* n, const double* x, const int* incx, double* y, const int* incy);
void daxpy_(const int* n, const double* a, const double* x, const int* incx, double* y,
            const int* incy);
void dscal_(const int* n, const double* a, double* x, const int* incx);
}

namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();
constexpr double kInf = std::numeric_limits<double>::infinity();

// A vector of n values in [-4, 4] on a coarse grid (many ties in magnitude), from seed.
std::vector<double> values(int n, std::uint32_t seed) {
  std::vector<double> v(static_cast<std::size_t>(n));
  for (double& x : v) {
    seed = seed * 1664525u + 1013904223u;
    x = static_cast<double>(static_cast<int>(seed >> 24) % 17 - 8) / 2.0;
  }
  return v;
}

bool same_bits(const std::vector<double>& a, const std::vector<double>& b) {
  // memcmp is not given the null data() of an empty vector.
  return a.size() == b.size() &&
         (a.empty() || std::memcmp(a.data(), b.data(), a.size() * sizeof(double)) == 0);
}

}  // namespace

TEST_CASE("idamax is the reference BLAS's on ties, NaNs, infinities and strides") {
  for (int n = 0; n <= 40; ++n)
    for (std::uint32_t seed = 1; seed <= 20; ++seed) {
      std::vector<double> v = values(n, seed);
      if (n > 0 && seed % 5 == 1) v[seed % static_cast<std::uint32_t>(n)] = kNaN;
      if (n > 0 && seed % 5 == 2) v[0] = kNaN;
      if (n > 2 && seed % 5 == 3) v[static_cast<std::size_t>(n) - 2] = -kInf;
      if (seed % 5 == 4) std::fill(v.begin(), v.end(), kNaN);
      for (int inc : {1, 2, 0, -1}) {
        INFO("n " << n << " seed " << seed << " inc " << inc);
        const int len = inc > 1 ? n / inc : n;
        CHECK(Ipopt::IpBlasIdamax(len, v.data(), inc) == idamax_(&len, v.data(), &inc));
      }
    }
}

TEST_CASE("copy, axpy and scal are the reference BLAS's, bit for bit") {
  for (int n = 0; n <= 24; ++n)
    for (std::uint32_t seed = 1; seed <= 6; ++seed) {
      INFO("n " << n << " seed " << seed);
      std::vector<double> x = values(n, seed), y = values(n, seed + 100);
      if (n > 1) x[1] = kInf;  // 0 * inf: an alpha of 0 must leave y as the BLAS does
      for (const double a : {0.0, 1.5, -0.3}) {
        std::vector<double> ours = y, ref = y;
        const int one = 1;
        Ipopt::IpBlasDaxpy(n, a, x.data(), 1, ours.data(), 1);
        daxpy_(&n, &a, x.data(), &one, ref.data(), &one);
        CHECK(same_bits(ours, ref));
        // incX 0: Ipopt's wrapper adds a x[0] to every element itself.
        ours = ref = y;
        Ipopt::IpBlasDaxpy(n, a, x.data(), 0, ours.data(), 1);
        for (double& r : ref) r += a * x[0];
        if (n > 0) CHECK(same_bits(ours, ref));
      }
      for (const double a : {1.0, 0.0, -2.5, kNaN})
        for (int inc : {1, 2}) {
          std::vector<double> ours = x, ref = x;
          const int len = n / inc;
          Ipopt::IpBlasDscal(len, a, ours.data(), inc);
          dscal_(&len, &a, ref.data(), &inc);
          CHECK(same_bits(ours, ref));
        }
      std::vector<double> ours(y), ref(y);
      const int one = 1, two = 2, half = n / 2;
      Ipopt::IpBlasDcopy(n, x.data(), 1, ours.data(), 1);
      dcopy_(&n, x.data(), &one, ref.data(), &one);
      CHECK(same_bits(ours, ref));
      Ipopt::IpBlasDcopy(half, x.data(), 2, ours.data(), 1);
      dcopy_(&half, x.data(), &two, ref.data(), &one);
      CHECK(same_bits(ours, ref));
      if (n > 0) {
        Ipopt::IpBlasDcopy(n, x.data() + 1 % n, 0, ours.data(), 1);  // fill
        for (double& r : ref) r = x[1 % static_cast<std::size_t>(n)];
        CHECK(same_bits(ours, ref));
      }
    }
}
