#!/usr/bin/env bash
# loom_flight flown end to end against the simulated autopilot
# (`loom_sim sitl`, docs/sitl.md, "End-to-end flights" and "Safety
# flights"): the unmodified onboard program, started by loom_sim with the
# scenario's mission, through its PX4 / ArduPilot driver over UDP MAVLink,
# on the real clock. Each case checks the expected behaviour, not only the
# exit status.
#   sitl_flights.sh CASE WORK_DIR LOOM_SIM LOOM_FLIGHT SOURCE_DIR PORT SANITIZED
# Cases (AP is px4 or ardupilot):
#   px4_demo px4_hanging ardupilot_demo ardupilot_hanging
#       the scenario's goal reached: RESULT: success, exit 0
#   px4_no_prestream   loom_flight with test_px4_prestream_s = 0 (a wrapper adds the key):
#       OFFBOARD refused (DENIED), the vehicle stays in Position, said once
#   px4_stream_stop    loom_flight stopped (SIGSTOP) for 3 s mid-flight by a wrapper:
#       PX4's offboard-loss failsafe to Position; the mode change is not fought
#   AP_link_loss       every datagram dropped both ways for a window: the autopilot's own
#       failsafe (PX4) or time-out (ArduPilot), Loom hands over and never takes the mode back
#   AP_takeover_gap    the pilot switches mode during a pause of the heartbeats: not taken back
#   AP_oneway_loss     telemetry lost one way: zero velocity, the autopilot's hold, no descent
#   AP_positions_stop  heartbeats go on, positions stop: the same
#   AP_disarmed_ground disarmed on the ground, then armed and taken off: nothing commanded
#       before, then the mission flown from where the vehicle is
#   AP_foreign_component  NaN and 5 m-off positions from another component: ignored, goal reached
#   AP_stray_sender    a ground station's heartbeat reaches the port first: ignored, goal reached
#   AP_signing_ok      the autopilot signs and requires signing, loom_flight has the key: goal reached
#   AP_signing_none    ... loom_flight has no key: its frames refused, nothing flown, said once
#   AP_signing_wrong   ... another key: every frame refused, start-up fails, said
#   AP_refusals        every mode request refused: said once with the autopilot's words, the stream stops
#   px4_reenable_rc    the pilot takes the mode, then his enable switch off and on: Loom flies again
#   ardupilot_reenable_gcs  the same with the ground station's MAV_CMD_USER_1
# Real-time flights mean nothing under qemu-user or the sanitizers: skipped (77), saying so.
set -euo pipefail
case_name="$1" work="$2/$1" loom_sim="$3" loom_flight="$4" src="$5" port="$6" sanitized="${7:-0}"
if [[ "${LOOM_UNDER_EMULATION:-0}" == 1 ]]; then
  echo "sitl_flights: $case_name skipped: under emulation a real-time flight is not meaningful (the host build flies it)"
  exit 77
fi
if [[ "$sanitized" == 1 || "$sanitized" == ON ]]; then
  echo "sitl_flights: $case_name skipped: under the sanitizers a real-time flight is not meaningful (the release build flies it)"
  exit 77
