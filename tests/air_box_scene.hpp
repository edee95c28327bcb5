// The scene the engine-with-gas tests share: 120 beads poured into a closed 4 x 4 x 8 mm box with
// air (4 x 4 x 8 cells, a gas step of 10 particle steps), checkpoints every 2 ms of its 4 ms.
// `box_extra` goes into its [box] table (a shaking, a frame), `gas_extra` into its [gas] table.
#pragma once

#include <string>

namespace nvs::test {

inline std::string air_box_scene(const std::string& box_extra, const std::string& gas_extra) {
  return R"(name = "air test box"
t_end = 0.004
time_step = 2e-6
[material]
e_n = 0.8
e_t = 0.5
mu = 0.3
k_n = 20.0
[fill]
count = 120
diameter = 0.5e-3
lower = [0.0, 0.0, 0.0]
upper = [4e-3, 4e-3, 8e-3]
jitter = 0.5
velocity_sd = 0.05
seed = 5
[box]
lower = [0.0, 0.0, 0.0]
upper = [4e-3, 4e-3, 8e-3]
)" + box_extra + R"(
[gas]
cells = [4, 4, 8]
steps_per_gas_step = 10
)" + gas_extra + R"(
[output]
checkpoint_every = 0.002
)";
}

}  // namespace nvs::test
