// The desktop app: an open-ended live session. The SDL window and its ImGui panels run on the
// main thread, the gamepad is read on the same thread (SDL wants its events there), the
// simulation runs on the periodic real-time thread until the window closes. The UI draws a copied
// LiveFrame and sends typed Requests; nothing it does can make the control thread wait, and the
// log's export reads the ring while the arm keeps running.
#include "app/front/desktop.hpp"

#include <SDL.h>

#include <atomic>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <functional>
#include <limits>
#include <optional>
#include <thread>

#include "app/analysis/log_reader.hpp"
#include "app/analysis/metrics.hpp"
#include "app/front/background_job.hpp"
#include "app/front/figures.hpp"
#include "app/front/headless.hpp"
#include "app/front/reference.hpp"
#include "app/front/report.hpp"
#include "app/input/reader.hpp"
#include "app/input/rumble.hpp"
#include "app/input/virtual_pad.hpp"
#include "app/output/atomic_file.hpp"
#include "app/output/log_csv.hpp"
#include "app/output/run_outputs.hpp"
#include "app/output/session_writer.hpp"
#include "app/runtime/live_session.hpp"
#include "app/runtime/simulation.hpp"
#include "app/sweep/results.hpp"

#ifdef FORCELAB_HAVE_UI
#include "app/front/timing_window.hpp"
#include "app/front/ui_bridge.hpp"
#include "ui/offscreen.hpp"
#include "ui/window.hpp"
#endif

