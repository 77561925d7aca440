// Diagnostics of a non-unique formation: the null space of B_ff (which followers move, and how)
// and greedy edge suggestions that are verified to make B_ff non-singular.
#include <catch2/catch.hpp>

#include <Eigen/Dense>
#include <cmath>
#include <string>

#include "bfsim/app/generate.hpp"
#include "bfsim/formation/diagnose.hpp"
#include "bfsim/sensing/sensor.hpp"
#include "bfsim/scenario/scenario.hpp"
#include "bfsim/scenario/validate.hpp"
#include "support.hpp"

using namespace bfsim;

namespace {

Scenario from_yaml(const std::string& body) {
  const std::string head =
      "name: diag\ndimension: 2\nduration: 5\n"
      "controller: {law: finite_time, a: 1, b: 2, h: 4, T: 4, tick: 0.01}\n"
      "collision: {gamma: 0.2, radius: 0.1}\n";
  Scenario sc = parse_scenario(head + body, "diag.yaml", {});
  validate(sc);
  return sc;
}

int index_of(const Scenario& sc, const std::string& name) {
  for (int i = 0; i < sc.n(); ++i) {
    if (sc.robots[i].name == name) return i;
  }
  FAIL("no robot " << name);
  return -1;
}

// The scenario with the suggested edges added, rebuilt from scratch.
Formation with_suggestions(Scenario sc, const Diagnosis& dg) {
  for (const EdgeSuggestion& e : dg.suggestions) sc.edges.push_back({e.i, e.j});
  return build_formation(sc);
}

// Every reported mode is a unit null vector of B_ff, the modes are orthonormal.
void check_basis(const Formation& f, const Diagnosis& dg) {
  const int d = f.d;
  const Eigen::MatrixXd B(f.B_ff);
  Eigen::MatrixXd V = Eigen::MatrixXd::Zero(B.rows(), static_cast<Eigen::Index>(dg.modes.size()));
  for (std::size_t c = 0; c < dg.modes.size(); ++c) {
    REQUIRE(dg.modes[c].moves_total == static_cast<int>(dg.modes[c].moves.size()));  // small cases: all listed
    for (const FreeMotion& m : dg.modes[c].moves) {
      CHECK(m.direction.norm() == Approx(1));
      const int s = f.follower_slot[m.robot];
      REQUIRE(s >= 0);
      for (int a = 0; a < d; ++a) V(s * d + a, static_cast<Eigen::Index>(c)) = m.share * m.direction[a];
    }
  }
  const Eigen::MatrixXd G = V.transpose() * V;
  CHECK((G - Eigen::MatrixXd::Identity(G.rows(), G.cols())).norm() < 1e-9);
  CHECK((B * V).norm() < 1e-9);
}

}  // namespace

TEST_CASE("square_nonunique: both followers slide vertically and one edge fixes it", "[diagnose]") {
  const Scenario sc = load_scenario(test::source_path("scenarios/square_nonunique.yaml"));
  const Formation f = build_formation(sc);
  REQUIRE_FALSE(f.uniqueness.holds);
  const Diagnosis dg = diagnose_uniqueness(f);
  REQUIRE(dg.nullity == 1);
  CHECK_FALSE(dg.truncated);
  check_basis(f, dg);
  const NullMode& m = dg.modes[0];
  REQUIRE(m.moves.size() == 2);
  for (const FreeMotion& fm : m.moves) {
    INFO(sc.robots[fm.robot].name);
    CHECK((fm.robot == index_of(sc, "F1") || fm.robot == index_of(sc, "F2")));
    CHECK(std::abs(fm.direction.y()) == Approx(1));  // the vertical stretch
    CHECK(std::abs(fm.direction.x()) < 1e-9);
    CHECK(fm.share == Approx(1 / std::sqrt(2.0)));
  }
  CHECK(m.moves[0].direction.y() == Approx(m.moves[1].direction.y()));  // together, same way
  CHECK(dg.free_followers == std::vector<int>{index_of(sc, "F1"), index_of(sc, "F2")});
  CHECK(dg.candidate_range == Approx(4.5));  // 1.5 x the longest edge (3 m)
  REQUIRE(dg.suggestions.size() == 1);
  const EdgeSuggestion& e = dg.suggestions[0];
  // A diagonal: [F1, L2] or [F2, L1] (both 3 sqrt 2 m); either makes the square rigid.
  CHECK(e.length == Approx(3 * std::sqrt(2.0)));
  CHECK(e.nullity_after == 0);
  CHECK(dg.fixed);
  const Formation g = with_suggestions(sc, dg);
  CHECK(g.uniqueness.holds);
  CHECK(e.lambda_min_after == Approx(g.uniqueness.lambda_min_Bff));
}

