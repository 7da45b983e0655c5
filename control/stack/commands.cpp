#include "control/stack/commands.hpp"

#include "control/strategies/strategy.hpp"

namespace forcelab::control::act {

namespace {

void appendArg(std::string& out, const EventInfo& row, EventArg kind, std::uint8_t arg,
               int strategy) {
  const auto& all = control::strategies();
  switch (kind) {
    case EventArg::kNone:
      return;
    case EventArg::kStrategy:
      if (arg < all.size()) out += all[arg].type;
      return;
    case EventArg::kGain:
      if (strategy >= 0 && static_cast<std::size_t>(strategy) < all.size() &&
          arg < all[static_cast<std::size_t>(strategy)].params.size())
        out += all[static_cast<std::size_t>(strategy)].params[arg].name;
      return;
    case EventArg::kOnOff:
      out += arg ? row.on : row.off;
      return;
    case EventArg::kReason:
      out += control::safetyReasonName(static_cast<control::SafetyReason>(arg));
      return;
  }
}

}  // namespace

void appendLogText(std::string& out, Event e, std::uint8_t arg, int strategy) {
  const EventInfo& row = eventInfo(e);
  if (row.log.empty()) return;
  out += row.log;
  if (row.log_arg == EventArg::kNone) return;
  out += ':';
  appendArg(out, row, row.log_arg, arg, strategy);
}

std::string markerText(Event e, std::uint8_t arg, int strategy) {
  const EventInfo& row = eventInfo(e);
  std::string s(row.marker);
  if (row.marker.empty() || row.marker_arg == EventArg::kNone) return s;
  s += row.sep;
  appendArg(s, row, row.marker_arg, arg, strategy);
  return s;
}

}  // namespace forcelab::control::act
