// ltldiff/arm.hpp — the arm module: serial-chain kinematics (modified DH), the Panda preset,
// inverse kinematics, convex proxies and collision queries (FCL), the kinematic world, margins
// with joint gradients, scripted motion, the eleven RoboFactory tasks, SVG views, and
// demonstration datasets on disk.
#pragma once

#include "ltldiff/arm/arm_model.hpp"
#include "ltldiff/arm/chain.hpp"
#include "ltldiff/arm/collision.hpp"
#include "ltldiff/arm/dataset.hpp"
#include "ltldiff/arm/dataset_manifest.hpp"
#include "ltldiff/arm/frame.hpp"
#include "ltldiff/arm/fwd.hpp"
#include "ltldiff/arm/ik.hpp"
#include "ltldiff/arm/kinematics.hpp"
#include "ltldiff/arm/margin.hpp"
#include "ltldiff/arm/panda.hpp"
#include "ltldiff/arm/script.hpp"
#include "ltldiff/arm/shape.hpp"
#include "ltldiff/arm/svg.hpp"
#include "ltldiff/arm/task.hpp"
#include "ltldiff/arm/tasks.hpp"
#include "ltldiff/arm/world.hpp"
