// ltldiff/diffusion.hpp — the diffusion module: schedules, DDPM/DDIM plans, trajectory traits,
// the denoiser π_θ, predicates and satisfaction targets, the regressor g_φ, and LTLMAG.
#pragma once

#include "ltldiff/diffusion/denoiser.hpp"
#include "ltldiff/diffusion/io.hpp"
#include "ltldiff/diffusion/ltlmag.hpp"
#include "ltldiff/diffusion/network.hpp"
#include "ltldiff/diffusion/predicates.hpp"
#include "ltldiff/diffusion/regressor.hpp"
#include "ltldiff/diffusion/reverse_plan.hpp"
#include "ltldiff/diffusion/satisfaction.hpp"
#include "ltldiff/diffusion/schedule.hpp"
#include "ltldiff/diffusion/train_options.hpp"
#include "ltldiff/diffusion/trajectory.hpp"
