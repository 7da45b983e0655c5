// What the program says: every line on stderr or stdout goes through here, escaped to one line
// (oneLine: a control character quoted from the input cannot start a second line or an escape
// sequence). SIGPIPE is ignored (cli.cpp), so writing to a closed pipe fails with EPIPE instead of
// killing the program; these functions report that failure and never throw.
#pragma once

#include <string>

namespace forcelab::app {

/// "forcelab: MSG" on stderr. A failed write is ignored: a run's outcome does not depend on
/// whether anyone reads its stderr.
void sayError(const std::string& msg) noexcept;
/// "WHO: MSG" on stderr, escaped to one line as sayError ("forcelab sweep: ...").
void sayAs(const std::string& who, const std::string& msg) noexcept;
/// `text` on stdout as it is (the caller's lines), flushed. False when it could not be written.
bool sayOut(const std::string& text) noexcept;
/// One number through a printf format with one double conversion ("%.3f").
std::string fmt(const char* format, double v);

}  // namespace forcelab::app
