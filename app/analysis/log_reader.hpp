// A streaming reader of forcelab's own log.csv (app/output/log_csv.hpp writes it): the header
// names the columns, each row is read and only the columns the metrics and plots need are kept
// (t, RefForc[i], MezForc[i], TrueForc[i], SHybrid[i], contact, and controller and safety when
// present), so a long log costs 84 bytes a row in memory, not its text.
#pragma once

#include <iosfwd>
#include <string>

#include "app/analysis/metrics.hpp"

namespace forcelab::app::analysis {

/// Reads `path` into `out`. False with `err`, one line: "FILE:LINE: column 'X': found ...;
/// allowed ..." (a missing file or column, a short row, a value that is not a number).
/// `all_signals`: also Filter_Forc, Fdot, MezXVel and MezP (the desktop app's reference run).
bool readLogCsv(const std::string& path, RunSignals& out, std::string& err,
                bool all_signals = false);
/// The same from a stream (`path` names it in messages).
bool readLogCsv(std::istream& in, const std::string& path, RunSignals& out, std::string& err,
                bool all_signals = false);

}  // namespace forcelab::app::analysis
