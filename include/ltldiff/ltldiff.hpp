// ltldiff/ltldiff.hpp — everything ltldiff provides: every module's umbrella.
#pragma once

#include "ltldiff/arm.hpp"
#include "ltldiff/diffusion.hpp"
#include "ltldiff/ltlf.hpp"
#include "ltldiff/nn.hpp"
#include "ltldiff/spec.hpp"
#include "ltldiff/trajectory.hpp"
