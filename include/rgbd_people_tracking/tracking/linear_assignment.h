// Rectangular linear assignment (the Hungarian method with potentials, shortest augmenting paths).
#pragma once

#include <Eigen/Core>
#include <vector>

namespace rgbd_people_tracking
{
// For a rows x cols cost matrix, returns for each row the column assigned to it, or -1.
// Entries that are not finite (infinity, NaN) are forbidden pairs. Among all assignments the solver first
// maximises the number of allowed pairs and then minimises their total cost, so a forbidden pair is
// never returned and no allowed pair is left out just because it is expensive. O(n^2 m) time for
// n = min(rows, cols), m = max(rows, cols).
std::vector<int> solveLinearAssignment(const Eigen::MatrixXd& cost);

// Total cost of an assignment as returned above (forbidden pairs are not counted).
double assignmentCost(const Eigen::MatrixXd& cost, const std::vector<int>& row_to_column);
}  // namespace rgbd_people_tracking
