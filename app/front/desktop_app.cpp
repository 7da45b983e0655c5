#include "app/front/desktop_app.hpp"

#include <SDL.h>

#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <limits>
#include <thread>

#include "app/front/figures.hpp"
#include "app/front/headless.hpp"
#include "app/front/report.hpp"

#ifdef FORCELAB_HAVE_UI
#include "app/front/desktop_prefs.hpp"
#include "app/front/reference.hpp"
#include "app/front/ui_bridge.hpp"
#include "app/input/rumble.hpp"
#include "app/input/virtual_pad.hpp"
#include "app/output/atomic_file.hpp"
#include "app/output/log_csv.hpp"
#include "app/output/session_writer.hpp"
#include "app/runtime/simulation.hpp"
#include "ui/offscreen.hpp"
#endif

namespace forcelab::app {

#ifndef FORCELAB_HAVE_UI

int runDesktop(const Scenario&, const Options&) {
  sayError("built without the desktop app (FORCELAB_BUILD_UI=OFF); use --headless");
  return 1;
}

#else

int runDesktop(const Scenario& first, const Options& o) {
  DesktopApp app(o);
  return app.run(first);
}

namespace {

namespace desk = ui::desk;

/// The session record's capacity: 256 Ki reader samples that changed (2.4 h of a stick moved
/// without pause at 30 Hz; 15 MB) and a quarter as many actions.
constexpr std::size_t kRecordInputs = 1u << 18;
/// The live run's metrics, measured on a thread of their own once a second: over the reference's
/// span when there is a reference (the same stretch of both runs), else over the last 30 s.
constexpr double kLiveMetricsWindowS = 30.0;

double secondsSince(std::chrono::steady_clock::time_point t0) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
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

/// "save session": the record is written between two cycles (the session pauses for it, for a
/// few milliseconds, and resumes), so the file is a consistent cut.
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
      t.append("\n").append(desk::infoOf<desk::LoadSweepCell>().tip);
    }
  return out;
}

/// The folder a relative export or saved session goes to: --out's, else
/// $XDG_DATA_HOME/forcelab ($HOME/.local/share/forcelab), else the working folder (absolute).
std::string outputFolder(const Options& o) {
  namespace fs = std::filesystem;
  std::error_code ec;
  if (!o.out.empty()) return fs::absolute(o.out, ec).lexically_normal().string();
  const char* xdg = std::getenv("XDG_DATA_HOME");
  if (xdg != nullptr && *xdg == '/') return std::string(xdg) + "/forcelab";
  const char* home = std::getenv("HOME");
  if (home != nullptr && *home == '/') return std::string(home) + "/.local/share/forcelab";
  return fs::current_path(ec).string();
}

}  // namespace

DesktopApp::DesktopApp(const Options& o) : o_(o) {}

DesktopApp::~DesktopApp() {
  win_.on_display_lost = nullptr;
  exporter_.wait();
  metrics_job_.wait();
  live_expect_.wait();
}

int DesktopApp::run(const Scenario& first) {
  if (const int status = open(first); status != kRunning) return status;
  t_start_ = last_frame_ = last_rumble_ = Clock::now();
  last_stats_ = last_metrics_ = t_start_ - std::chrono::seconds(1);
  while (!stop_signals::requested()) {
    const auto now = Clock::now();
    timing_.frame(std::chrono::duration<double, std::milli>(now - last_frame_).count());
    last_frame_ = now;
    if (pad_) pad_->play(secondsSince(t_start_));  // its clock starts with the first frame
    if (!win_.pollEvents()) break;
    pollInput();
    sync();
    feedback();
    render();
    apply();
  }
  return close();
}

// ---- open ----