namespace forcelab::app {

#ifndef FORCELAB_HAVE_UI

int runDesktop(const Scenario&, const Options&) {
  sayError("built without the desktop app (FORCELAB_BUILD_UI=OFF); use --headless");
  return 1;
}

#else

namespace {

using Clock = std::chrono::steady_clock;

/// The session record's capacity: 256 Ki reader samples that changed (2.4 h of a stick moved
/// without pause at 30 Hz; 15 MB) and a quarter as many actions.
constexpr std::size_t kRecordInputs = 1u << 18;

double secondsSince(Clock::time_point t0) {
  return std::chrono::duration<double>(Clock::now() - t0).count();
}

/// Everything of one loaded scenario: the session and the UI's view of it.
struct Loaded {
  std::unique_ptr<LiveSession> session;
  const Simulation* sim = nullptr;  // owned by the session; read-only parts (arm, scenario)
  ui::Scene scene;
};

bool load(Scenario sc, const Options& o, LiveInput& input, Loaded& out, std::string& err,
          bool play_script) {
  if (o.log_memory_mb > 0) sc.log.memory_mb = o.log_memory_mb;
  Simulation::Options so;
  so.mode = RunMode::kSession;
  so.record_inputs = kRecordInputs;
  so.locks_memory = true;  // the real-time thread locks memory
  std::unique_ptr<Simulation> sim = Simulation::create(sc, err, so);
  if (!sim) return false;
  printNotices(*sim);
  sim->setLiveInput(&input);
  if (play_script) sim->playScript();
  const Simulation* raw = sim.get();
  auto session = std::make_unique<LiveSession>(std::move(sim));
  if (!session->start(/*stop_at_end=*/false, err)) return false;
  out.session = std::move(session);
  out.sim = raw;
  out.scene = sceneOf(*raw);
  return true;
}

/// Export CSV on a thread of its own: the ring is read while the control thread appends to it,
/// and the UI keeps drawing meanwhile.
std::function<std::string()> exportJob(const RunLog& log, int joints, std::string path) {
  return [&log, joints, p = std::move(path)] {
    std::string err;
    CsvResult res;
    const bool ok = writeLogCsv(log, joints, p, err, /*live=*/true, &res);
    std::string msg = ok ? "exported " + std::to_string(res.rows) + " rows to " + p : err;
    if (ok && res.lost > 0)
      msg += " (" + std::to_string(res.lost) + " oldest rows overwritten meanwhile)";
    return msg;
  };
}

/// The live run's metrics, measured on a thread of its own once a second: over the reference's
/// span when there is a reference (the same stretch of both runs), else over the last 30 s.
constexpr double kLiveMetricsWindowS = 30.0;

/// A scripted click on a widget (the virtual gamepad's `click`): the app's own mouse moves to the
/// widget's centre, presses for a frame and releases, through ImGui as a real click does.
struct ScriptedClick {
  std::string widget;
  int frame = 0;
};

/// "save session": the record is written between two cycles (the session pauses for it, for a
/// few milliseconds, and resumes).
/// Runs `fn` between two cycles: the session pauses for it (the arm holds its last command) and
/// resumes if it was running. False when the control thread did not acknowledge the pause.
template <class F>
bool whilePaused(LiveSession& session, F&& fn) {
  LiveFrame f;
  session.latest(f);
  const bool was_paused = f.paused;
  session.post(Request{req::Pause{true}});
  for (int i = 0; i < 200; ++i) {  // the control thread acknowledges within a period
    session.latest(f);
    if (f.paused) break;
    std::this_thread::sleep_for(std::chrono::milliseconds(2));
  }
  if (f.paused) fn();
  if (!was_paused) session.post(Request{req::Pause{false}});
  return f.paused;
}

std::string saveSession(LiveSession& session, const std::string& path) {
  std::string err, warning;
  bool ok = false;
  if (!whilePaused(session, [&] { ok = writeSessionScenario(session.sim(), path, err, &warning); }))
    return "cannot save the session: the control thread did not pause";
  if (!ok) return err;
  return "saved the session to " + path + (warning.empty() ? "" : " (" + warning + ")");
}

/// What "replay with" runs: the session so far (its record, once an input has moved the arm), or
/// else the loaded scenario's own script, parsed with controller.type set to `type` (the replay
/// rule drops the original law's gains). Nullopt with `message` when it cannot.
std::optional<Scenario> replayScenario(LiveSession& session, const std::string& type,
                                       std::string& what, std::string& message) {
  const Scenario& cur = session.sim().scenario();
  ParseOptions po;
  po.overrides.push_back(makeOverride("controller.type", type));
  std::string text;
  bool moved = false;
  if (!whilePaused(session, [&] {
        const SessionRecord* rec = session.sim().record();
        if (!rec) return;
        for (const auto& in : rec->inputs) moved = moved || in.axes.cwiseAbs().maxCoeff() > 0;
        if (moved) text = sessionScenarioText(session.sim(), cur.file);
      })) {
    message = "cannot replay: the control thread did not pause";
    return std::nullopt;
  }
  ScenarioError se;
  std::optional<Scenario> sc;
  if (moved) {
    what = "the session so far";
    sc = parseScenarioText(text, cur.file, FORCELAB_ASSET_DIR, se, po);
  } else {
    what = std::filesystem::path(cur.file).filename().string() + "'s script";
    sc = parseScenario(cur.file, FORCELAB_ASSET_DIR, se, po);
  }
  if (!sc) message = "cannot replay with " + type + ": " + se.str();
  return sc;
}

/// What a hover on each map cell says: the axis values, the runs' classes and the worst run.
std::vector<std::string> sweepCellTexts(const sweep::SweepDir& sd) {
  const sweep::MapData& map = sd.map;
  const sweep::Axis& ax = sd.spec.axes[static_cast<std::size_t>(sd.spec.map.x_axis)];
  const sweep::Axis& ay = sd.spec.axes[static_cast<std::size_t>(sd.spec.map.y_axis)];
  std::vector<std::string> out(map.cells.size());
  for (int r = 0; r < map.rows; ++r)
    for (int c = 0; c < map.columns; ++c) {
      const sweep::MapCell& cell = map.at(c, r);
      std::string& t = out[static_cast<std::size_t>(r * map.columns + c)];
      t.append(ax.key).append(" = ").append(ax.values[static_cast<std::size_t>(c)]);
      t.append(", ").append(ay.key).append(" = ").append(ay.values[static_cast<std::size_t>(r)]);
      if (cell.rows.empty()) {
        t.append("\nno run");
        continue;
      }
      t.append("\n").append(std::to_string(cell.rows.size()));
      t.append(cell.rows.size() == 1 ? " run:" : " runs:");
      for (std::size_t i : cell.rows)
        t.append(" ").append(analysis::outcomeName(sd.results.rows[i].cls));
      const sweep::ResultRow& w = sd.results.rows[cell.worst];
      t.append("\nworst: seed ").append(std::to_string(w.seed)).append(", ");
      t.append(analysis::outcomeName(w.cls));
      if (const auto v = sd.results.metric(w, sd.spec.map.color))
        t.append(", ").append(sd.spec.map.color).append(" ").append(fmt("%.4g", *v));
      if (!w.safety_stop.empty()) t.append(" (").append(w.safety_stop).append(")");
      if (!w.reason.empty()) t.append("\n").append(w.reason);
      t.append("\nclick: load this run into the session");
    }
  return out;
}

}  // namespace

int runDesktop(const Scenario& first, const Options& o) {
  std::string err;
  // --out first: a folder that cannot take the outputs is found now, not when the window closes.
  if (!o.out.empty() && !checkOutputDir(o.out, err)) {
    sayError(err);
    return 2;
  }
  // The gamepad keeps driving when another window has the focus (a teleoperator looks at other
  // tools too); SDL's default drops joystick events in the background.
  SDL_SetHint(SDL_HINT_JOYSTICK_ALLOW_BACKGROUND_EVENTS, "1");
  std::optional<analysis::RunSignals> first_reference;
  if (!o.reference.empty()) {
    first_reference.emplace();
    if (!analysis::readLogCsv(o.reference, *first_reference, err, /*all_signals=*/true)) {
      sayError("--reference: " + err);
      return 2;
    }
  }
  std::optional<sweep::SweepDir> sweep_dir;
  if (!o.sweep_results.empty()) {
    ConfigError ce;
    sweep_dir = sweep::openSweep(o.sweep_results, ce);
    if (!sweep_dir) {
      sayError("--sweep-results: " + ce.str());
      return 2;
    }
  }
  ui::Window win;
  ui::WindowOptions wo;
  wo.title = "forcelab - " + first.file;
  if (!win.open(wo, err)) {
    sayError("cannot open the window: " + err + " (use --headless without a display)");
    return 1;
  }
  InputDevice dev(o.mapping);
  if (!dev.init(err)) sayError("gamepad: " + err);
  if (!o.controller_db.empty()) {
    if (dev.addMappingsFromFile(o.controller_db, err) < 0) sayError(err);
  }
  win.on_event = [&dev](const SDL_Event& e) { dev.handleEvent(e); };
  VirtualPad* pad = o.pad.get();  // parsed by the command line
  if (pad != nullptr && !pad->attach(err)) {
    sayError(err);
    return 1;
  }
  LiveInput input;
  Loaded run;
  if (!load(first, o, input, run, err, o.play_script)) {
    sayError(err);
    return 2;
  }
  if (stop_signals::requested()) {
    run.session->stop();
    return interruptedAtStart();
  }
  ui::UiModel model;
  model.strategies = ui::strategyEntries();
  for (const auto& r : describeAxes(dev.mapping()))
    model.input.axes.push_back({r.what, r.source, r.scale});
  for (const auto& r : describeActions(dev.mapping()))
    model.input.actions.push_back({r.what, r.source, r.scale});
  LiveFrame frame;
  ui::UiRequests req;
  std::string message;
  TimingWindow timing;
  BackgroundJob<std::string> exporter;
  // The comparison: a reference run and its metrics, the run before the last reset/load/replay,
  // and the live run's metrics measured once a second on the job's thread.
  std::optional<ui::ReferenceRun> previous;
  std::optional<analysis::RunMetrics> previous_metrics, reference_metrics;
  BackgroundJob<analysis::RunMetrics> metrics_job;
  auto last_metrics = Clock::now() - std::chrono::seconds(1);
  auto setReference = [&](ui::ReferenceRun r, analysis::RunMetrics rm) {
    model.reference = std::move(r);
    reference_metrics = std::move(rm);
    last_metrics = Clock::now() - std::chrono::seconds(1);  // the table now, not in a second
  };
  // Before a session ends: its rows become the previous run (every signal, for the ghost lines).
  auto keepPrevious = [&](const std::string& what) {
    metrics_job.wait();  // it reads the ending session's log
    metrics_job.take();
    analysis::RunSignals s = analysis::signalsOf(run.session->sim().log(), SIZE_MAX, true);
    if (s.size() == 0) return;
    previous_metrics = analysis::computeMetrics(s);
    const std::string name = runName(s, what);
    previous = referenceOf(std::move(s), name);
    model.previous_name = name;
  };
  auto showSweep = [&model](const sweep::SweepDir& sd) {
    model.sweep_map = mapFigureOf(sd.spec, sd.results, sd.map);
    model.sweep_name = sd.dir;
    model.sweep_cells = sweepCellTexts(sd);
    model.sweep_window = true;
  };
  if (sweep_dir) showSweep(*sweep_dir);
  if (first_reference) {
    analysis::RunMetrics rm = analysis::computeMetrics(*first_reference);
    const std::string name = runName(*first_reference, o.reference);
    setReference(referenceOf(std::move(*first_reference), name), std::move(rm));
  }
  std::vector<ScriptedClick> clicks;
  bool rumble_on = true;
  double rumble_sent = -1;
  auto last_rumble = Clock::now();
  auto last_frame = Clock::now();
  auto last_stats = Clock::now() - std::chrono::seconds(1);

  // The virtual gamepad's timeline starts with the first frame (not with the process: start-up
  // takes longer on a loaded machine, and the pad's events need the opened controller).
  const auto t_start = Clock::now();
  auto post = [&](const Request& r) { run.session->post(r); };
  auto act = [&](const act::Action& a) { run.session->post(Request{a}); };
  auto switchTo = [&](int idx) {
    const auto& all = control::strategies();
    if (idx < 0 || idx >= static_cast<int>(all.size())) return;
    const auto& info = all[static_cast<size_t>(idx)];
    const control::ParamValues p = run.sim->paramsFor(info, {});
    run.session->requestSwitch(info, p);
    message = "switched to " + std::string(info.type) + " (eq. " + std::string(info.equation) + ")";
  };

  while (!stop_signals::requested()) {
    const auto now = Clock::now();
    timing.frame(std::chrono::duration<double, std::milli>(now - last_frame).count());
    last_frame = now;
    if (pad) {
      pad->play(secondsSince(t_start));
      for (auto& id : pad->takeClicks()) clicks.push_back({std::move(id), 0});
    }
    if (!win.pollEvents()) break;

    // Input: the device is read here and published to the control thread's 30 Hz reader.
    const InputSample in = dev.read();
    input.publish(in.axes, in.connected || in.keyboard);
    for (auto& m : dev.takeMessages()) message = m;
    const auto& names = dev.mapping().strategies;
    if (in.has(Action::kNextStrategy) || in.has(Action::kPreviousStrategy) || in.select >= 0) {
      const int cur = frame.strategy;
      int pos = -1;
      for (size_t i = 0; i < names.size(); ++i)
        if (control::strategyIndex(names[i]) == cur) pos = static_cast<int>(i);
      if (!names.empty()) {
        const int n = static_cast<int>(names.size());
        const int next = in.select >= 0                  ? in.select
                         : in.has(Action::kNextStrategy) ? (pos + 1) % n
                                                         : (pos <= 0 ? n - 1 : pos - 1);
        switchTo(control::strategyIndex(names[static_cast<size_t>(next)]));
      }
    }
    if (in.has(Action::kToggleSwitching)) act(act::Bidirectional{!frame.bidirectional});
    if (in.has(Action::kZeroSensor)) act(act::ZeroSensor{});
    if (in.has(Action::kStop)) act(act::SafetyStop{control::SafetyReason::kOperator});

    // Frame, telemetry and markers from the control thread.
    run.session->latest(frame);
    TelemetryPoint tp;
    const double wall = secondsSince(t_start);
    while (run.session->popTelemetry(tp)) {
      if (!model.force_plot.paused) model.history.push(sampleOf(tp));
      timing.add(tp, wall);
    }
    Marker mk;
    while (run.session->popMarker(mk)) {
      model.marks.push_back(markOf(mk));
      if (model.marks.size() > 512) model.marks.erase(model.marks.begin());
    }
    run.session->collectRetired();
    fillModel(model, frame, *run.sim, run.session->timing());
    if (Clock::now() - last_stats > std::chrono::milliseconds(250)) {
      // The live Figure 3, four times a second (sorting the window for p99 each frame would
      // cost the UI more than it shows).
      model.timing = timingRows(timing, frame.strategy);
      model.timing_window_s = timing.spanS();
      model.realtime_factor = timing.realtimeFactor();
      last_stats = Clock::now();
    }
    model.ui_frame_ms = timing.frameMs();
    model.ui_fps = timing.fps();
    model.input.connected = in.connected;
    model.input.source = frame.script_playing
                             ? "script"
                             : (in.connected ? "gamepad" : (in.keyboard ? "keyboard" : "none"));
    model.input.name = dev.name();
    model.input.raw = dev.rawAxes();
    model.input.rumble_available = dev.hasRumble();
    model.input.rumble_enabled = rumble_on;
    model.run.exporting = exporter.busy();
    if (auto r = exporter.take()) message = *r;
    if (!metrics_job.busy() && Clock::now() - last_metrics > std::chrono::seconds(1)) {
      const RunLog& log = run.session->sim().log();
      const bool ref = model.reference && !model.reference->t.empty();
      const double t_end =
          ref ? model.reference->t.back() : std::numeric_limits<double>::infinity();
      const auto rows =
          ref ? SIZE_MAX
              : static_cast<std::size_t>(kLiveMetricsWindowS * run.sim->scenario().rates.control);
      metrics_job.start([&log, rows, t_end] {
        return analysis::computeMetrics(analysis::signalsOf(log, rows, false, t_end));
      });
      last_metrics = Clock::now();
    }
    if (auto lm = metrics_job.take()) {
      model.metrics = metricRows(*lm, model.reference ? &*reference_metrics : nullptr);
      char note[160];
      if (model.reference) {
        std::snprintf(note, sizeof note, "live over 0 - %.2f s, the reference's span",
                      model.reference->t.empty() ? 0.0 : model.reference->t.back());
      } else {
        std::snprintf(note, sizeof note, "over the last %.0f s of the log", kLiveMetricsWindowS);
      }
      model.metrics_note = note;
    }
    if (!message.empty()) model.run.message = message;

    // Rumble: the measured contact force, renewed every 100 ms while it lasts, off at lift-off
    // and at a safety stop.
    {
      const double f = std::sqrt(frame.sig.mez_forc[0] * frame.sig.mez_forc[0] +
                                 frame.sig.mez_forc[1] * frame.sig.mez_forc[1] +
                                 frame.sig.mez_forc[2] * frame.sig.mez_forc[2]);
      const double level =
          rumble_on ? rumbleIntensity(f, run.sim->scenario().teleop.max_force, frame.from_force,
                                      frame.safety != control::SafetyReason::kNone)
                    : 0.0;
      model.input.rumble = level;
      if (in.connected &&
          (std::abs(level - rumble_sent) > 0.02 ||
           (level > 0 && Clock::now() - last_rumble > std::chrono::milliseconds(100)))) {
        dev.rumble(level, level > 0 ? 250 : 0);
        rumble_sent = level;
        last_rumble = Clock::now();
      }
    }

    // A scripted click: move (frame 0), press (1), release (3), done (4).
    if (!clicks.empty()) {
      ScriptedClick& c = clicks.front();
      if (const ui::WidgetRect* w = ui::findWidget(model, c.widget)) {
        const float x = 0.5f * (w->min.x + w->max.x), y = 0.5f * (w->min.y + w->max.y);
        win.setMouseOverride(ui::MouseOverride{x, y, c.frame == 1 || c.frame == 2});
        if (++c.frame > 4) {
          win.setMouseOverride(std::nullopt);
          clicks.erase(clicks.begin());
        }
      } else if (++c.frame > 240) {
        message = "scripted click: no widget '" + c.widget + "'";
        win.setMouseOverride(std::nullopt);
        clicks.erase(clicks.begin());
      } else if (c.frame % 4 == 0) {
        // Not on screen: scroll the left column on, as a user would, round to the top again.
        model.left_scroll = model.left_scroll_now >= model.left_scroll_max
                                ? 0.0f
                                : std::min(model.left_scroll_now + 150.0f, model.left_scroll_max);
      }
    }

    req.clear();
    win.frame(run.scene, snapshotOf(frame, *run.sim), model, req);

    // Requests from the panels.
    if (req.switch_strategy) switchTo(control::strategyIndex(*req.switch_strategy));
    if (!req.gains.empty()) {
      const auto& all = control::strategies();
      if (frame.strategy >= 0 && frame.strategy < static_cast<int>(all.size())) {
        const auto& info = all[static_cast<size_t>(frame.strategy)];
        control::ParamValues p = frame.gains;
        for (const auto& g : req.gains) {
          const int i = control::paramIndex(info, g.name);
          if (i >= 0) p.v[static_cast<size_t>(i)] = g.value;
        }
        run.session->requestGains(frame, p);
      }
    }
    if (req.set_bidirectional) act(act::Bidirectional{*req.set_bidirectional});
    if (req.set_thresholds)
      act(act::Thresholds{(*req.set_thresholds)[0], (*req.set_thresholds)[1]});
    if (req.zero_sensor) act(act::ZeroSensor{});
    if (req.clear_stop) act(act::ClearStop{});
    if (req.set_paused) post(Request{req::Pause{*req.set_paused}});
    if (req.single_step) post(Request{req::Step{}});
    if (req.play_script) post(Request{req::PlayScript{}});
    if (req.set_recording) post(Request{req::Recording{*req.set_recording}});
    if (req.set_rumble) {
      rumble_on = *req.set_rumble;
      if (!rumble_on) dev.rumble(0, 0);
    }
    if (req.save_session) {
      // The record is read while the control thread appends to it: pause first so the file is a
      // consistent cut (the session waits for the save, the arm holds its last command).
      message = saveSession(*run.session, *req.save_session);
    }
    if (req.export_log && !exporter.busy()) {
      exporter.start(exportJob(run.session->sim().log(), run.sim->joints(), *req.export_log));
      message = "exporting to " + *req.export_log + "...";
    }
    if (req.load_reference) {
      analysis::RunSignals s;
      std::string rerr;
      if (analysis::readLogCsv(*req.load_reference, s, rerr, /*all_signals=*/true)) {
        analysis::RunMetrics rm = analysis::computeMetrics(s);
        const std::string name = runName(s, *req.load_reference);
        setReference(referenceOf(std::move(s), name), std::move(rm));
        message = "reference: " + *req.load_reference;
      } else {
        message = rerr;
      }
    }
    if (req.previous_reference && previous) {
      setReference(*previous, *previous_metrics);
      message = "reference: " + previous->name;
    }
    if (req.clear_reference) {
      model.reference.reset();
      reference_metrics.reset();
      last_metrics = Clock::now() - std::chrono::seconds(1);
      message = "no reference";
    }
    if (req.open_sweep) {
      ConfigError ce;
      if (auto sd = sweep::openSweep(*req.open_sweep, ce)) {
        sweep_dir = std::move(sd);
        showSweep(*sweep_dir);
        message = "sweep: " + sweep_dir->dir + " (" +
                  std::to_string(sweep_dir->results.rows.size()) + " runs)";
      } else {
        message = ce.str();
      }
    }
    if (req.reset || req.load_scenario || req.replay_with || req.load_sweep_cell) {
      Scenario next = run.sim->scenario();
      std::string what = "previous run";
      std::string loaded_what;
      if (req.load_sweep_cell) {
        if (!sweep_dir) continue;
        const auto [col, row] = *req.load_sweep_cell;
        ScenarioError se;
        auto sc = sweep::scenarioOfCell(*sweep_dir, col, row, FORCELAB_ASSET_DIR, se);
        if (!sc) {
          message = se.str();
          continue;
        }
        next = *sc;
        const auto cell = static_cast<std::size_t>(row * sweep_dir->map.columns + col);
        loaded_what =
            "sweep point: " + model.sweep_cells[cell].substr(0, model.sweep_cells[cell].find('\n'));
      } else if (req.load_scenario) {
        ScenarioError se;
        auto sc = parseScenario(*req.load_scenario, FORCELAB_ASSET_DIR, se);
        if (!sc) {
          message = se.str();
          continue;
        }
        next = *sc;
      } else if (req.replay_with) {
        std::string source;
        auto sc = replayScenario(*run.session, *req.replay_with, source, message);
        if (!sc) continue;
        next = *sc;
        what = "before the replay";
        message = "replaying " + source + " with " + *req.replay_with;
      }
      exporter.wait();  // the export reads the old session's log
      keepPrevious(what);
      run.session->stop();
      Loaded fresh;
      // A replay and a sweep's point play their script: that is what they are.
      if (!load(next, o, input, fresh, err,
                req.replay_with.has_value() || req.load_sweep_cell.has_value())) {
        message = err;
        continue;
      }
      run = std::move(fresh);
      model.history.clear();
      model.marks.clear();
      timing.clear();
      if (req.replay_with && previous) {
        // The run replayed is the reference of its replay.
        setReference(*previous, *previous_metrics);
      } else if (!loaded_what.empty()) {
        message = "loaded " + loaded_what + " (playing its script)";
      } else {
        message = "loaded " + next.file;
      }
    }
  }
  // Closing the window: stop the control thread cleanly; nothing is written half-done. The stop
  // handler stays installed: a Ctrl-C during the write lets it finish.
  exporter.wait();
  metrics_job.wait();
  dev.rumble(0, 0);
  run.session->stop();
  run.session->collectRetired();
  int status = 0;
  if (!o.screenshot.empty()) {
    // The last frame as the window showed it.
    win.captureNextFrame();
    win.frame(run.scene, snapshotOf(frame, *run.sim), model, req);
    int w = 0, h = 0;
    win.drawableSize(w, h);
    const std::vector<std::uint8_t> png =
        ui::encodePng(win.captured(), win.capturedWidth(), win.capturedHeight());
    if (png.empty() ||
        !writeFileAtomic(o.screenshot,
                         std::string_view(reinterpret_cast<const char*>(png.data()), png.size()),
                         err)) {
      std::fprintf(stderr, "forcelab: screenshot: %s\n",
                   png.empty() ? "no frame captured" : err.c_str());
      status = 1;
    }
  }
  if (!o.record_session.empty()) {
    std::string warning;
    if (!writeSessionScenario(run.session->sim(), o.record_session, err, &warning)) {
      sayError(err);
      status = 1;
    } else if (!warning.empty()) {
      std::fprintf(stderr, "forcelab: %s: %s\n", o.record_session.c_str(), warning.c_str());
    }
  }
  if (!o.out.empty()) {
    SessionSummary ss;
    for (const auto& r : timingRows(timing, frame.strategy))
      ss.routines.push_back({r.routine, r.mean_us, r.p99_us, r.max_us});
    ss.window_s = timing.spanS();
    ss.ui_frame_ms = timing.frameMs();
    ss.ui_fps = timing.fps();
    win.windowSize(ss.window_w, ss.window_h);
    win.displayBounds(ss.display_w, ss.display_h);
    if (!writeRunOutputs(run.session->sim(), o.out, err, false, &ss)) {
      sayError(err);
      status = 1;
    }
  }
  return status;
}

#endif

}  // namespace forcelab::app
