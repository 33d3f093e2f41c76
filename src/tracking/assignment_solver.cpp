#include "ugvwatch/tracking/assignment_solver.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>

namespace ugvwatch::tracking {

namespace {

constexpr double kInfinity = std::numeric_limits<double>::infinity();

}  // namespace

void AssignmentSolver::solve(std::span<const double> cost, std::size_t rows, std::size_t cols,
                             std::vector<int>& row_to_column) {
  if (cost.size() != rows * cols) {
    throw std::invalid_argument("assignment: cost has " + std::to_string(cost.size()) +
                                " entries, expected " + std::to_string(rows) + " x " + std::to_string(cols));
  }
  row_to_column.assign(rows, kUnassigned);
  if (rows == 0 || cols == 0) return;

  double lowest = kInfinity;
  double highest = -kInfinity;
  for (std::size_t k = 0; k < cost.size(); ++k) {
    const double c = cost[k];
    if (std::isnan(c) || c == -kInfinity) {
      throw std::invalid_argument("assignment: cost of row " + std::to_string(k / cols) + ", column " +
                                  std::to_string(k % cols) + " is " + (std::isnan(c) ? "NaN" : "-infinity"));
    }
    if (c == kForbidden) continue;
    lowest = std::min(lowest, c);
    highest = std::max(highest, c);
  }
  if (lowest == kInfinity) return;  // every pair forbidden

  // A forbidden pair costs more than any number of allowed pairs can save, so that the solver
  // first maximises the allowed pairs and only then minimises their cost; such pairs are dropped.
  const std::size_t pairs = std::min(rows, cols);
  const double spread = highest - lowest;
  const double forbidden_cost = spread + static_cast<double>(pairs + 1) * (spread + 1.0);
  if (!std::isfinite(forbidden_cost * static_cast<double>(pairs + 1))) {
    throw std::invalid_argument("assignment: costs too large to be summed (spread " + std::to_string(spread) +
                                ")");
  }

  const bool transposed = rows > cols;
  const std::size_t n = transposed ? cols : rows;
  const std::size_t m = transposed ? rows : cols;
  work_.resize(n * m);
  for (std::size_t r = 0; r < rows; ++r) {
    for (std::size_t c = 0; c < cols; ++c) {
      const double original = cost[r * cols + c];
      const double shifted = original == kForbidden ? forbidden_cost : original - lowest;
      if (transposed) {
        work_[c * m + r] = shifted;
      } else {
        work_[r * m + c] = shifted;
      }
    }
  }
  solve_dense(n, m);

  for (std::size_t i = 0; i < n; ++i) {
    const auto j = static_cast<std::size_t>(dense_row_to_column_[i]);
    const std::size_t r = transposed ? j : i;
    const std::size_t c = transposed ? i : j;
    if (cost[r * cols + c] != kForbidden) row_to_column[r] = static_cast<int>(c);
  }
}

// Rows are added one at a time; each addition grows a shortest-path tree of alternating
// (column, owning row) steps over reduced costs until it reaches a free column, then flips the
// path. Potentials keep every reduced cost non-negative, so the tree is a Dijkstra search.
void AssignmentSolver::solve_dense(std::size_t n, std::size_t m) {
  const auto reduced = [&](std::size_t row1, std::size_t col1) {
    return work_[(row1 - 1) * m + (col1 - 1)] - row_potential_[row1] - column_potential_[col1];
  };
  row_potential_.assign(n + 1, 0.0);
  column_potential_.assign(m + 1, 0.0);
  column_owner_.assign(m + 1, 0);
  previous_column_.assign(m + 1, 0);
  for (std::size_t row = 1; row <= n; ++row) {
    column_owner_[0] = row;  // the root: a virtual column holding the new row
    slack_.assign(m + 1, kInfinity);
    visited_.assign(m + 1, 0);
    std::size_t current = 0;
    do {
      visited_[current] = 1;
      const std::size_t owner = column_owner_[current];
      double step = kInfinity;
      std::size_t nearest = 0;
      for (std::size_t col = 1; col <= m; ++col) {
        if (visited_[col]) continue;
        const double via_owner = reduced(owner, col);
        if (via_owner < slack_[col]) {
          slack_[col] = via_owner;
          previous_column_[col] = current;
        }
        if (slack_[col] < step) {
          step = slack_[col];
          nearest = col;
        }
      }
      for (std::size_t col = 0; col <= m; ++col) {
        if (visited_[col]) {
          row_potential_[column_owner_[col]] += step;
          column_potential_[col] -= step;
        } else {
          slack_[col] -= step;
        }
      }
      current = nearest;
    } while (column_owner_[current] != 0);
    while (current != 0) {
      const std::size_t before = previous_column_[current];
      column_owner_[current] = column_owner_[before];
      current = before;
    }
  }
  dense_row_to_column_.assign(n, kUnassigned);
  for (std::size_t col = 1; col <= m; ++col) {
    if (column_owner_[col] != 0) dense_row_to_column_[column_owner_[col] - 1] = static_cast<int>(col - 1);
  }
}

double AssignmentSolver::total_cost(std::span<const double> cost, std::size_t cols,
                                    std::span<const int> row_to_column) {
  double total = 0.0;
  for (std::size_t r = 0; r < row_to_column.size(); ++r) {
    if (row_to_column[r] != kUnassigned) total += cost[r * cols + static_cast<std::size_t>(row_to_column[r])];
  }
  return total;
}

}  // namespace ugvwatch::tracking
