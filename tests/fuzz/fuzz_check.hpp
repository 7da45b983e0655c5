// What every fuzz target of forcelab's parsers asserts about a refusal: one line, naming the file
// it was given (the input's own "FILE: ..." or "FILE:LINE: ..."). A crash, a hang, a leak or a
// sanitizer report fails the target by itself.
#pragma once

#include <string>

namespace forcelab::fuzz {

inline void checkMessage(const std::string& msg, const std::string& file) {
  if (msg.empty() || msg.find('\n') != std::string::npos || msg.rfind(file, 0) != 0)
    __builtin_trap();
}

}  // namespace forcelab::fuzz
