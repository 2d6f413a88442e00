// ltldiff/diffusion/train_options.hpp — settings and report of the denoiser and regressor
// trainers.
#pragma once

#include <cstddef>
#include <iosfwd>
#include <vector>

namespace ltldiff::diffusion {

struct train_options {
  std::size_t steps = 2000;
  std::size_t batch = 64;
  double learning_rate = 1e-3;
  // How the learning rate moves over the steps: held, or a half cosine from learning_rate
  // down to 0 at the last step (finer final weights for the same number of steps).
  enum class schedule { constant, cosine } learning_rate_schedule = schedule::constant;
  double weight_decay = 0;    // AdamW's decoupled decay
  double clip_norm = 1.0;     // 0: no clipping
  double ema_decay = 0.999;   // 0: no EMA; otherwise the EMA weights are the result
  std::size_t log_every = 0;  // a progress line every this many steps (0: none)
  std::ostream* log = nullptr;
};

struct train_report {
  std::vector<double> losses;  // one per step
  double steps_per_second = 0;
};

}  // namespace ltldiff::diffusion