TEST_CASE("a follower between two collinear neighbours slides along their line", "[diagnose]") {
  const Scenario sc = from_yaml(
      "graph: {edges: [[L1, F1], [L2, F1], [L1, L3]]}\n"
      "robots:\n"
      "  - {name: L1, role: leader, start: [0, 0]}\n"
      "  - {name: L2, role: leader, start: [2, 0]}\n"
      "  - {name: L3, role: leader, start: [1, 1.2]}\n"
      "  - {name: F1, role: follower, start: [1.1, 0.3], target: [1, 0]}\n");
  const Formation f = build_formation(sc);
  REQUIRE_FALSE(f.uniqueness.holds);
  const Diagnosis dg = diagnose_uniqueness(f);
  REQUIRE(dg.nullity == 1);
  check_basis(f, dg);
  REQUIRE(dg.modes[0].moves.size() == 1);
  const FreeMotion& fm = dg.modes[0].moves[0];
  CHECK(fm.robot == index_of(sc, "F1"));
  CHECK(fm.direction.x() == Approx(1));  // along the line L1-L2, sign: largest entry positive
  CHECK(std::abs(fm.direction.y()) < 1e-12);
  CHECK(fm.share == Approx(1));
  REQUIRE(dg.suggestions.size() == 1);
  CHECK(dg.suggestions[0].i == index_of(sc, "F1"));
  CHECK(dg.suggestions[0].j == index_of(sc, "L3"));  // the only robot off the line
  CHECK(dg.fixed);
  CHECK(with_suggestions(sc, dg).uniqueness.holds);
}

TEST_CASE("a stretched square with a middle follower has a two-dimensional null space", "[diagnose]") {
  // Followers on y = 2 see each other horizontally and the leaders below vertically: the row can
  // stretch vertically (all three together) and F3 can slide along the row on its own.
  const Scenario sc = from_yaml(
      "graph: {edges: [[L1, F1], [L2, F2], [F1, F3], [F3, F2]]}\n"
      "robots:\n"
      "  - {name: L1, role: leader, start: [0, 0]}\n"
      "  - {name: L2, role: leader, start: [4, 0]}\n"
      "  - {name: F1, role: follower, start: [0.2, 2.3], target: [0, 2]}\n"
      "  - {name: F2, role: follower, start: [3.9, 2.2], target: [4, 2]}\n"
      "  - {name: F3, role: follower, start: [2.2, 1.8], target: [2, 2]}\n");
  const Formation f = build_formation(sc);
  REQUIRE_FALSE(f.uniqueness.holds);
  const Diagnosis dg = diagnose_uniqueness(f);
  REQUIRE(dg.nullity == 2);
  check_basis(f, dg);
  CHECK(dg.free_followers.size() == 3);
  CHECK(dg.free_followers_total == 3);
  // The local basis: one mode is F3 alone along x, the other the vertical stretch of all three.
  int alone = 0, stretch = 0;
  for (const NullMode& m : dg.modes) {
    if (m.moves.size() == 1) {
      CHECK(m.moves[0].robot == index_of(sc, "F3"));
      CHECK(std::abs(m.moves[0].direction.x()) == Approx(1));
      ++alone;
    } else {
      REQUIRE(m.moves.size() == 3);
      for (const FreeMotion& fm : m.moves) {
        CHECK(fm.direction.y() == Approx(1));
        CHECK(fm.share == Approx(1 / std::sqrt(3.0)));
      }
      ++stretch;
    }
  }
  CHECK(alone == 1);
  CHECK(stretch == 1);
  // Both motions need removing; the greedy verifies each step.
  REQUIRE(dg.fixed);
  REQUIRE(dg.suggestions.size() >= 1);
  CHECK(dg.suggestions.size() <= 2);
  CHECK(dg.suggestions.back().nullity_after == 0);
  CHECK(dg.suggestions.back().lambda_min_after > dg.threshold);
  CHECK(with_suggestions(sc, dg).uniqueness.holds);
}

