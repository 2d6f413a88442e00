// ltldiff/spec.hpp — task specifications and their generation by a language model.
#pragma once

#include "ltldiff/spec/spec.hpp"