int DesktopApp::open(const Scenario& first) {
  std::string err;
  // --out first: a folder that cannot take the outputs is found now, not when the window closes.
  if (!o_.out.empty() && !checkOutputDir(o_.out, err)) {
    sayError(err);
    return 2;
  }
  // The gamepad keeps driving when another window has the focus (a teleoperator looks at other
  // tools too); SDL's default drops joystick events in the background.
  SDL_SetHint(SDL_HINT_JOYSTICK_ALLOW_BACKGROUND_EVENTS, "1");
  if (!o_.reference.empty()) {
    first_reference_.emplace();
    if (!analysis::readLogCsv(o_.reference, *first_reference_, err, /*all_signals=*/true)) {
      sayError("--reference: " + err);
      return 2;
    }
  }
  if (!o_.sweep_results.empty()) {
    ConfigError ce;
    sweep_dir_ = sweep::openSweep(o_.sweep_results, ce);
    if (!sweep_dir_) {
      sayError("--sweep-results: " + ce.str());
      return 2;
    }
  }
  ui::WindowOptions wo;
  wo.title = "forcelab - " + first.file;
  if (!win_.open(wo, err)) {
    sayError("cannot open the window: " + err + " (use --headless without a display)");
    return 1;
  }
  win_.on_display_lost = [this] { closeAfterDisplayLost(); };
  dev_ = std::make_unique<InputDevice>(o_.mapping);
  if (!dev_->init(err)) sayError("gamepad: " + err);
  if (!o_.controller_db.empty() && dev_->addMappingsFromFile(o_.controller_db, err) < 0)
    sayError(err);
  win_.on_event = [this](const SDL_Event& e) { dev_->handleEvent(e); };
  pad_ = o_.pad.get();  // parsed by the command line
  if (pad_ != nullptr && !pad_->attach(err)) {
    sayError(err);
    return 1;
  }
  if (!load(first, o_.play_script, run_, err)) {
    sayError(err);
    return 2;
  }
  if (stop_signals::requested()) {
    run_.live->stop();
    return interruptedAtStart();
  }
  initModel();
  return kRunning;
}

void DesktopApp::initModel() {
  model_.strategies = ui::strategyEntries();
  live_expect_.reset(run_.sim->scenario());
  for (const auto& r : describeAxes(dev_->mapping()))
    model_.input.axes.push_back({r.what, r.source, r.scale});
  for (const auto& r : describeActions(dev_->mapping()))
    model_.input.actions.push_back({r.what, r.source, r.scale});
  model_.output_dir = outputFolder(o_);
  prefs_path_ = desktopPrefsPath();
  std::string warning;
  prefs_loaded_ = loadLayoutPrefs(prefs_path_, warning);
  if (!warning.empty()) sayError(warning);
  model_.layout = prefs_loaded_;
  if (sweep_dir_) showSweep(*sweep_dir_);
  if (first_reference_) {
    analysis::RunMetrics rm = analysis::computeMetrics(*first_reference_);
    const std::string name = runName(*first_reference_, o_.reference);
    setReference(referenceOf(std::move(*first_reference_), name), std::move(rm));
    first_reference_.reset();
  }
}

bool DesktopApp::load(Scenario sc, bool play_script, Session& out, std::string& err) {
  if (o_.log_memory_mb > 0) sc.log.memory_mb = o_.log_memory_mb;
  Simulation::Options so;
  so.mode = RunMode::kSession;
  so.record_inputs = kRecordInputs;
  so.locks_memory = true;  // the real-time thread locks memory
  auto made = Simulation::create(sc, so);
  if (!made) {
    err = made.error();
    return false;
  }
  std::unique_ptr<Simulation> sim = std::move(*made);
  printNotices(*sim);
  sim->setLiveInput(&input_);
  if (play_script) sim->playScript();
  const Simulation* raw = sim.get();
  auto live = std::make_unique<LiveSession>(std::move(sim));
  if (!live->start(/*stop_at_end=*/false, err)) return false;
  out.live = std::move(live);
  out.sim = raw;
  out.scene = sceneOf(*raw);
  return true;
}

// ---- the loop's phases ----

void DesktopApp::pollInput() {
  // The device is read here and published to the control thread's 30 Hz reader.
  const InputSample in = dev_->read();
  input_.publish(in.axes, in.connected || in.keyboard);
  for (auto& m : dev_->takeMessages()) message_ = m;
  padCommands(in);
  syncStatus(in);
  if (pad_)
    for (GuiStep& s : pad_->takeGuiSteps()) driver_.add(std::move(s));
}

