// The fixed workload `loom_sim budget-check` counts: the unmodified
// firmware app over two sets rendered on the spot from procedural textures
// (the last frames of the bench's approach clip, sequence 0 of the intruder
// set), so the counts depend only on the build; the sets, the app's
// configuration and the vehicle's state:
// docs/timing-budget.md, "Instruction budgets".
#pragma once
#include <string>

#include "firmware/board_profiles.hpp"
#include "firmware/scheduler.hpp"

namespace loom::host {

struct BudgetWorkloadSpec {
  fw::BoardId board = fw::BoardId::kPi4;  // whose timetable the app runs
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
