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
template class ltldiff::diffusion::ltlmag_sampler<traj, ltldiff::trajectory::dynamic>;
template class ltldiff::diffusion::ltlmag_sampler<Eigen::Matrix<double, 8, 3, Eigen::RowMajor>, 3>;
template class ltldiff::diffusion::denoiser_trainer<float>;
template class ltldiff::diffusion::regressor_trainer<float>;