void DesktopApp::padCommands(const InputSample& in) {
  // Next, previous and a select button: one switch, along the mapping's list of strategies.
  const auto& names = dev_->mapping().strategies;
  const bool next = in.has(PadAction::kNextStrategy), prev = in.has(PadAction::kPreviousStrategy);
  if ((next || prev || in.select >= 0) && !names.empty()) {
    const int n = static_cast<int>(names.size());
    int pos = -1;
    for (int i = 0; i < n; ++i)
      if (control::strategyIndex(names[static_cast<size_t>(i)]) == frame_.strategy) pos = i;
    const int to = in.select >= 0 ? in.select : next ? (pos + 1) % n : (pos <= 0 ? n - 1 : pos - 1);
    pending_.push(act::Switch{nullptr, control::strategyIndex(names[static_cast<size_t>(to)]), {}});
  }
  if (in.has(PadAction::kToggleSwitching)) pending_.push(act::Bidirectional{!frame_.bidirectional});
  if (in.has(PadAction::kZeroSensor)) pending_.push(act::ZeroSensor{});
  if (in.has(PadAction::kStop)) pending_.push(act::SafetyStop{control::SafetyReason::kOperator});
}

void DesktopApp::sync() {
  run_.live->latest(frame_);
  syncTelemetry();
  run_.live->collectRetired();
  fillModel(model_, frame_, *run_.sim, run_.live->timing());
  if (Clock::now() - last_stats_ > std::chrono::milliseconds(250)) {
    // The live Figure 3, four times a second (sorting the window for p99 each frame would
    // cost the UI more than it shows).
    model_.timing = timingRows(timing_, frame_.strategy);
    model_.timing_window_s = timing_.spanS();
    model_.realtime_factor = timing_.realtimeFactor();
    last_stats_ = Clock::now();
  }
  model_.ui_frame_ms = timing_.frameMs();
  model_.ui_fps = timing_.fps();
  model_.run.exporting = exporter_.busy();
  if (auto r = exporter_.take()) message_ = *r;
  syncMetrics();
  live_expect_.update(run_.live->sim().log(), frame_.t, frame_.script_playing);
  model_.expect = live_expect_.panel();
  if (!message_.empty()) model_.run.message = message_;
  // What close() reports when the window can no longer be asked.
  win_.windowSize(window_w_, window_h_);
  win_.displayBounds(display_w_, display_h_);
}

void DesktopApp::syncTelemetry() {
  TelemetryPoint tp;
  const double wall = secondsSince(t_start_);
  while (run_.live->popTelemetry(tp)) {
    if (!model_.force_plot.paused) model_.history.push(sampleOf(tp));
    timing_.add(tp, wall);
  }
  Marker mk;
  while (run_.live->popMarker(mk)) {
    model_.marks.push_back(markOf(mk));
    if (model_.marks.size() > 512) model_.marks.erase(model_.marks.begin());
  }
}

void DesktopApp::syncStatus(const InputSample& in) {
  model_.input.connected = in.connected;
  model_.input.source =
      frame_.script_playing
          ? "the scenario's script"
          : (in.connected ? "the gamepad" : (in.keyboard ? "the keyboard" : "nothing"));
  model_.input.name = dev_->name();
  model_.input.raw = dev_->rawAxes();
  model_.input.rumble_available = dev_->hasRumble();
  model_.input.rumble_enabled = rumble_on_;
}

void DesktopApp::syncMetrics() {
  if (!metrics_job_.busy() && Clock::now() - last_metrics_ > std::chrono::seconds(1)) {
    const RunLog& log = run_.live->sim().log();
    const bool ref = model_.reference && !model_.reference->t.empty();
    const double t_end = ref ? model_.reference->t.back() : std::numeric_limits<double>::infinity();
    const auto rows =
        ref ? SIZE_MAX
            : static_cast<std::size_t>(kLiveMetricsWindowS * run_.sim->scenario().rates.control);
    metrics_job_.start([&log, rows, t_end] {
      return analysis::computeMetrics(analysis::signalsOf(log, rows, false, t_end));
    });
    last_metrics_ = Clock::now();
  }
  if (auto lm = metrics_job_.take()) {
    model_.metrics = metricRows(*lm, model_.reference ? &*reference_metrics_ : nullptr);
    char note[160];
    if (model_.reference) {
      std::snprintf(note, sizeof note, "live over 0 - %.2f s, the reference's span",
                    model_.reference->t.empty() ? 0.0 : model_.reference->t.back());
    } else {
      std::snprintf(note, sizeof note, "over the last %.0f s of the log", kLiveMetricsWindowS);
    }
    model_.metrics_note = note;
  }
}