fi
rm -rf "$work"
mkdir -p "$work"
fail() { echo "sitl_flights: $case_name: FAIL: $*"; exit 1; }
log="$work/run.log"
# run_sitl AUTOPILOT SCENARIO [loom_sim options...]: the run's output in $log, its exit status in $rc.
run_sitl() {
  local autopilot="$1" scenario="$2"
  shift 2
  set +e
  "$loom_sim" sitl --autopilot "$autopilot" --scenario "$scenario" --out "$work/out" --link-port "$port" \
    --frames-socket "$work/frames.sock" "$@" >"$log" 2>&1
  rc=$?
  set -e
  grep -E '^(t=|RESULT|autopilot|loop: [0-9]|loom_flight: autopilot)' "$log" | grep -v 'setpoint ignored' || true
}
expect() {  # expect PATTERN WHAT: an extended regular expression the run's output must hold
  grep -Eq "$1" "$log" || fail "$2 (no '$1' in $log)"
}
expect_not() {  # expect_not PATTERN WHAT: a pattern the run's output must not hold
  if grep -Eq "$1" "$log"; then fail "$2 ('$1' in $log)"; fi
}
expect_count() {  # expect_count N PATTERN WHAT: exactly N lines hold the pattern (a notice said once)
  local n
  n=$(grep -Ec "$2" "$log" || true)
  [[ "$n" == "$1" ]] || fail "$3 ($n lines with '$2', not $1)"
}
field() {  # field NAME: a number of the RESULT line
  grep '^RESULT' "$log" | tr ' ' '\n' | sed -n "s/^$1=//p" | head -1
}
wrapper() {  # wrapper NAME BODY: an executable script that starts loom_flight
  printf '#!/bin/sh\n%s\n' "$2" >"$work/$1"
  chmod +x "$work/$1"
}
# The vehicle never went more than 0.2 m below its start altitude: no blind descent.
expect_no_descent() {
  awk -v lo="$(field min_altitude_m)" -v start="$(field start_altitude_m)" 'BEGIN { exit !(lo >= start - 0.2) }' ||
    fail "descended: min_altitude_m=$(field min_altitude_m), start_altitude_m=$(field start_altitude_m)"
}
expect_no_violation() {
  expect '^RESULT: .* violations=0 grounded_setpoints=0 ' "no mode taken back, nothing commanded on the ground"
}
demo="$src/host_sim/scenarios/demo.scn"
open="$src/tests/onboard/sitl_open.scn"
short="$src/tests/onboard/sitl_short.scn"
ap="${case_name%%_*}"
kind="${case_name#*_}"
if [[ "$ap" == px4 ]]; then pilot_mode=POSCTL hold_mode=AUTO.LOITER our_mode=OFFBOARD
else pilot_mode=LOITER hold_mode=LOITER our_mode=GUIDED; fi
key="$src/tests/onboard/signing_test.key"  # tests only: the signing tests' key (never a real vehicle's)
cp "$key" "$work/autopilot.key" && chmod 600 "$work/autopilot.key"
printf '00112233445566778899aabbccddeeff00112233445566778899aabbccddeeff\n' >"$work/other.key" && chmod 600 "$work/other.key"
case "$kind" in
  demo | hanging)
    run_sitl "$ap" "$src/host_sim/scenarios/$kind.scn" --flight-binary "$loom_flight"
    [[ $rc -eq 0 ]] || fail "exit $rc, not 0"
    expect '^RESULT: success reason=goal_reached .* refusals=0 failsafes=0 setpoint_timeouts=0 violations=0' "the goal reached"
    expect 'autopilot: [a-z0-9]+ fly, control active, link up' "loom_flight in control at the end"
    expect 'bad_crc=0 ' "a clean link"
    ;;
  intruder)
    # A crossing intruder with the full decision: the motion and track tasks,
    # the obstacle states and the planner through the real program.
    run_sitl "$ap" "$src/host_sim/scenarios/intruder.scn" --flight-binary "$loom_flight" --policy full
    [[ $rc -eq 0 ]] || fail "exit $rc, not 0"
    expect '^RESULT: success reason=goal_reached .* refusals=0 failsafes=0 setpoint_timeouts=0 violations=0' "the goal reached past the intruder"
    expect 'bad_crc=0 ' "a clean link"
    ;;
  no_prestream)
    wrapper flight "exec '$loom_flight' \"\$@\" --test_px4_prestream_s 0"
    run_sitl px4 "$open" --flight-binary "$work/flight" --timeout-s 6
    [[ $rc -eq 1 ]] || fail "exit $rc, not 1"
    expect 'refused: OFFBOARD refused \(DENIED\): setpoint stream 0\.[0-9]+ s, needs > 1\.0 s' "the refusal"
    expect '^RESULT: failure reason=timeout .* mode_changes=0 refusals=1 failsafes=0' "a timeout in Position"
    expect 'autopilot: px4 fly, control mode_refused' "loom_flight's driver refused"
    expect 'refusals=1 .*denied=1 ' "the DENIED ack counted"
    expect_count 1 '^loom_flight: autopilot: px4 refused OFFBOARD' "the refusal said once on stderr"
    ;;
  stream_stop)
    # $$ in the subshell is the wrapper's pid, which exec hands to loom_flight.
    wrapper flight "( sleep 4; kill -STOP \$\$; sleep 3; kill -CONT \$\$ ) &
