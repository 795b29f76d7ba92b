#include "rgbd_people_tracking/tracking/linear_assignment.h"

#include <algorithm>
#include <cmath>
#include <limits>

namespace rgbd_people_tracking
{
namespace
{
// Hungarian method for rows <= cols on a matrix with finite entries; returns row -> column.
std::vector<int> hungarian(const Eigen::MatrixXd& a)
{
  const int n = static_cast<int>(a.rows()), m = static_cast<int>(a.cols());
  const double inf = std::numeric_limits<double>::infinity();
  // 1-based potentials and matching as in the classic formulation; column 0 is a virtual start.
  std::vector<double> u(n + 1, 0.0), v(m + 1, 0.0), min_slack(m + 1);
  std::vector<int> row_of_column(m + 1, 0), previous_column(m + 1, 0);
  std::vector<char> visited(m + 1);
  for (int row = 1; row <= n; ++row)
  {
    row_of_column[0] = row;
    int column = 0;
    std::fill(min_slack.begin(), min_slack.end(), inf);
    std::fill(visited.begin(), visited.end(), 0);
    do
    {
      visited[column] = 1;
      const int current_row = row_of_column[column];
      double delta = inf;
      int next_column = 0;
      for (int j = 1; j <= m; ++j)
      {
        if (visited[j])
          continue;
        const double slack = a(current_row - 1, j - 1) - u[current_row] - v[j];
        if (slack < min_slack[j])
        {
          min_slack[j] = slack;
          previous_column[j] = column;
        }
        if (min_slack[j] < delta)
        {
          delta = min_slack[j];
          next_column = j;
        }
      }
      for (int j = 0; j <= m; ++j)
      {
        if (visited[j])
        {
          u[row_of_column[j]] += delta;
          v[j] -= delta;
        }
        else
        {
          min_slack[j] -= delta;
        }
      }
      column = next_column;
    } while (row_of_column[column] != 0);
    // Flip the augmenting path.
    do
    {
      const int previous = previous_column[column];
      row_of_column[column] = row_of_column[previous];
      column = previous;
    } while (column != 0);
  }
  std::vector<int> assignment(n, -1);
  for (int j = 1; j <= m; ++j)
    if (row_of_column[j] != 0)
      assignment[row_of_column[j] - 1] = j - 1;
  return assignment;
}
}  // namespace

std::vector<int> solveLinearAssignment(const Eigen::MatrixXd& cost)
{
  const int rows = static_cast<int>(cost.rows()), cols = static_cast<int>(cost.cols());
  std::vector<int> result(rows, -1);
  if (rows == 0 || cols == 0)
    return result;

  // Shift allowed costs to [0, range] and give forbidden pairs a cost higher than any set of allowed
  // pairs can sum to, so one more allowed pair always beats any saving in cost.
  double lowest = std::numeric_limits<double>::infinity(), highest = -lowest;
  bool any_allowed = false;
  for (int i = 0; i < rows; ++i)
    for (int j = 0; j < cols; ++j)
    {
      const double c = cost(i, j);
      if (std::isfinite(c))
      {
        lowest = std::min(lowest, c);
        highest = std::max(highest, c);
        any_allowed = true;
      }
    }
  if (!any_allowed)
    return result;
  const int pairs = std::min(rows, cols);
  const double range = highest - lowest;
  const double forbidden_cost = (range + 1.0) * (pairs + 1);

  const bool transpose = rows > cols;
  Eigen::MatrixXd shifted(transpose ? cols : rows, transpose ? rows : cols);
  for (int i = 0; i < rows; ++i)
    for (int j = 0; j < cols; ++j)
    {
      const double c = cost(i, j);
      const double value = std::isfinite(c) ? c - lowest : forbidden_cost;
      if (transpose)
        shifted(j, i) = value;
      else
        shifted(i, j) = value;
    }
  const std::vector<int> solved = hungarian(shifted);
  for (int k = 0; k < static_cast<int>(solved.size()); ++k)
  {
    if (solved[k] < 0)
      continue;
    const int row = transpose ? solved[k] : k, column = transpose ? k : solved[k];
    if (std::isfinite(cost(row, column)))
      result[row] = column;
  }
  return result;
}

double assignmentCost(const Eigen::MatrixXd& cost, const std::vector<int>& row_to_column)
{
  double total = 0.0;
  for (int i = 0; i < static_cast<int>(row_to_column.size()); ++i)
    if (row_to_column[i] >= 0 && std::isfinite(cost(i, row_to_column[i])))
      total += cost(i, row_to_column[i]);
  return total;
}
}  // namespace rgbd_people_tracking