void DesktopApp::feedback() {
  // Rumble: the measured contact force, renewed every 100 ms while it lasts, off at lift-off and
  // at a safety stop.
  const auto& f = frame_.sig.mez_forc;
  const double force = std::sqrt(f[0] * f[0] + f[1] * f[1] + f[2] * f[2]);
  const double level =
      rumble_on_ ? rumbleIntensity(force, run_.sim->scenario().teleop.max_force, frame_.from_force,
                                   frame_.safety != control::SafetyReason::kNone)
                 : 0.0;
  model_.input.rumble = level;
  if (model_.input.connected &&
      (std::abs(level - rumble_sent_) > 0.02 ||
       (level > 0 && Clock::now() - last_rumble_ > std::chrono::milliseconds(100)))) {
    dev_->rumble(level, level > 0 ? 250 : 0);
    rumble_sent_ = level;
    last_rumble_ = Clock::now();
  }
}

void DesktopApp::render() {
  if (std::string m = driver_.beforeFrame(model_, win_); !m.empty()) message_ = m;
  ui::UiRequests req;
  win_.frame(run_.scene, snapshotOf(frame_, *run_.sim), model_, req);
  for (ui::Command& c : req.commands) pending_.commands.push_back(std::move(c));
}

void DesktopApp::apply() {
  std::vector<ui::Command> commands = std::move(pending_.commands);
  pending_.clear();
  for (ui::Command& c : commands) std::visit([this](auto& x) { handle(x); }, c);
}

// ---- commands ----

void DesktopApp::handle(act::Action& a) {
  if (const auto* sw = std::get_if<act::Switch>(&a)) {
    switchTo(sw->type);  // the strategy is built here, outside the control thread
    return;
  }
  run_.live->post(Request{a});
}

void DesktopApp::handle(ui::desk::Request& r) {
  std::visit([this](const auto& x) { on(x); }, r);
}

void DesktopApp::switchTo(int type) {
  const auto& all = control::strategies();
  if (type < 0 || type >= static_cast<int>(all.size())) return;
  if (type == frame_.strategy) return;  // the running strategy: no switch, no reset, no event
  const auto& info = all[static_cast<size_t>(type)];
  const control::ParamValues p = run_.sim->paramsFor(info, {});
  run_.live->requestSwitch(info, p);
  message_ = "switched to " + std::string(info.type) + " (eq. " + std::string(info.equation) + ")";
}

void DesktopApp::on(const desk::Pause& r) { run_.live->post(Request{req::Pause{r.on}}); }
void DesktopApp::on(const desk::Step&) { run_.live->post(Request{req::Step{}}); }
void DesktopApp::on(const desk::PlayScript&) { run_.live->post(Request{req::PlayScript{}}); }
void DesktopApp::on(const desk::Record& r) { run_.live->post(Request{req::Recording{r.on}}); }
void DesktopApp::on(const desk::ResetView&) { win_.renderer().scene().camera().reset(); }

void DesktopApp::on(const desk::Rumble& r) {
  rumble_on_ = r.on;
  if (!rumble_on_) dev_->rumble(0, 0);
}

void DesktopApp::on(const desk::Reset&) {
  const Scenario sc = run_.sim->scenario();
  if (replaceSession(sc, false, "previous run")) message_ = "loaded " + sc.file;
}

void DesktopApp::on(const desk::LoadScenario& r) {
  ScenarioError se;
  auto sc = parseScenario(r.path, FORCELAB_ASSET_DIR, se);
  if (!sc) {
    message_ = se.str();
    return;
  }
  if (replaceSession(*sc, false, "previous run")) message_ = "loaded " + sc->file;
}

void DesktopApp::on(const desk::ReplayWith& r) {
  std::string source;
  auto sc = replayScenario(*run_.live, r.strategy, source, message_);
  if (!sc) return;
  // A replay plays its script: that is what it is; the run replayed is its reference.
  if (!replaceSession(*sc, true, "before the replay")) return;
  if (previous_) setReference(*previous_, *previous_metrics_);
  message_ = "replaying " + source + " with " + r.strategy;
}

