// The symmetric half's product (src/formation/symmetric_product.*): Eigen's row-major product bit
// for bit on the matrices the Lanczos solves take, and refused for matrices it cannot stand for.
#include <catch2/catch.hpp>
#include <cstring>
#include <cstdlib>
#include <string>

#include "bfsim/app/generate.hpp"
#include "bfsim/formation/formation.hpp"
#include "formation/lanczos.hpp"
#include "formation/symmetric_product.hpp"

using namespace bfsim;

namespace {

using SpMat = Eigen::SparseMatrix<double>;
using RowMat = Eigen::SparseMatrix<double, Eigen::RowMajor>;

Formation lattice(int robots, int d) {
  const GenerateOptions g{.robots = robots, .dimension = d, .leaders = 4};
  return build_formation(parse_scenario(generate_scenario(g), "lattice.yaml"));
}

Eigen::VectorXd random_vector(Eigen::Index n, unsigned seed) {
  std::srand(seed);  // Eigen's Random draws from std::rand
  return Eigen::VectorXd::Random(n);
}

bool same_bits(const Eigen::VectorXd& a, const Eigen::VectorXd& b) {
  return a.size() == b.size() && std::memcmp(a.data(), b.data(), sizeof(double) * a.size()) == 0;
}

// y = A x by the sweep; also checks that the scratch is zero again afterwards.
Eigen::VectorXd sweep_product(const detail::SymmetricProduct& S, const Eigen::VectorXd& x) {
  Eigen::VectorXd y = Eigen::VectorXd::Constant(x.size(), -7.0), acc = Eigen::VectorXd::Zero(x.size());
  const int D = S.block();
  S.sweep(x.data(), acc.data(), [&](Eigen::Index i, const double* t) {
    for (int r = 0; r < D; ++r) y[i * D + r] = t[r];
  });
  CHECK(acc.cwiseAbs().maxCoeff() == 0.0);
  return y;
}

}  // namespace

TEST_CASE("symmetric product: Eigen's row-major sums, bit for bit, in blocks of 2 and of 1",
          "[formation][eigen][lanczos]") {
  const Formation planar = lattice(1200, 2), spatial = lattice(900, 3);
  struct Case {
    const char* name;
    SpMat A;
    int block;  // what the storage should choose
  };
  const Case cases[] = {{"planar B_ff", planar.B_ff, 2},
                        {"planar L", graph_laplacian(planar), 1},
                        {"spatial B_ff", spatial.B_ff, spatial.B_ff.rows() % 2 == 0 ? 0 : 1},
                        {"spatial L", graph_laplacian(spatial), 1}};
  for (const Case& c : cases) {
    INFO(c.name << ", " << c.A.rows() << " rows");
    const RowMat R(c.A);
    const detail::SymmetricProduct S(c.A, R);
    REQUIRE(S.usable());
    if (c.block > 0) CHECK(S.block() == c.block);
    for (unsigned seed : {1u, 2u, 3u}) {
      const Eigen::VectorXd x = random_vector(c.A.rows(), seed);
      const Eigen::VectorXd want = R * x;
      CHECK(same_bits(sweep_product(S, x), want));
    }
  }
}

TEST_CASE("symmetric product: refused for a matrix that is not bitwise symmetric",
          "[formation][eigen][lanczos]") {
  SpMat A = lattice(300, 2).B_ff;
  {
    // One entry above the diagonal nudged by an ulp: no longer its mirror's equal.
    SpMat B = A;
    for (SpMat::InnerIterator it(B, 5); it; ++it) {
      if (it.row() < 5) {
        it.valueRef() = std::nextafter(it.value(), 1e9);
        break;
      }
    }
    CHECK_FALSE(detail::SymmetricProduct(B, RowMat(B)).usable());
  }
  {
    SpMat wide(4, 6);
    wide.insert(0, 5) = 1.0;
    wide.makeCompressed();
    CHECK_FALSE(detail::SymmetricProduct(wide, RowMat(wide)).usable());
  }
  CHECK(detail::SymmetricProduct(A, RowMat(A)).usable());
  A.uncompress();  // the arrays' comparison needs compressed storage
  CHECK_FALSE(detail::SymmetricProduct(A, RowMat(A)).usable());
}

TEST_CASE("unrestarted Lanczos: the symmetric half gives the row-major copy's value and vector",
          "[formation][eigen][lanczos]") {
  for (int d : {2, 3}) {
    const SpMat A = lattice(d == 2 ? 1500 : 800, d).B_ff;
    SpMat uncompressed = A;  // the same entries, taken by the row-major path
    uncompressed.uncompress();
    Eigen::VectorXd v0 = random_vector(A.rows(), 11);
    v0.normalize();
    std::string why;
    const auto fast = detail::lanczos_top(A, v0, 100.0, 1e-7, why);
    const auto plain = detail::lanczos_top(uncompressed, v0, 100.0, 1e-7, why);
    INFO("d = " << d << " " << why);
    REQUIRE(fast);
    REQUIRE(plain);
    CHECK(fast->steps == plain->steps);
    CHECK(fast->theta == plain->theta);
    CHECK(same_bits(fast->x, plain->x));
  }
}
