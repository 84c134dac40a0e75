#pragma once
// Idle time jumped (the in-process rig, rig.h): when no command executes and the arm, the wrist,
// the fingers and every object are still (workcell::WorkcellRunner::at_rest), nothing can happen
// before the first of
//  - the link's next delivery (link::InMemoryLink::next_delivery_time),
//  - the station's next event of its own (station::Station::next_event_s: a loop cycle, a
//    recovery timeout, a stream the operator closes, a send, a retransmission),
//  - the workcell's next WorkcellState (emitted by the physics step that reaches its time),
// so the rig advances the clock over those ticks without stepping the physics: the workcell's
// clock moves by whole physics steps (WorkcellRunner::skip_steps, which also draws the sensor
// noise the skipped steps would have drawn), and every event falls on the tick it would have
// fallen on when stepped.
//
// What jumping assumes (docs/experiments.md): a workcell at rest stays at rest until a message or
// its own state report (the servo holds a still arm still; resting objects stay put), and the
// controller's filters, which the skipped steps would have fed with readings of a still arm, do
// not change what happens next. Stepped and jumped runs of the shipped scenarios give the same
// reports within the tolerances of tests/tools/run/idle_jump_test.cpp.

#include <cstdint>
#include <optional>

namespace teleprog::run {

/// The end of the idle time: the first time at which something may happen, capped at
/// max_time_s. `state_due_s` is the workcell's next state time, `dt_s` its physics step: the
/// tick that emits the state starts one step before it.
double idle_until_s(std::optional<double> link_next_s, std::optional<double> station_next_s, double state_due_s,
                    double dt_s, double max_time_s);

/// Ticks of the physics clock that fall before `until_s`, from the tick at step `step` (the
/// clock reads double(step) * dt_s, as the simulation counts it): the ticks a jump skips.
std::int64_t idle_ticks(std::int64_t step, double dt_s, double until_s);

}  // namespace teleprog::run
