// Turns the simulation's state into what ui/ draws (Scene, Snapshot, UiModel). Used by the desktop
// app every frame and by the headless --screenshot.
#pragma once

#ifdef FORCELAB_HAVE_UI

#include "app/runtime/live_session.hpp"
#include "app/runtime/simulation.hpp"
#include "ui/panels.hpp"
#include "ui/snapshot.hpp"

namespace forcelab::app {

/// The static scene of a run: arm shapes and the surface box (in the task frame: its contact
/// face is z = 0 and it extends to +z, into the surface).
ui::Scene sceneOf(const Simulation& sim);
/// A frame the UI draws, from a LiveFrame.
ui::Snapshot snapshotOf(const LiveFrame& f, const Simulation& sim);
/// Fills the model's data fields from a frame (the UI-side state is kept). `rt`: the periodic
/// thread's timing (jitter, overruns), null when none runs.
void fillModel(ui::UiModel& m, const LiveFrame& f, const Simulation& sim, const TimingStats* rt);
ui::TelemetrySample sampleOf(const TelemetryPoint& p);
/// A plot marker for something that happened in the session.
ui::EventMark markOf(const Marker& m);
/// The LiveFrame of a simulation that is not running (headless, after the run).
LiveFrame frameOf(const Simulation& sim);

}  // namespace forcelab::app

#endif