exec '$loom_flight' \"\$@\""
    run_sitl px4 "$open" --flight-binary "$work/flight" --timeout-s 10
    [[ $rc -eq 1 ]] || fail "exit $rc, not 1"
    expect 'mode: mode POSCTL -> OFFBOARD' "OFFBOARD granted first"
    expect 'failsafe: offboard setpoints lost for 1\.0[0-9]+ s .*OFFBOARD -> POSCTL' "the failsafe"
    expect '^RESULT: failure reason=timeout .* failsafes=1 .* violations=0 ' "held in Position to the end, not taken back"
    expect 'autopilot: px4 fly, control overridden' "the mode change not fought"
    ;;
  link_loss)
    if [[ "$ap" == px4 ]]; then run_sitl px4 "$short" --flight-binary "$loom_flight" --link-loss-at 3 --link-loss-for 4 --timeout-s 10
    else run_sitl ardupilot "$short" --flight-binary "$loom_flight" --link-loss-at 3 --link-loss-for 4 --timeout-s 10; fi
    [[ $rc -eq 1 ]] || fail "exit $rc, not 1 (the vehicle holds: no goal)"
    expect_no_violation
    expect 'link_to_stale=1 link_to_down=1' "the gap seen"
    expect "autopilot: $ap fly, control handed_over" "handed over"
    expect "^RESULT: .* final_mode=$hold_mode|^RESULT: .* final_mode=$pilot_mode" "the autopilot's hold at the end"
    if [[ "$ap" == px4 ]]; then expect 'failsafe: offboard setpoints lost' "PX4's own failsafe in the gap"
    else expect 'GUID_TIMEOUT' "ArduPilot's GUIDED time-out in the gap"; expect "final_mode=LOITER" "the hold asked again when the link came back"; fi
    expect_count 1 '^loom_flight: autopilot: no valid vehicle state' "the hand-over said once"
    expect_no_descent
    ;;
  takeover_gap)
    run_sitl "$ap" "$short" --flight-binary "$loom_flight" --event heartbeat_gap@3.5:2 --event pilot_mode@4.5 --timeout-s 9
    [[ $rc -eq 1 ]] || fail "exit $rc, not 1 (the pilot flies: no goal)"
    expect_no_violation
    expect "pilot: the pilot switches to $pilot_mode" "the pilot's switch"
    expect "^RESULT: .* final_mode=$pilot_mode " "the pilot's mode at the end"
    expect "autopilot: $ap fly, control (overridden|mode_refused)" "disengaged"
    expect_count 1 "^loom_flight: autopilot: the mode changed $our_mode -> $pilot_mode" "the loss said once"
    ;;
  oneway_loss | positions_stop)
    if [[ "$kind" == oneway_loss ]]; then event=telemetry_loss@4:3; else event=positions_stop@4:3; fi
    run_sitl "$ap" "$short" --flight-binary "$loom_flight" --event "$event" --timeout-s 9
    [[ $rc -eq 1 ]] || fail "exit $rc, not 1 (the autopilot holds: no goal)"
    expect_no_violation
    expect "mode: mode $our_mode -> $hold_mode \(requested" "the autopilot's hold requested by Loom"
    expect "^RESULT: .* final_mode=$hold_mode " "the hold at the end"
    expect 'handovers=1 hold_requests=[12] hold_confirmations=1' "one hand-over, confirmed"
    expect_count 1 '^loom_flight: autopilot: no valid vehicle state' "the hand-over said once"
    expect_no_descent
    ;;
  disarmed_ground)
    run_sitl "$ap" "$short" --flight-binary "$loom_flight" --start-on-ground --event arm_takeoff@3 --timeout-s 20
    [[ $rc -eq 0 ]] || fail "exit $rc, not 0"
    expect_no_violation
    expect 'start-up: waiting for the pilot to arm and take off \(armed=no, landed state on_ground\)' "said it waits"
    expect 'pilot: the pilot arms' "the pilot armed"
    expect '^RESULT: success reason=goal_reached' "then the mission flown"
    # No mode request before the pilot's take-off: the first request is after the arming line.
    awk '/pilot: the pilot arms/ { armed = 1 } /mode: mode .* -> (OFFBOARD|GUIDED)/ && !armed { exit 1 }' "$log" ||
      fail "a mode change before the pilot armed"
    ;;
  foreign_component)
    run_sitl "$ap" "$short" --flight-binary "$loom_flight" --event foreign_component@2:4
    [[ $rc -eq 0 ]] || fail "exit $rc, not 0"
    expect '^RESULT: success reason=goal_reached' "the goal reached"
    expect 'foreign_frames=[1-9][0-9]* ' "the other component's frames counted"
    expect 'invalid_states=0' "none of its NaN positions taken"
    expect_no_descent
    ;;
  stray_sender)
    run_sitl "$ap" "$short" --flight-binary "$loom_flight" --event stray_sender@0
    [[ $rc -eq 0 ]] || fail "exit $rc, not 0"
    expect '^RESULT: success reason=goal_reached' "the goal reached"
    expect 'datagrams_from_other_senders=[1-9][0-9]* peer_binds=1 ' "the stray's datagrams dropped, the autopilot bound once"
    expect 'from_other_peers=[1-9]' "the UDP link counted them"
    ;;
  signing_ok)
    wrapper flight "exec '$loom_flight' \"\$@\" --signing_key_file '$work/autopilot.key'"
    run_sitl "$ap" "$short" --flight-binary "$work/flight" --signing-key-file "$work/autopilot.key"
    [[ $rc -eq 0 ]] || fail "exit $rc, not 0"
    expect '^RESULT: success reason=goal_reached .* unsigned_refused=0 bad_signatures=0 ' "signed both ways"
    expect 'bad_signatures=0 unsigned_refused=0 signatures_replayed=0' "every frame from the autopilot accepted"
    ;;
  signing_none)
    run_sitl "$ap" "$short" --flight-binary "$loom_flight" --signing-key-file "$work/autopilot.key" --timeout-s 7
    [[ $rc -eq 1 ]] || fail "exit $rc, not 1"
    expect '^RESULT: failure .* unsigned_refused=[1-9]' "our unsigned frames refused by the autopilot"
    expect "^RESULT: .* mode_changes=0 " "nothing flown"
    expect_count 1 '^loom_flight: autopilot: the autopilot signs its frames but no signing_key_file is set' "said once"
    ;;
  signing_wrong)
    wrapper flight "exec '$loom_flight' \"\$@\" --signing_key_file '$work/other.key'"
    run_sitl "$ap" "$short" --flight-binary "$work/flight" --signing-key-file "$work/autopilot.key" --timeout-s 8
    [[ $rc -eq 1 ]] || fail "exit $rc, not 1"
    expect_count 1 '^loom_flight: autopilot: frames with a bad signature are refused' "said once"
    expect 'loom_flight: start-up: no valid vehicle state' "start-up fails: nothing to fly by"
    expect "^RESULT: .* mode_changes=0 " "nothing flown"
    ;;
  refusals)
    run_sitl "$ap" "$short" --flight-binary "$loom_flight" --event refuse_modes@0 --timeout-s 6
    [[ $rc -eq 1 ]] || fail "exit $rc, not 1"
    expect "^RESULT: failure reason=timeout .* mode_changes=0 refusals=1 " "refused once, never asked again"
    expect "autopilot: $ap fly, control mode_refused" "the driver refused"
    expect_count 1 "^loom_flight: autopilot: $ap refused $our_mode \(COMMAND_ACK DENIED\); it said \"[A-Z][a-z]+ refused" \
      "said once with the autopilot's STATUSTEXT"
    expect 'autopilot statustext: autopilot says' "the STATUSTEXT logged"
    # The stream stopped at the refusal: the refusal's time plus a second, no more setpoints (PX4: the pre-stream only).
    if [[ "$ap" == px4 ]]; then expect 'setpoints=[1-2][0-9] ' "PX4: the pre-stream only"; else expect 'setpoints=[0-9] ' "ArduPilot: almost none"; fi
    ;;
  reenable_rc)
    run_sitl px4 "$short" --flight-binary "$loom_flight" --rc-channel 7 --event rc@0.5:1900 --event pilot_mode@4 \
      --event rc@5:1000 --event rc@5.5:1900 --timeout-s 20
    [[ $rc -eq 0 ]] || fail "exit $rc, not 0"
    expect_no_violation
    expect 'the pilot switches to POSCTL' "the pilot took the mode"
    expect 'Loom enabled by the enable switch' "the switch enabled it again"
    expect '^RESULT: success reason=goal_reached .* mode_changes=3 ' "flown again to the goal"
    ;;
  reenable_gcs)
    run_sitl ardupilot "$short" --flight-binary "$loom_flight" --event pilot_mode@3 --event gcs_enable@4 --timeout-s 20
    [[ $rc -eq 0 ]] || fail "exit $rc, not 0"
    expect_no_violation
    expect "Loom enabled by the ground station's enable command" "the command enabled it again"
    expect 'enable_commands=1 ' "the command counted"
    expect '^RESULT: success reason=goal_reached .* mode_changes=3 ' "flown again to the goal"
    ;;
  *) fail "unknown case" ;;
esac
echo "sitl_flights: $case_name passed: $(grep '^RESULT' "$log")"
