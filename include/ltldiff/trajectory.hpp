// ltldiff/trajectory.hpp — the trajectory module: trajectory_traits (how generic code views a
// trajectory type), joint trajectories and their layout, and differentiable predicates over
// them. Needs Eigen; no networks, so the arm world can use it without the denoiser.
#pragma once

#include "ltldiff/trajectory/predicates.hpp"
#include "ltldiff/trajectory/traits.hpp"
