// Bearing noise statistics: von Mises on the circle and von Mises-Fisher on the sphere, 10^5 draws.
#include <catch2/catch.hpp>

#include <algorithm>
#include <cmath>

#include "bfsim/sensing/noise.hpp"

using namespace bfsim;

TEST_CASE("von Mises angles: mean cosine I1(k)/I0(k) within 0.5 %, symmetric", "[noise]") {
  for (double kappa : {0.5, 2.0, 10.0, 100.0, 600.0}) {
    RandomStreams rng(1);
    const int n = 100000;
    double c = 0, s = 0;
    for (int k = 0; k < n; ++k) {
      const double a = sample_von_mises(kappa, rng, Stream::sensor_noise);
      c += std::cos(a);
      s += std::sin(a);
    }
    const double expected = std::cyl_bessel_i(1.0, kappa) / std::cyl_bessel_i(0.0, kappa);
    INFO("kappa = " << kappa);
    // 0.5 % of the mean, except where that is below the Monte-Carlo standard error of 10^5 draws
    // (kappa = 0.5: the mean cosine is 0.24 with a spread of 0.7): there 5 standard errors.
    CHECK(std::abs(c / n - expected) <= std::max(0.005 * expected, 5 * 0.71 / std::sqrt(double(n))));
    CHECK(std::abs(s / n) < 5 / std::sqrt(double(n)));  // no bias to either side
  }
}

TEST_CASE("von Mises-Fisher on S^2: mean cosine coth(k) - 1/k within 0.5 %, no azimuth bias", "[noise]") {
  for (double kappa : {1.0, 5.0, 50.0, 5000.0}) {
    RandomStreams rng(2);
    const Vec3 mu = Vec3(1, 2, -0.5).normalized();
    const int n = 100000;
    double c = 0;
    Vec3 perp = Vec3::Zero();
    int not_unit = 0;
    for (int k = 0; k < n; ++k) {
      const Vec3 v = sample_vmf3(mu, kappa, rng, Stream::sensor_noise);
      not_unit += !(std::abs(v.norm() - 1) < 1e-12);
      c += v.dot(mu);
      perp += v - v.dot(mu) * mu;
    }
    CHECK(not_unit == 0);
    const double expected = 1 / std::tanh(kappa) - 1 / kappa;
    INFO("kappa = " << kappa);
    CHECK(std::abs(c / n - expected) <= 0.005 * expected);
    CHECK((perp / n).norm() < 0.01);
  }
}