void DesktopApp::on(const desk::LoadSweepCell& r) {
  if (!sweep_dir_) return;
  ScenarioError se;
  auto sc = sweep::scenarioOfCell(*sweep_dir_, r.col, r.row, FORCELAB_ASSET_DIR, se);
  if (!sc) {
    message_ = se.str();
    return;
  }
  const auto cell = static_cast<std::size_t>(r.row * sweep_dir_->map.columns + r.col);
  const std::string what = model_.sweep_cells[cell].substr(0, model_.sweep_cells[cell].find('\n'));
  if (replaceSession(*sc, true, "previous run"))  // a sweep's point plays its script
    message_ = "loaded sweep point: " + what + " (playing its script)";
}

bool DesktopApp::replaceSession(const Scenario& next, bool play_script, const std::string& what) {
  exporter_.wait();     // the export reads the old session's log
  live_expect_.wait();  // so does the expectations' judgement
  keepPrevious(what);
  run_.live->stop();
  Session fresh;
  std::string err;
  if (!load(next, play_script, fresh, err)) {
    // The old session stays (stopped): its log is still there for --out and an export.
    message_ = err;
    return false;
  }
  run_ = std::move(fresh);
  live_expect_.reset(run_.sim->scenario());
  model_.history.clear();
  model_.marks.clear();
  model_.gain_edit = ui::GainEdit{};
  timing_.clear();
  return true;
}

std::string DesktopApp::outputPath(const std::string& name) const {
  namespace fs = std::filesystem;
  const fs::path p(name);
  return (p.is_absolute() ? p : fs::path(model_.output_dir) / p).lexically_normal().string();
}

void DesktopApp::on(const desk::ExportLog& r) {
  if (exporter_.busy()) return;
  const std::string path = outputPath(r.path);
  std::error_code ec;
  std::filesystem::create_directories(std::filesystem::path(path).parent_path(), ec);
  exporter_.start(exportJob(run_.live->sim().log(), run_.sim->joints(), path));
  message_ = "exporting to " + path + "...";
}

void DesktopApp::on(const desk::SaveSession& r) {
  const std::string path = outputPath(r.path);
  std::error_code ec;
  std::filesystem::create_directories(std::filesystem::path(path).parent_path(), ec);
  message_ = saveSession(*run_.live, path);
}

void DesktopApp::on(const desk::LoadReference& r) {
  analysis::RunSignals s;
  std::string err;
  if (!analysis::readLogCsv(r.path, s, err, /*all_signals=*/true)) {
    message_ = err;
    return;
  }
  analysis::RunMetrics rm = analysis::computeMetrics(s);
  const std::string name = runName(s, r.path);
  setReference(referenceOf(std::move(s), name), std::move(rm));
  message_ = "reference: " + r.path;
}

void DesktopApp::on(const desk::PreviousReference&) {
  if (!previous_) return;
  setReference(*previous_, *previous_metrics_);
  message_ = "reference: " + previous_->name;
}

void DesktopApp::on(const desk::ClearReference&) {
  model_.reference.reset();
  reference_metrics_.reset();
  last_metrics_ = Clock::now() - std::chrono::seconds(1);
  message_ = "no reference";
}

void DesktopApp::on(const desk::OpenSweep& r) {
  ConfigError ce;
  auto sd = sweep::openSweep(r.path, ce);
  if (!sd) {
    message_ = ce.str();
    return;
  }
  sweep_dir_ = std::move(sd);
  showSweep(*sweep_dir_);
  message_ = "sweep: " + sweep_dir_->dir + " (" + std::to_string(sweep_dir_->results.rows.size()) +
             " runs)";
}

void DesktopApp::setReference(ui::ReferenceRun r, analysis::RunMetrics rm) {
  model_.reference = std::move(r);
  reference_metrics_ = std::move(rm);
  last_metrics_ = Clock::now() - std::chrono::seconds(1);  // the table now, not in a second
}

void DesktopApp::keepPrevious(const std::string& what) {
  // Before a session ends: its rows become the previous run (every signal, for the ghost lines).
  metrics_job_.wait();  // it reads the ending session's log
  metrics_job_.take();
  analysis::RunSignals s = analysis::signalsOf(run_.live->sim().log(), SIZE_MAX, true);
  if (s.size() == 0) return;
  previous_metrics_ = analysis::computeMetrics(s);
  const std::string name = runName(s, what);
  previous_ = referenceOf(std::move(s), name);
  model_.previous_name = name;
}

