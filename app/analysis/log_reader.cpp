#include "app/analysis/log_reader.hpp"

#include <algorithm>
#include <charconv>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <string_view>
#include <vector>

#include "app/config/validate.hpp"
#include "app/runtime/rt.hpp"

namespace forcelab::app::analysis {

namespace {

std::string colName(const char* base, int i) {
  std::string s = base;
  s += '[';
  s += std::to_string(i);
  s += ']';
  return s;
}

/// Splits a line on commas into views (no allocation beyond `out`'s capacity).
void split(std::string_view line, std::vector<std::string_view>& out) {
  out.clear();
  std::size_t a = 0;
  while (true) {
    const std::size_t b = line.find(',', a);
    if (b == std::string_view::npos) {
      out.push_back(line.substr(a));
      return;
    }
    out.push_back(line.substr(a, b - a));
    a = b + 1;
  }
}

template <typename T>
bool num(std::string_view s, T& v) {
  if (s.empty()) return false;
  const auto r = std::from_chars(s.data(), s.data() + s.size(), v);
  return r.ec == std::errc() && r.ptr == s.data() + s.size();
}

}  // namespace

bool readLogCsv(const std::string& path, RunSignals& out, std::string& err, bool all_signals) {
  std::ifstream in(path, std::ios::binary);
  if (in) return readLogCsv(in, path, out, err, all_signals);
  out = RunSignals{};
  ConfigError ce;
  ce.file = path;
  ce.message = "found no readable file; allowed a forcelab log.csv";
  err = ce.str();
  return false;
}

bool readLogCsv(std::istream& in, const std::string& path, RunSignals& out, std::string& err,
                bool all_signals) {
  out = RunSignals{};
  out.all_signals = all_signals;
  ConfigError ce;
  auto fail = [&](long line, const std::string& col, const std::string& msg) {
    ce.file = path;
    ce.line = static_cast<int>(line);
    ce.key = col;
    ce.message = msg;
    err = ce.str();
    return false;
  };
  std::string line;
  if (!std::getline(in, line))
    return fail(1, "", "found an empty file; allowed a forcelab log.csv with a header row");
  if (!line.empty() && line.back() == '\r') line.pop_back();
  // A spreadsheet's "CSV UTF-8" starts with a byte-order mark: not part of the first name.
  if (line.rfind("\xEF\xBB\xBF", 0) == 0) line.erase(0, 3);
  std::vector<std::string_view> cells;
  split(line, cells);
  auto find = [&](const std::string& name) -> int {
    for (std::size_t i = 0; i < cells.size(); ++i)
      if (cells[i] == name) return static_cast<int>(i);
    return -1;
  };
  // Column indices of what we keep.
  struct Need {
    std::string name;
    int col = -1;
  };
  Need t{"t"}, contact{"contact"};
  std::array<Need, 6> ref, mez, tru, hyb, filt, fdot, xvel, pos;
  for (int i = 0; i < 6; ++i) {
    filt[static_cast<std::size_t>(i)].name = colName("Filter_Forc", i);
    fdot[static_cast<std::size_t>(i)].name = colName("Fdot", i);
    xvel[static_cast<std::size_t>(i)].name = colName("MezXVel", i);
    pos[static_cast<std::size_t>(i)].name = colName("MezP", i);
    ref[static_cast<std::size_t>(i)].name = colName("RefForc", i);
    mez[static_cast<std::size_t>(i)].name = colName("MezForc", i);
    tru[static_cast<std::size_t>(i)].name = colName("TrueForc", i);
    hyb[static_cast<std::size_t>(i)].name = colName("SHybrid", i);
  }
  std::vector<Need*> needed = {&t};
  for (auto* group : {&ref, &mez, &hyb, &tru})
    for (auto& n : *group) needed.push_back(&n);
  needed.push_back(&contact);
  if (all_signals)
    for (auto* group : {&filt, &fdot, &xvel, &pos})
      for (auto& n : *group) needed.push_back(&n);
  for (Need* n : needed) {
    n->col = find(n->name);
    if (n->col < 0)
      return fail(1, n->name,
                  "found no such column; allowed a forcelab log.csv (t, RefForc[i], MezForc[i], "
                  "TrueForc[i], SHybrid[i], contact)");
  }
  const int controller_col = find("controller"), safety_col = find("safety");
  const std::size_t columns = cells.size();

  LogRow r;
  long lineno = 1;
  // Names of controllers seen (a log has one per strategy it used; the registry has 13): a bound,
  // so that a hostile log of a million names costs no million-long search per row.
  constexpr std::size_t kMaxControllers = 64;
  while (std::getline(in, line)) {
    ++lineno;
    // A 200 MB log takes a second or two: SIGINT or SIGTERM ends the read within 4096 rows.
    if ((lineno & 4095) == 0 && stop_signals::requested())
      return fail(lineno, "",
                  "interrupted by " + std::string(stop_signals::name(stop_signals::signal())));
    if (!line.empty() && line.back() == '\r') line.pop_back();
    if (line.empty()) continue;
    split(line, cells);
    if (cells.size() != columns)
      return fail(lineno, "",
                  "found " + std::to_string(cells.size()) + " columns; allowed " +
                      std::to_string(columns) + " (as the header)");
    auto bad = [&](const Need& n) {
      return fail(lineno, n.name,
                  "found '" + cfg::shorten(std::string(cells[static_cast<std::size_t>(n.col)])) +
                      "'; allowed a number");
    };
    r = LogRow{};
    if (!num(cells[static_cast<std::size_t>(t.col)], r.t)) return bad(t);
    if (!std::isfinite(r.t))
      return fail(lineno, t.name,
                  "found '" + cfg::shorten(std::string(cells[static_cast<std::size_t>(t.col)])) +
                      "'; allowed a finite time (s)");
    for (std::size_t i = 0; i < 6; ++i) {
      if (!num(cells[static_cast<std::size_t>(ref[i].col)], r.sig.ref_forc[i])) return bad(ref[i]);
      if (!num(cells[static_cast<std::size_t>(mez[i].col)], r.sig.mez_forc[i])) return bad(mez[i]);
      if (!num(cells[static_cast<std::size_t>(tru[i].col)], r.true_forc[i])) return bad(tru[i]);
      int h = 0;
      if (!num(cells[static_cast<std::size_t>(hyb[i].col)], h) || (h != 0 && h != 1))
        return bad(hyb[i]);
      r.sig.shybrid.set(static_cast<int>(i),
                        h ? control::AxisMode::kForce : control::AxisMode::kPosition);
      if (all_signals) {
        if (!num(cells[static_cast<std::size_t>(filt[i].col)], r.sig.filter_forc[i]))
          return bad(filt[i]);
        if (!num(cells[static_cast<std::size_t>(fdot[i].col)], r.sig.fdot[i])) return bad(fdot[i]);
        if (!num(cells[static_cast<std::size_t>(xvel[i].col)], r.sig.mez_xvel[i]))
          return bad(xvel[i]);
        if (!num(cells[static_cast<std::size_t>(pos[i].col)], r.sig.mez_p[i])) return bad(pos[i]);
      }
    }
    int c = 0;
    if (!num(cells[static_cast<std::size_t>(contact.col)], c) || (c != 0 && c != 1))
      return bad(contact);
    r.contact = c != 0;
    const std::string_view controller =
        controller_col >= 0 ? cells[static_cast<std::size_t>(controller_col)] : std::string_view();
    const std::string_view safety =
        safety_col >= 0 ? cells[static_cast<std::size_t>(safety_col)] : std::string_view();
    if (!controller.empty() && out.controllers.size() >= kMaxControllers &&
        std::find(out.controllers.begin(), out.controllers.end(), controller) ==
            out.controllers.end())
      return fail(lineno, "controller",
                  "found more than " + std::to_string(kMaxControllers) +
                      " different controller names; allowed a forcelab log.csv (a name per "
                      "strategy the run used)");
    out.push(r, controller, safety);
  }
  if (out.size() == 0)
    return fail(lineno, "", "found no rows; allowed a log.csv with at least one row");
  return true;
}

}  // namespace forcelab::app::analysis
