#include "app/output/log_csv.hpp"

#include <charconv>
#include <cstdio>

#include "control/stack/commands.hpp"
#include "control/stack/safety_filter.hpp"

namespace forcelab::app {

namespace {

template <typename T>
void num(std::string& out, T v) {
  char buf[32];
  if (v == 0) v = 0;  // no "-0"
  auto res = std::to_chars(buf, buf + sizeof buf, v);
  out.append(buf, res.ptr);
}
template <typename V>
void vec(std::string& out, const V& v, int n) {
  for (int i = 0; i < n; ++i) {
    out.push_back(',');
    num(out, v[i]);
  }
}
void names(std::string& out, const char* base, int n) {
  for (int i = 0; i < n; ++i) {
    out += ',';
    out += base;
    out += '[';
    out += std::to_string(i);
    out += ']';
  }
}

void row(std::string& out, const LogRow& r, int joints,
         const std::vector<std::string>& controller_names) {
  num(out, r.t);
  for (const auto& f : control::kPaperSignalFields<control::Float6>) vec(out, r.sig.*(f.member), 6);
  for (int i = 0; i < 6; ++i) {
    out += ',';
    out += r.sig.shybrid.force(i) ? '1' : '0';
  }
  vec(out, r.true_forc, 6);
  out += r.contact ? ",1," : ",0,";
  out += r.controller < controller_names.size() ? controller_names[r.controller] : "?";
  vec(out, r.tau, joints);
  vec(out, r.ref_p, 6);
  out += ',';
  if (r.safety != 0) out += control::safetyReasonName(static_cast<control::SafetyReason>(r.safety));
  out += ',';
  appendEventName(out, r);
  out += '\n';
}

}  // namespace

void appendEventName(std::string& out, const LogRow& r) {
  // The `event` column: "switch:impact", "gains:Kfi", "zero_sensor"... (control's event table).
  control::act::appendLogText(out, static_cast<control::act::Event>(r.event), r.event_arg,
                              r.controller);
}

std::string logHeader(int joints) {
  std::string h = "t";
  for (const auto& f : control::kPaperSignalFields<control::Float6>) names(h, f.name, 6);
  names(h, "SHybrid", 6);
  names(h, "TrueForc", 6);
  h += ",contact,controller";
  names(h, "Tau", joints);
  names(h, "RefP", 6);
  h += ",safety,event\n";
  return h;
}

CsvResult writeLogRows(AtomicFile& f, const RunLog& log, int joints, bool live) {
  f.write(logHeader(joints));
  // Start a little after the oldest row when the ring is full and running, so the control thread
  // does not lap the rows still to be read: 1/64 of the ring is well over the rows it writes while
  // this loop formats the rest.
  const std::uint64_t w = log.written();
  std::uint64_t first = log.first();
  if (live && w > log.capacity()) first += log.capacity() / 64;
  CsvResult res;
  std::string chunk;
  chunk.reserve(1 << 16);
  LogRow r;
  for (std::uint64_t i = first; i < w; ++i) {
    if (!log.read(i, r)) {
      ++res.lost;
      continue;
    }
    row(chunk, r, joints, log.controller_names);
    ++res.rows;
    if (chunk.size() > (1 << 16) - 2048) {
      f.write(chunk);
      chunk.clear();
    }
  }
  f.write(chunk);
  return res;
}

bool writeLogCsv(const RunLog& log, int joints, const std::string& path, std::string& err,
                 bool live, CsvResult* result) {
  AtomicFile f;
  if (!f.open(path, err)) return false;
  const CsvResult res = writeLogRows(f, log, joints, live);
  if (result != nullptr) *result = res;
  return f.commit(err);
}

}  // namespace forcelab::app
