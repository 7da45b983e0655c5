// forcelab's one error convention: a step that can fail returns Result<T>, the value or the
// one-line message that says what is wrong and where (the text the user reads, as is). No
// nullptr with an out-parameter, no string that is empty on success, no throw across a room's
// boundary. Header-only, standard library only (C++20 has no std::expected).
#pragma once

#include <string>
#include <utility>
#include <variant>

namespace forcelab {

/// Why a step failed: one line naming what and where.
struct Error {
  std::string message;
};

template <class T>
class [[nodiscard]] Result {
 public:
  Result(T value) : v_(std::in_place_index<0>, std::move(value)) {}  // NOLINT: implicit
  Result(Error e) : v_(std::in_place_index<1>, std::move(e)) {}      // NOLINT: implicit
  [[nodiscard]] bool ok() const noexcept { return v_.index() == 0; }
  explicit operator bool() const noexcept { return ok(); }
  T& operator*() & { return std::get<0>(v_); }
  const T& operator*() const& { return std::get<0>(v_); }
  T&& operator*() && { return std::get<0>(std::move(v_)); }
  T* operator->() { return &std::get<0>(v_); }
  const T* operator->() const { return &std::get<0>(v_); }
  /// The message (only when !ok()).
  [[nodiscard]] const std::string& error() const { return std::get<1>(v_).message; }
  [[nodiscard]] const Error& failure() const { return std::get<1>(v_); }

 private:
  std::variant<T, Error> v_;
};

template <>
class [[nodiscard]] Result<void> {
 public:
  Result() = default;
  Result(Error e) : failed_(true), e_(std::move(e)) {}  // NOLINT: implicit
  [[nodiscard]] bool ok() const noexcept { return !failed_; }
  explicit operator bool() const noexcept { return ok(); }
  [[nodiscard]] const std::string& error() const { return e_.message; }
  [[nodiscard]] const Error& failure() const { return e_; }

 private:
  bool failed_ = false;
  Error e_;
};

}  // namespace forcelab
