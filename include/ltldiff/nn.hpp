// ltldiff/nn.hpp — the neural-network module: MLP, activations, optimisers, time embedding,
// noise, and safetensors weights.
#pragma once

#include "ltldiff/nn/activation.hpp"
#include "ltldiff/nn/constants.hpp"
#include "ltldiff/nn/fwd.hpp"
#include "ltldiff/nn/metadata.hpp"
#include "ltldiff/nn/mlp.hpp"
#include "ltldiff/nn/mlp_io.hpp"
#include "ltldiff/nn/optimizer.hpp"
#include "ltldiff/nn/random.hpp"
#include "ltldiff/nn/safetensors.hpp"
#include "ltldiff/nn/time_embedding.hpp"
