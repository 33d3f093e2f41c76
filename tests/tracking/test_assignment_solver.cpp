#include <algorithm>
#include <catch2/catch.hpp>
#include <cmath>
#include <random>
#include <stdexcept>
#include <vector>

#include "ugvwatch/tracking/assignment_solver.hpp"

using namespace ugvwatch::tracking;

namespace {

struct Best {
  std::size_t pairs = 0;
  double cost = 0.0;
};

// Every partial assignment without forbidden pairs: the most pairs, then the least cost.
void enumerate(const std::vector<double>& cost, std::size_t rows, std::size_t cols, std::size_t row,
               std::vector<char>& used, std::size_t pairs, double total, Best& best) {
  if (row == rows) {
    if (pairs > best.pairs || (pairs == best.pairs && total < best.cost)) best = {pairs, total};
    return;
  }
  enumerate(cost, rows, cols, row + 1, used, pairs, total, best);
  for (std::size_t c = 0; c < cols; ++c) {
    const double entry = cost[row * cols + c];
    if (used[c] || entry == kForbidden) continue;
    used[c] = 1;
    enumerate(cost, rows, cols, row + 1, used, pairs + 1, total + entry, best);
    used[c] = 0;
  }
}

Best brute_force(const std::vector<double>& cost, std::size_t rows, std::size_t cols) {
  Best best{0, 0.0};
  std::vector<char> used(cols, 0);
  enumerate(cost, rows, cols, 0, used, 0, 0.0, best);
  return best;
}

void require_valid(const std::vector<double>& cost, std::size_t cols, const std::vector<int>& row_to_column) {
  std::vector<char> used(cols, 0);
  for (std::size_t r = 0; r < row_to_column.size(); ++r) {
    const int c = row_to_column[r];
    if (c == kUnassigned) continue;
    REQUIRE(c >= 0);
    REQUIRE(static_cast<std::size_t>(c) < cols);
    REQUIRE_FALSE(used[static_cast<std::size_t>(c)]);
    used[static_cast<std::size_t>(c)] = 1;
    REQUIRE(cost[r * cols + static_cast<std::size_t>(c)] != kForbidden);
  }
}

std::size_t pair_count(const std::vector<int>& row_to_column) {
  return static_cast<std::size_t>(
      std::count_if(row_to_column.begin(), row_to_column.end(), [](int c) { return c != kUnassigned; }));
}

}  // namespace

TEST_CASE("assignment: a 3x3 problem whose greedy choice is wrong", "[tracking][assignment]") {
  // row 0: [1 2 9], row 1: [2 9 9], row 2: [9 9 2]: greedy (0,0) forces row 1 to 9; optimal 2+2+2.
  const std::vector<double> cost{1, 2, 9,  //
                                 2, 9, 9,  //
                                 9, 9, 2};
  AssignmentSolver solver;
  std::vector<int> assignment;
  solver.solve(cost, 3, 3, assignment);
  CHECK(assignment == std::vector<int>{1, 0, 2});
  CHECK(AssignmentSolver::total_cost(cost, 3, assignment) == 6.0);
}

TEST_CASE("assignment: forbidden pairs are never chosen, even when that leaves rows out",
          "[tracking][assignment]") {
  const double x = kForbidden;
  // Row 1 can only take column 0, which row 0 prefers; the most pairs is 2 (row 0 -> 1, row 1 -> 0).
  const std::vector<double> cost{0.1, 5.0, x,  //
                                 3.0, x,   x,  //
                                 x,   x,   x};
  AssignmentSolver solver;
  std::vector<int> assignment;
  solver.solve(cost, 3, 3, assignment);
  CHECK(assignment == std::vector<int>{1, 0, kUnassigned});
}

TEST_CASE("assignment: empty and fully forbidden problems assign nothing", "[tracking][assignment]") {
  AssignmentSolver solver;
  std::vector<int> assignment{7, 7};
  solver.solve({}, 0, 4, assignment);
  CHECK(assignment.empty());
  solver.solve({}, 2, 0, assignment);
  CHECK(assignment == std::vector<int>{kUnassigned, kUnassigned});
  const std::vector<double> forbidden(6, kForbidden);
  solver.solve(forbidden, 2, 3, assignment);
  CHECK(assignment == std::vector<int>{kUnassigned, kUnassigned});
}

TEST_CASE("assignment: bad input is an error naming the entry", "[tracking][assignment]") {
  AssignmentSolver solver;
  std::vector<int> assignment;
  const std::vector<double> three{1.0, 2.0, 3.0};
  CHECK_THROWS_WITH(solver.solve(three, 2, 2, assignment), Catch::Contains("3 entries, expected 2 x 2"));
  const std::vector<double> with_nan{1.0, std::nan(""), 3.0, 4.0};
  CHECK_THROWS_WITH(solver.solve(with_nan, 2, 2, assignment), Catch::Contains("row 0, column 1 is NaN"));
  const std::vector<double> with_minus_infinity{1.0, 2.0, -kForbidden, 4.0};
  CHECK_THROWS_WITH(solver.solve(with_minus_infinity, 2, 2, assignment),
                    Catch::Contains("row 1, column 0 is -infinity"));
  const std::vector<double> huge{-1e308, 1e308, 0.0, 0.0};
  CHECK_THROWS_AS(solver.solve(huge, 2, 2, assignment), std::invalid_argument);
}

TEST_CASE("assignment: equals brute force on random rectangular matrices with forbidden pairs",
          "[tracking][assignment]") {
  std::mt19937_64 rng(20240611);
  std::uniform_int_distribution<std::size_t> size(1, 6);
  std::uniform_real_distribution<double> value(-3.0, 10.0);
  std::uniform_real_distribution<double> unit(0.0, 1.0);
  AssignmentSolver solver;  // one solver for all: storage reuse must not leak between problems
  std::vector<int> assignment;
  for (int trial = 0; trial < 2000; ++trial) {
    const std::size_t rows = size(rng);
    const std::size_t cols = size(rng);
    const double forbidden_share = trial % 3 == 0 ? 0.0 : unit(rng) * 0.7;
    std::vector<double> cost(rows * cols);
    for (double& c : cost) {
      // Integer costs make ties common, which the solver must handle as well.
      c = unit(rng) < forbidden_share ? kForbidden : (trial % 2 == 0 ? std::round(value(rng)) : value(rng));
    }
    solver.solve(cost, rows, cols, assignment);
    INFO("trial " << trial << ", " << rows << " x " << cols);
    REQUIRE(assignment.size() == rows);
    require_valid(cost, cols, assignment);
    const Best best = brute_force(cost, rows, cols);
    REQUIRE(pair_count(assignment) == best.pairs);
    REQUIRE(AssignmentSolver::total_cost(cost, cols, assignment) == Approx(best.cost).margin(1e-9));
  }
}
