// ltldiff/diffusion.hpp — the diffusion module: schedules, DDPM/DDIM plans, the denoiser π_θ,
// satisfaction targets, the regressor g_φ, and LTLMAG. Trajectory traits and predicates are
// the trajectory module's (ltldiff/trajectory.hpp), included here because LTLMAG needs them.
#pragma once

#include "ltldiff/diffusion/denoiser.hpp"
#include "ltldiff/diffusion/io.hpp"
#include "ltldiff/diffusion/ltlmag.hpp"
#include "ltldiff/diffusion/network.hpp"
#include "ltldiff/diffusion/network_model.hpp"
#include "ltldiff/diffusion/regressor.hpp"
#include "ltldiff/diffusion/reverse_plan.hpp"
#include "ltldiff/diffusion/satisfaction.hpp"
#include "ltldiff/diffusion/schedule.hpp"
#include "ltldiff/diffusion/train_options.hpp"
#include "ltldiff/trajectory.hpp"
