// Data association for the EKF back end: individual compatibility (a chi-square gate on the
// Mahalanobis distance), nearest neighbour, and joint compatibility branch and bound (Neira and
// Tardos 2001). The functions see only distances, so they serve every measurement model.
#pragma once

#include <Eigen/Core>
#include <functional>
#include <vector>

#include "explora/chi_square.h"
#include "explora/validator.h"

namespace explora {

/// The two quantiles every back end's association reads (gate_quantile, new_landmark_quantile):
/// each in (0, 1), and a new landmark no easier to start than a match is to gate.
void validate_association_quantiles(Validator& check, double gate_quantile, double new_landmark_quantile);

/// Greedy nearest neighbour on a table d2(observation, landmark) of squared Mahalanobis distances
/// (+inf where not computed): pairs in ascending distance below `gate`, each observation and each
/// landmark at most once. Returns, per observation, its landmark column or -1.
std::vector<int> associate_nearest_neighbour(const Eigen::MatrixXd& d2, double gate);

/// Appearance-based association (the original tool's, reference 4.2): a pair is a candidate when
/// its squared Mahalanobis distance d2 is below `gate` and its descriptor distance dd below
/// `threshold`; candidates pair greedily in ascending descriptor distance (`by_descriptor`) or
/// ascending d2, each observation and each landmark at most once. Per observation: its landmark
/// column or -1.
std::vector<int> associate_appearance(const Eigen::MatrixXd& d2, const Eigen::MatrixXd& dd, double gate,
                                      double threshold, bool by_descriptor);

/// Squared Mahalanobis distance of the joint innovation of a hypothesis (per observation its
/// landmark column or -1), with the joint innovation covariance including cross-covariances.
using JointDistance = std::function<double(const std::vector<int>& hypothesis)>;

/// JCBB: the hypothesis with the most pairings whose joint distance passes the chi-square gate
/// of `quantile` with measurement_dim * pairings degrees of freedom; ties go to the smaller joint
/// distance. Candidates are the pairs with d2 below `individual_gate`. `max_nodes` bounds the search
/// (deterministically) when many observations are ambiguous at once.
std::vector<int> associate_jcbb(const Eigen::MatrixXd& d2, double individual_gate, double quantile,
                                int measurement_dim, const JointDistance& joint_d2, int max_nodes = 20000);

}  // namespace explora
