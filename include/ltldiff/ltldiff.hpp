// ltldiff/ltldiff.hpp — everything ltldiff provides.
#pragma once

#include "ltldiff/ltlf.hpp"
#include "ltldiff/spec.hpp"
