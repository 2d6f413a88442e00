// Explicit instantiations: every member of the module's class templates compiles, once.
#include "ltldiff/diffusion.hpp"

using traj = Eigen::Matrix<float, 16, 2>;
template class ltldiff::diffusion::conditioned_network<float>;
template class ltldiff::diffusion::conditioned_network<double>;
template class ltldiff::diffusion::denoiser<float>;
template class ltldiff::diffusion::regressor<float>;
template class ltldiff::diffusion::regressor_data<float>;
template class ltldiff::diffusion::satisfaction<float>;
template class ltldiff::diffusion::ltlmag_sampler<traj, 2>;
template class ltldiff::diffusion::ltlmag_sampler<traj, ltldiff::diffusion::dynamic>;
template class ltldiff::diffusion::ltlmag_sampler<Eigen::Matrix<double, 8, 3, Eigen::RowMajor>, 3>;

static_assert(ltldiff::diffusion::trajectory_traits<traj>::size == 32);
static_assert(ltldiff::diffusion::trajectory_traits<traj>::index(3, 1) == 19);
static_assert(ltldiff::diffusion::trajectory_traits<Eigen::Matrix<float, 4, 3, Eigen::RowMajor>>::index(1, 2) == 5);
static_assert(ltldiff::diffusion::trajectory_like<traj>);
static_assert(!ltldiff::diffusion::trajectory_like<Eigen::MatrixXf>);
