// Explicit instantiations and compile-time facts of the trajectory module, once.
#include "ltldiff/trajectory.hpp"

namespace tj = ltldiff::trajectory;
using traj = Eigen::Matrix<float, 16, 2>;

template tj::predicate<float> tj::ball<float>(std::string, tj::joint_layout, std::size_t,
                                              std::vector<float>, float, std::size_t);
template tj::predicate<double> tj::box<double>(std::string, tj::joint_layout, std::size_t,
                                               std::vector<double>, std::vector<double>,
                                               std::size_t);

static_assert(tj::trajectory_traits<traj>::size == 32);
static_assert(tj::trajectory_traits<traj>::index(3, 1) == 19);
static_assert(tj::trajectory_traits<Eigen::Matrix<float, 4, 3, Eigen::RowMajor>>::index(1, 2) == 5);
static_assert(tj::trajectory_like<traj>);
static_assert(!tj::trajectory_like<Eigen::MatrixXf>);
static_assert(std::is_same_v<tj::joint_trajectory<traj, 2>, std::array<traj, 2>>);
static_assert(std::is_same_v<tj::joint_trajectory<traj, tj::dynamic>, std::vector<traj>>);
