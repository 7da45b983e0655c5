// log.csv: the run's log ring written as CSV (the contract's columns), streamed row by row into an
// AtomicFile, so memory stays flat however long the log is. Numbers in shortest round-trip form
// (double for t, float for the signals, as the ring holds them): the same run gives the same
// bytes. May run while the control thread appends (Export CSV): the rows held when the export
// starts are written; any the writer overwrites before they are read are counted, not written.
#pragma once

#include <cstdint>
#include <string>

#include "app/output/atomic_file.hpp"
#include "app/runtime/run_log.hpp"

namespace forcelab::app {

/// The header row for an arm of `joints` joints (Tau has one column per joint).
std::string logHeader(int joints);

/// Appends the row's `event` cell ("switch:impact", "gains:Kfi", "zero_sensor"...; nothing when
/// no event).
void appendEventName(std::string& out, const LogRow& r);

struct CsvResult {
  std::uint64_t rows = 0;  // rows written
  std::uint64_t lost = 0;  // rows overwritten by the control thread before they could be read
};

/// Writes the header and the rows the ring holds into `out` (not committed). `live`: the control
/// thread is still appending (the oldest 1/64 of a full ring is then skipped, so the writer cannot
/// lap the rows still to be read).
CsvResult writeLogRows(AtomicFile& out, const RunLog& log, int joints, bool live = false);

/// The same into `path`, committed. False with `err` (one line naming the file).
bool writeLogCsv(const RunLog& log, int joints, const std::string& path, std::string& err,
                 bool live = false, CsvResult* result = nullptr);

}  // namespace forcelab::app
