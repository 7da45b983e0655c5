#include "app/front/report.hpp"

#include <cstdio>

#include "app/config/validate.hpp"

namespace forcelab::app {

void sayError(const std::string& msg) noexcept { sayAs("forcelab", msg); }

void sayAs(const std::string& who, const std::string& msg) noexcept {
  try {
    const std::string line = who + ": " + oneLine(msg) + "\n";
    std::fwrite(line.data(), 1, line.size(), stderr);
    std::fflush(stderr);
  } catch (...) {
  }
}

bool sayOut(const std::string& text) noexcept {
  const bool ok = std::fwrite(text.data(), 1, text.size(), stdout) == text.size();
  return std::fflush(stdout) == 0 && ok;
}

std::string fmt(const char* format, double v) {
  char buf[64];
  std::snprintf(buf, sizeof buf, format, v);
  return buf;
}

}  // namespace forcelab::app