TEST_CASE("a unique formation has no null space and no suggestion", "[diagnose]") {
  const Scenario sc = load_scenario(test::source_path("scenarios/paper_square.yaml"));
  const Diagnosis dg = diagnose_uniqueness(build_formation(sc));
  CHECK(dg.nullity == 0);
  CHECK(dg.suggestions.empty());
  CHECK(dg.free_followers.empty());
}

TEST_CASE("the sparse path finds the one free follower of a 300-robot lattice", "[diagnose]") {
  GenerateOptions go;
  go.robots = 300;
  go.leaders = 30;
  Scenario sc = parse_scenario(generate_scenario(go), "lattice.yaml", {});
  const Formation full = build_formation(sc);
  REQUIRE(full.uniqueness.holds);
  // Keep one edge of a follower in the middle of the list: it can then slide along that edge.
  const int F = full.followers[full.followers.size() / 2];
  int kept = -1;
  std::vector<Edge> edges;
  for (const Edge& e : sc.edges) {
    if (e.i != F && e.j != F) {
      edges.push_back(e);
    } else if (kept < 0) {
      edges.push_back(e);
      kept = e.i == F ? e.j : e.i;
    }
  }
  sc.edges = edges;
  const Formation f = build_formation(sc);
  REQUIRE(f.B_ff.rows() > 400);  // beyond the dense limit
  REQUIRE_FALSE(f.uniqueness.holds);
  const Diagnosis dg = diagnose_uniqueness(f);
  REQUIRE(dg.nullity == 1);
  REQUIRE(dg.modes[0].moves.size() == 1);
  CHECK(dg.modes[0].moves[0].robot == F);
  const Vec3 along = (f.p_star_W[kept] - f.p_star_W[F]).normalized();
  CHECK(std::abs(dg.modes[0].moves[0].direction.dot(along)) == Approx(1).epsilon(1e-6));
  CHECK(dg.modes[0].residual < 1e-8);
  REQUIRE(dg.suggestions.size() == 1);
  CHECK(dg.suggestions[0].i == F);
  CHECK(dg.fixed);
  // The same answer as the dense solver on the same matrix.
  DiagnoseOptions dense;
  dense.dense_limit = 100000;
  const Diagnosis dd = diagnose_uniqueness(f, dense);
  REQUIRE(dd.nullity == 1);
  CHECK(std::abs(dd.modes[0].moves[0].direction.dot(dg.modes[0].moves[0].direction)) == Approx(1));
}

TEST_CASE("follower_block is the one B_ff: the formation's and the camera's agree", "[diagnose]") {
  const Scenario sc = load_scenario(test::source_path("scenarios/lattice_12.yaml"));
  const Formation f = build_formation(sc);
  std::vector<std::pair<int, int>> pairs;
  for (const Edge& e : f.edges) pairs.emplace_back(e.i, e.j);
  const Eigen::MatrixXd a(f.B_ff), b(follower_block(f, pairs));
  CHECK((a - b).norm() == 0.0);
  CHECK(lambda_min_for_edges(f, pairs) == Approx(std::max(0.0, f.uniqueness.lambda_min_Bff)));
  // Dropping every edge of the graph leaves B_ff = 0.
  CHECK(follower_block(f, {}).nonZeros() == 0);
}
