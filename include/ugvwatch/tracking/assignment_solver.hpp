// Optimal assignment of rows to columns (tracks to detections, truth to hypotheses): the Hungarian
// method in its shortest-augmenting-path form with dual potentials (Jonker-Volgenant), O(n^2 m).
#pragma once

#include <cstddef>
#include <limits>
#include <span>
#include <vector>

namespace ugvwatch::tracking {

// A pair that must not be assigned (outside a gate, beyond a distance threshold).
inline constexpr double kForbidden = std::numeric_limits<double>::infinity();
// row_to_column value of a row left without a column.
inline constexpr int kUnassigned = -1;

class AssignmentSolver {
 public:
  // `cost` is rows x cols, row-major; an entry may be kForbidden. Finds, among the assignments
  // (each row at most one column, each column at most one row, no forbidden pair) with the most
  // pairs, one of least total cost. Writes row_to_column (rows entries, a column or kUnassigned).
  // Storage is kept between calls: no allocation once the largest problem has been seen.
  // Throws std::invalid_argument when cost.size() != rows * cols, an entry is NaN or -infinity,
  // or the finite costs are so large that their sums overflow.
  void solve(std::span<const double> cost, std::size_t rows, std::size_t cols,
             std::vector<int>& row_to_column);

  // The total cost of an assignment (forbidden pairs are never in a solution, so this is finite).
  [[nodiscard]] static double total_cost(std::span<const double> cost, std::size_t cols,
                                         std::span<const int> row_to_column);

 private:
  // Rows <= columns, every entry finite: every row gets a column.
  void solve_dense(std::size_t rows, std::size_t cols);

  std::vector<double> work_;  // the finite problem, rows <= cols (transposed when needed)
  std::vector<double> row_potential_;
  std::vector<double> column_potential_;
  std::vector<double> slack_;
  std::vector<std::size_t> column_owner_;  // 1-based row owning each column, 0 = free; [0] is a root
  std::vector<std::size_t> previous_column_;
  std::vector<char> visited_;
  std::vector<int> dense_row_to_column_;
};

}  // namespace ugvwatch::tracking
