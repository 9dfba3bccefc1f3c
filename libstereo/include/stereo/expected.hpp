// Expected<T>: a result that is either a value or the reason it could not be produced.
//
// An expected failure (a missing file, no board found, degenerate geometry) is returned as an
// Error carrying a one-line message that names the file or value and what is wrong, so the
// caller can branch, ask the user or retry. A broken invariant (a bug) is not an Error: it
// stops loudly through HMI_CHECK with file and line. Modelled on C++23 std::expected, which
// g++ 12 lacks; only the parts the project uses are provided.
#pragma once

#include <cstdio>
#include <cstdlib>
#include <string>
#include <utility>
#include <variant>

namespace stereo {

// The reason an operation failed: one line for a person, naming the file or value.
struct Error {
  std::string message;
};

// Builds an Error; `return Unexpected("scene.yaml: key 'cameras' is missing");`
inline Error Unexpected(std::string message) { return Error{std::move(message)}; }

template <typename T>
class [[nodiscard]] Expected {
 public:
  Expected(T value) : state_(std::move(value)) {}      // NOLINT: implicit by design
  Expected(Error error) : state_(std::move(error)) {}  // NOLINT: implicit by design

  bool has_value() const { return state_.index() == 0; }
  explicit operator bool() const { return has_value(); }

  T& value() & { return std::get<0>(Checked()); }
  const T& value() const& { return std::get<0>(Checked()); }
  T&& value() && { return std::get<0>(std::move(Checked())); }
  T& operator*() & { return value(); }
  const T& operator*() const& { return value(); }
  T* operator->() { return &value(); }
  const T* operator->() const { return &value(); }

  const Error& error() const { return std::get<1>(state_); }

 private:
  std::variant<T, Error>& Checked() {
    if (!has_value()) Abort();
    return state_;
  }
  const std::variant<T, Error>& Checked() const {
    if (!has_value()) Abort();
    return state_;
  }
  [[noreturn]] void Abort() const {
    std::fprintf(stderr, "Expected::value() called on an error: %s\n",
                 std::get<1>(state_).message.c_str());
    std::abort();
  }

  std::variant<T, Error> state_;
};

// Expected<void>: success or an Error.
template <>
class [[nodiscard]] Expected<void> {
 public:
  Expected() = default;
  Expected(Error error) : error_(std::move(error)), ok_(false) {}  // NOLINT: implicit by design

  bool has_value() const { return ok_; }
  explicit operator bool() const { return ok_; }
  const Error& error() const { return error_; }

 private:
  Error error_;
  bool ok_ = true;
};

}  // namespace stereo

// A broken invariant: a bug in the caller or in the library, never bad user input.
#define HMI_CHECK(condition)                                                             \
  do {                                                                                   \
    if (!(condition)) {                                                                  \
      std::fprintf(stderr, "%s:%d: check failed: %s\n", __FILE__, __LINE__, #condition); \
      std::abort();                                                                      \
    }                                                                                    \
  } while (false)