void DesktopApp::showSweep(const sweep::SweepDir& sd) {
  model_.sweep_map = mapFigureOf(sd.spec, sd.results, sd.map);
  model_.sweep_name = sd.dir;
  model_.sweep_cells = sweepCellTexts(sd);
  model_.sweep_window = true;
}

// ---- close ----

SessionSummary DesktopApp::sessionSummary() const {
  SessionSummary ss;
  for (const auto& r : timingRows(timing_, frame_.strategy))
    ss.routines.push_back({r.routine, r.mean_us, r.p99_us, r.max_us});
  ss.window_s = timing_.spanS();
  ss.ui_frame_ms = timing_.frameMs();
  ss.ui_fps = timing_.fps();
  ss.window_w = window_w_;
  ss.window_h = window_h_;
  ss.display_w = display_w_;
  ss.display_h = display_h_;
  if (const TimingStats* ts = run_.live ? run_.live->timing() : nullptr) {
    ss.loop.cycles = ts->cycles.load();
    ss.loop.overruns = ts->overruns.load();
    ss.loop.missed = ts->missed.load();
    ss.loop.jitter_p50_us = ts->jitter_us.percentile(0.50);
    ss.loop.jitter_p99_us = ts->jitter_us.percentile(0.99);
    ss.loop.jitter_p999_us = ts->jitter_us.percentile(0.999);
    ss.loop.jitter_max_us = ts->jitter_us.max();
  }
  return ss;
}

bool DesktopApp::writeScreenshot() {
  if (win_.lost()) {
    sayError("screenshot: the window was gone, no frame to capture");
    return false;
  }
  // The last frame as the window showed it.
  ui::UiRequests req;
  win_.captureNextFrame();
  win_.frame(run_.scene, snapshotOf(frame_, *run_.sim), model_, req);
  const std::vector<std::uint8_t> png =
      ui::encodePng(win_.captured(), win_.capturedWidth(), win_.capturedHeight());
  std::string err;
  if (png.empty() ||
      !writeFileAtomic(o_.screenshot,
                       std::string_view(reinterpret_cast<const char*>(png.data()), png.size()),
                       err)) {
    sayError("screenshot: " + (png.empty() ? std::string("no frame captured") : err));
    return false;
  }
  return true;
}

int DesktopApp::close() { return finish(/*window=*/true); }

void DesktopApp::closeAfterDisplayLost() {
  sayError("the display's connection was lost: closing the session");
  const int status = finish(/*window=*/false);
  std::fflush(nullptr);
  std::_Exit(status);
}

int DesktopApp::finish(bool window) {
  if (!run_.live) return 1;  // the display went before the first session started
  // Stop the control thread cleanly; nothing is written half-done. The stop handler stays
  // installed: a Ctrl-C during the writes lets them finish. Without the window (its display
  // gone) nothing of it or of SDL's video is used: no screenshot, its size as last seen.
  exporter_.wait();
  metrics_job_.wait();
  live_expect_.wait();
  if (window) dev_->rumble(0, 0);
  run_.live->stop();
  run_.live->collectRetired();
  int status = 0;
  std::string err;
  if (!o_.screenshot.empty()) {
    if (!window) sayError("screenshot: the display was gone, no frame to capture");
    if (!window || !writeScreenshot()) status = 1;
  }
  if (!o_.record_session.empty()) {
    std::string warning;
    if (!writeSessionScenario(run_.live->sim(), o_.record_session, err, &warning)) {
      sayError(err);
      status = 1;
    } else if (!warning.empty()) {
      sayError(o_.record_session + ": " + warning);
    }
  }
  if (!o_.out.empty()) {
    const SessionSummary ss = sessionSummary();
    // The expectations as the panel showed them last (pending ones: the run had not ended).
    const ExpectReport report{
        run_.sim->scenario().expect.empty() ? nullptr : &live_expect_.results(), 0.0};
    if (!writeRunOutputs(run_.live->sim(), o_.out, err, false, &ss, report)) {
      sayError(err);
      status = 1;
    }
  }
  if (!prefs_path_.empty() && !(model_.layout == prefs_loaded_) &&
      !saveLayoutPrefs(prefs_path_, model_.layout, err))
    sayError(err);
  return status;
}

#endif

}  // namespace forcelab::app
