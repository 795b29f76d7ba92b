// The assignment solver against brute force on small random matrices with forbidden pairs.
#include <gtest/gtest.h>

#include <algorithm>
#include <limits>
#include <random>

#include "rgbd_people_tracking/tracking/linear_assignment.h"

using rgbd_people_tracking::assignmentCost;
using rgbd_people_tracking::solveLinearAssignment;

namespace
{
const double kInf = std::numeric_limits<double>::infinity();

// Best (most allowed pairs, then lowest cost) over every injective partial assignment.
void bruteForce(const Eigen::MatrixXd& cost, int row, std::vector<int>& current, std::vector<char>& used,
                int& best_pairs, double& best_cost)
{
  if (row == cost.rows())
  {
    int pairs = 0;
    for (int c : current)
      pairs += c >= 0;
    const double total = assignmentCost(cost, current);
    if (pairs > best_pairs || (pairs == best_pairs && total < best_cost - 1e-12))
    {
      best_pairs = pairs;
      best_cost = total;
    }
    return;
  }
  current[row] = -1;
  bruteForce(cost, row + 1, current, used, best_pairs, best_cost);
  for (int j = 0; j < cost.cols(); ++j)
  {
    if (used[j] || !std::isfinite(cost(row, j)))
      continue;
    used[j] = 1;
    current[row] = j;
    bruteForce(cost, row + 1, current, used, best_pairs, best_cost);
    used[j] = 0;
    current[row] = -1;
  }
}
}  // namespace

TEST(LinearAssignment, MatchesBruteForceOnRandomMatricesWithForbiddenPairs)
{
  std::mt19937 random(7);
  std::uniform_int_distribution<int> size(1, 6);
  std::uniform_real_distribution<double> value(-20.0, 20.0), chance(0.0, 1.0);
  for (int trial = 0; trial < 400; ++trial)
  {
    const int rows = size(random), cols = size(random);
    const double forbidden_fraction = (trial % 4) * 0.25;
    Eigen::MatrixXd cost(rows, cols);
    for (int i = 0; i < rows; ++i)
      for (int j = 0; j < cols; ++j)
        cost(i, j) = chance(random) < forbidden_fraction ? kInf : value(random);

    const std::vector<int> solved = solveLinearAssignment(cost);
    ASSERT_EQ(static_cast<int>(solved.size()), rows);
    std::vector<char> column_used(cols, 0);
    int pairs = 0;
    for (int i = 0; i < rows; ++i)
    {
      if (solved[i] < 0)
        continue;
      ASSERT_LT(solved[i], cols);
      ASSERT_TRUE(std::isfinite(cost(i, solved[i]))) << "a forbidden pair was assigned";
      ASSERT_FALSE(column_used[solved[i]]) << "a column was assigned twice";
      column_used[solved[i]] = 1;
      ++pairs;
    }
    std::vector<int> current(rows, -1);
    std::vector<char> used(cols, 0);
    int best_pairs = -1;
    double best_cost = kInf;
    bruteForce(cost, 0, current, used, best_pairs, best_cost);
    EXPECT_EQ(pairs, best_pairs) << "trial " << trial;
    EXPECT_NEAR(assignmentCost(cost, solved), best_cost, 1e-9) << "trial " << trial;
  }
}

TEST(LinearAssignment, GlobalOptimumIsNotTheGreedyChoice)
{
  // Greedy takes (0, 0) = 1 first and must then pay 100 for (1, 1); the optimum is 2 + 3.
  Eigen::MatrixXd cost(2, 2);
  cost << 1.0, 2.0, 3.0, 100.0;
  const std::vector<int> solved = solveLinearAssignment(cost);
  EXPECT_EQ(solved[0], 1);
  EXPECT_EQ(solved[1], 0);
}

TEST(LinearAssignment, PrefersMoreAllowedPairsOverLowerCost)
{
  Eigen::MatrixXd cost(2, 2);
  cost << 0.0, 5.0, 5.0, kInf;
  const std::vector<int> solved = solveLinearAssignment(cost);
  EXPECT_EQ(solved[0], 1);
  EXPECT_EQ(solved[1], 0);
}

TEST(LinearAssignment, EmptyAndAllForbiddenMatrices)
{
  EXPECT_TRUE(solveLinearAssignment(Eigen::MatrixXd(0, 3)).empty());
  EXPECT_EQ(solveLinearAssignment(Eigen::MatrixXd(2, 0)), std::vector<int>(2, -1));
  Eigen::MatrixXd forbidden = Eigen::MatrixXd::Constant(3, 2, kInf);
  forbidden(2, 1) = std::nan("");
  EXPECT_EQ(solveLinearAssignment(forbidden), std::vector<int>(3, -1));
}

int main(int argc, char** argv)
{
  testing::InitGoogleTest(&argc, argv);
  return RUN_ALL_TESTS();
}
