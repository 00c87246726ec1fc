// The fixed workload `loom_sim budget-check` counts (docs/timing-budget.md,
// "Instruction budgets"): the unmodified firmware app over two rendered
// sets at one image size, both made on the spot from procedural textures
// (no ../shared data), so the counts depend only on the build:
//   - "approach": the last frames_per_set frames of the bench's approach
//     clip (host_sim/render/approach_scene.hpp, defaults: 2 m/s from 6 m to
//     0.6 m), where keypoints grow and the detector flags the obstacle:
//     the detector's worst case and the plan task's TreeExpand;
//   - "intruders": sequence 0 of the rendered intruder set (seed 1,
//     host_sim/render/intruder_scene.hpp): moving objects from a moving
//     camera for motion and track.
// The app runs with motion on and navigation on under the full decision
// policy (every task of firmware/task_table.hpp runs, plan every third
// frame), the replay's CSV sink with pictures, and a vehicle state that
// moves with the rendered camera.
#pragma once
#include <string>

#include "firmware/scheduler.hpp"

namespace loom::host {

struct BudgetWorkloadSpec {
  int width_px = 320;
  int height_px = 240;
  int frames_per_set = 30;
  double frame_rate_hz = 30.0;
};

// Renders both sets as recordings into dir/approach and dir/intruders.
bool render_budget_sets(const BudgetWorkloadSpec& spec, const std::string& dir, std::string* error);

// Ticks a fresh firmware app over each set to its end with `observer`
// installed; the sink writes into dir/out_<set>. False with a reason.
bool run_budget_workload(const BudgetWorkloadSpec& spec, const std::string& dir, fw::TaskRunObserver* observer,
                         std::string* error);

}  // namespace loom::host
