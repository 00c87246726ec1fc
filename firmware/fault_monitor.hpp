// The fault state machine (docs/faults.md): the counted symptoms the
// firmware sees each decide step in, one fault per kind raised or cleared,
// and the one safe reaction in force out. Fixed size (one slot per kind),
// no allocation, no clock: the caller passes the schedule time. Pure.
//
// Per kind, two states and two transitions:
//   clear  --symptom present for confirm_s(kind)-->        raised (onset counted)
//   raised --symptom absent for clear_s(kind)-->           clear
// A symptom from a frame (frozen, corrupt, dark, saturated) is updated when
// detect takes a frame and holds until the next one, so a camera that stops
// after a dark frame stays dark (and goes stale as well).
//
// Each kind has exactly one reaction (reaction_for); several raised faults
// give the most severe one, in the order of FaultReaction:
//   advisory < hover < brake < hand-over.
#pragma once
#include <cstdint>

#include "firmware/frame_health.hpp"
#include "firmware/state_jump.hpp"

namespace loom::fw {

enum class FaultKind : std::uint8_t {
  kPerceptionStale,  // no usable detection for max_detection_age_s (camera stall, long drop bursts)
  kFrozenFrames,     // frames repeated byte for byte
  kCorruptFrames,    // garbled bytes or a frame of the wrong size
  kDarkFrames,
  kSaturatedFrames,
  kFramesLost,       // a jump of the camera's capture index (frames lost before capture)
  kDetectOverrun,    // detect ran over its timetable budget, run after run
  kPoolExhausted,    // capture found no free frame slot
  kStateInvalid,     // the autopilot's state is rejected (NaN, inf) while the link is up
  kStateJump,        // a state that does not follow from the last by physics (state_jump.hpp)
  kLinkLost,         // the autopilot driver reports its link down
};
inline constexpr int kFaultKindCount = 11;
const char* to_string(FaultKind kind);

// In increasing severity; the raised faults' most severe one is flown.
enum class FaultReaction : std::uint8_t {
  kNone,      // fly on
  kAdvisory,  // counted and logged, the flight goes on unchanged
  kHover,     // zero velocity: stop where we are, we cannot see (the stale rule's hover)
  kBrake,     // zero velocity for brake_hold_s: the state cannot be trusted to steer by
  // Loom has no view of the vehicle (no valid state, or no link): zero
  // velocity, and once the symptom has lasted handover_after_s the
  // autopilot's own hold (hal::VehicleCommand::kHandOver); Loom then
  // commands nothing until the pilot enables it again. Never a blind
  // descent: the autopilot, which still has its estimator, holds.
  kHandOver,
};
inline constexpr int kFaultReactionCount = 5;
const char* to_string(FaultReaction reaction);

// The one reaction of each kind (docs/faults.md, the table).
constexpr FaultReaction reaction_for(FaultKind kind) {
  switch (kind) {
    case FaultKind::kFramesLost: return FaultReaction::kAdvisory;
    case FaultKind::kLinkLost: return FaultReaction::kHandOver;
    case FaultKind::kStateJump: return FaultReaction::kBrake;
    case FaultKind::kStateInvalid: return FaultReaction::kHandOver;
    default: return FaultReaction::kHover;
  }
}

struct FaultMonitorConfig {
  // How long a symptom lasts before its fault is raised (s). A light
  // flicker or one late detect run is not a fault; one garbled frame is.
  double frozen_confirm_s = 0.1;      // 3 identical frames at 30 Hz
  double dark_confirm_s = 0.1;        // dark and saturated
  double overrun_confirm_s = 0.1;
  double pool_confirm_s = 0.1;
  double state_invalid_confirm_s = 0.1;
  // How long the symptom is gone before the fault clears and the flight
  // goes on (s).
  double frames_clear_s = 0.5;        // usable frames again (frozen, corrupt, dark, saturated, overrun, pool)
  double frames_lost_clear_s = 1.0;   // the advisory's length after the last loss
  double brake_hold_s = 1.0;          // after the last jump
  double state_clear_s = 1.0;         // valid states again
  double link_clear_s = 1.0;          // link up and sends accepted again
  // kHandOver: how long the view may be gone (the symptom present without a
  // break) with zero velocity commanded before the autopilot's hold is
  // requested. Long enough to ride out a late or dropped telemetry burst
  // (the driver's state_max_age_s is 0.5 s), as short as PX4's own
  // COM_OF_LOSS_T (1.0 s): the autopilot holds with its own estimator,
  // which Loom cannot see.
  double handover_after_s = 1.0;
  // The autopilot's own reaction when setpoints stop (docs/sitl.md): PX4
  // falls back to Position (a hold) after COM_OF_LOSS_T = 1.0 s; ArduPilot
  // stops after GUID_TIMEOUT = 3 s. The bound of kLinkLost: over a lost link
  // nothing Loom sends arrives.
  double autopilot_failsafe_s = 1.0;
  // Detect overruns as a symptom. On the board (the default) they are the
  // board's own. The host simulation turns this off unless it injects an
  // overrun: its task times are the host's, a loaded workstation's
  // preemption, and a flight must not depend on them (docs/faults.md,
  // "Symptoms"; docs/architecture.md, "Determinism").
  bool react_to_overruns = true;
  FrameHealthConfig frame{};
  StateJumpConfig state_jump{};
};

// What decide saw since its last step.
struct FaultSymptoms {
  double t_s = 0.0;
  bool perception_stale = false;
  bool new_frame = false;            // detect took a frame
  FrameVerdict verdict = FrameVerdict::kUsable;  // of that frame
  bool frame_repeated = false;       // that frame is byte-identical to the one before it
  std::uint32_t frames_lost = 0;     // by the capture index
  bool detect_ran = false;           // detect processed a frame
  bool detect_overran = false;       // ... over its budget
  bool pool_exhausted = false;       // capture found no free slot
  bool link_down = false;            // link_status() kDown
  bool state_invalid = false;        // a state was had before, none usable now, the link up
  bool state_jump = false;
};

struct FaultStep {
  std::uint32_t raised = 0;   // bit (1 << kind) per fault raised this step
  std::uint32_t cleared = 0;
  FaultReaction reaction = FaultReaction::kNone;
};

class FaultMonitor {
 public:
  explicit FaultMonitor(const FaultMonitorConfig& config = FaultMonitorConfig{}) : config_(config) {}

