// ltldiff/arm.hpp — the arm module: serial-chain kinematics (modified DH), the Panda preset,
// and inverse kinematics. Eigen only; collision (FCL, libccd), the world and the tasks follow.
#pragma once

#include "ltldiff/arm/chain.hpp"
#include "ltldiff/arm/frame.hpp"
#include "ltldiff/arm/fwd.hpp"
#include "ltldiff/arm/ik.hpp"
#include "ltldiff/arm/kinematics.hpp"
#include "ltldiff/arm/panda.hpp"
