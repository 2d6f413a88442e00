// ltldiff/spec.hpp — task specifications and their generation by a language model.
#pragma once

#include "ltldiff/spec/extract.hpp"
#include "ltldiff/spec/generate.hpp"
#include "ltldiff/spec/prompt.hpp"
#include "ltldiff/spec/replay_model.hpp"
#include "ltldiff/spec/spec.hpp"
// chat_model.hpp (the HTTP backend) is separate: it needs cpp-httplib (target ltldiff::http).