  FaultStep step(const FaultSymptoms& symptoms);

  FaultReaction reaction() const { return reaction_; }
  bool active(FaultKind kind) const { return slots_[index(kind)].active; }
  std::uint32_t active_mask() const;
  std::uint32_t onsets(FaultKind kind) const { return slots_[index(kind)].onsets; }
  // Schedule time of the last onset of `kind`; -1 before the first.
  double last_onset_s(FaultKind kind) const { return slots_[index(kind)].onset_s; }
  // How long the symptom of `kind` has been present without a break at
  // schedule time t (0 when it is absent).
  double present_for_s(FaultKind kind, double t_s) const;
  // How long Loom has had no view of the vehicle at schedule time t: a
  // symptom of a kHandOver kind (no valid state, no link) present without
  // a break, whichever of them (a NaN state that becomes a lost link is one
  // loss of view, docs/faults.md, "Stacked faults"); 0 when none is present.
  double view_lost_for_s(double t_s) const { return view_lost_since_s_ >= 0.0 ? t_s - view_lost_since_s_ : 0.0; }
  const FaultMonitorConfig& config() const { return config_; }
  double confirm_s(FaultKind kind) const;
  double clear_s(FaultKind kind) const;

 private:
  struct Slot {
    bool present = false;        // the symptom, as last observed
    bool active = false;
    double since_s = -1.0;       // the symptom has been present since
    double last_present_s = -1.0;
    double onset_s = -1.0;
    std::uint32_t onsets = 0;
  };
  static int index(FaultKind kind) { return static_cast<int>(kind); }

  FaultMonitorConfig config_;
  Slot slots_[kFaultKindCount];
  FaultReaction reaction_ = FaultReaction::kNone;
  double view_lost_since_s_ = -1.0;  // a kHandOver kind's symptom present since (any of them)
};

// The time from a fault's onset to its reaction being commanded that the
// firmware promises (docs/faults.md, "Bounds"), for a decide step every
// period_s: the symptom shows at the first tick after the onset (up to one
// period), the fault is raised confirm_s after that, and the decide step
// of that tick commands the reaction (one more period for the tick grid).
// Perception stale: max_detection_age_s first; frames lost: from the first
// frame after the loss; link lost: the autopilot's failsafe_s.
double reaction_bound_s(FaultKind kind, const FaultMonitorConfig& config, double max_detection_age_s,
                        double period_s);
// For a kind whose reaction is kHandOver: the time from the symptom's
// onset to the hand-over being commanded, when the symptom lasts: it shows
// at the first tick (one period), lasts handover_after_s, and that tick's
// decide step commands it (one more period).
double handover_bound_s(const FaultMonitorConfig& config, double period_s);

}  // namespace loom::fw
