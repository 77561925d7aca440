// Seeded randomness: one independent stream per purpose, identical across runs and copies.
#include <catch2/catch.hpp>

#include <cmath>

#include "bfsim/core/random.hpp"

using namespace bfsim;

TEST_CASE("the same seed gives the same numbers; another seed, others", "[random]") {
  RandomStreams a(7), b(7), c(8);
  for (int k = 0; k < 100; ++k) {
    const double x = a.uniform(Stream::sensor_noise);
    CHECK(x == b.uniform(Stream::sensor_noise));
    CHECK(x != c.uniform(Stream::sensor_noise));
  }
  // Pinned: the derivation (splitmix64 of seed and purpose, std::mt19937_64, 53-bit doubles)
  // is bfsim's, so these numbers are the same on every machine and standard library.
  RandomStreams z(0);
  CHECK(z.uniform(Stream::sensor_noise) == 0.48207114651429983);
  CHECK(z.uniform(Stream::disturbance) == 0.21223947779266339);
  CHECK(splitmix64(0) == 0xe220a8397b1dcdafULL);  // the published splitmix64 test value
}

TEST_CASE("streams are independent: drawing from one never shifts another", "[random]") {
  RandomStreams quiet(3), busy(3);
  for (int k = 0; k < 1000; ++k) (void)busy.normal(Stream::sensor_noise);  // extra draws elsewhere
  for (int k = 0; k < 100; ++k) {
    CHECK(quiet.uniform(Stream::disturbance) == busy.uniform(Stream::disturbance));
    CHECK(quiet.uniform(Stream::sensor_dropout) == busy.uniform(Stream::sensor_dropout));
  }
  // Distinct purposes give distinct sequences from one seed.
  RandomStreams s(3);
  CHECK(s.uniform(Stream::sensor_noise) != s.uniform(Stream::disturbance));
}

TEST_CASE("uniform and normal draws have the right moments", "[random]") {
  RandomStreams r(42);
  const int n = 200000;
  double su = 0, su2 = 0, sn = 0, sn2 = 0, sn4 = 0;
  int outside = 0;
  for (int k = 0; k < n; ++k) {
    const double u = r.uniform(Stream::user);
    outside += !(u >= 0.0 && u < 1.0);
    su += u;
    su2 += u * u;
    const double g = r.normal(Stream::user);
    sn += g;
    sn2 += g * g;
    sn4 += g * g * g * g;
  }
  CHECK(outside == 0);
  // Means within ~5 standard errors.
  CHECK(std::abs(su / n - 0.5) < 5 * std::sqrt(1.0 / 12 / n));
  CHECK(std::abs(su2 / n - 1.0 / 3) < 0.005);
  CHECK(std::abs(sn / n) < 5 / std::sqrt(double(n)));
  CHECK(std::abs(sn2 / n - 1) < 5 * std::sqrt(2.0 / n));
  CHECK(std::abs(sn4 / n - 3) < 0.1);  // the kurtosis of a normal
}

TEST_CASE("copies of the streams continue identically (a State snapshot)", "[random]") {
  RandomStreams a(9);
  for (int k = 0; k < 17; ++k) (void)a.normal(Stream::sensor_noise);
  RandomStreams b = a;
  CHECK(a == b);
  for (int k = 0; k < 50; ++k) CHECK(a.normal(Stream::sensor_noise) == b.normal(Stream::sensor_noise));
}
