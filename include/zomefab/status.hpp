// Errors as values: every pipeline entry point returns Result<T>, never throws across the API.
#pragma once
#include <optional>
#include <string>
#include <utility>
#include <variant>

namespace zomefab {

enum class ErrorCode {
  kIo,            // file missing, unreadable or unwritable
  kFormat,        // not a mesh file we can parse, or garbage inside one
  kInvalidMesh,   // NaN coordinates, no triangles, no volume, open, non-manifold
  kTooSmall,      // the model cannot hold one Zome cell at the requested size
  kInvalidArgument,
  kInvalidFrame,  // a frame or output folder fails validation
  kInternal,      // a step failed on input that was accepted (ours or a library's fault): exit 3
};

struct Error {
  ErrorCode code;
  std::string message;  // one line, says what is wrong and, where possible, what to do
};

template <class T>
class [[nodiscard]] Result {
 public:
  Result(T value) : v_(std::move(value)) {}          // NOLINT: implicit on purpose
  Result(Error error) : v_(std::move(error)) {}      // NOLINT
  bool ok() const { return v_.index() == 0; }
  explicit operator bool() const { return ok(); }
  T& value() & { return std::get<0>(v_); }
  const T& value() const& { return std::get<0>(v_); }
  T&& value() && { return std::get<0>(std::move(v_)); }
  T* operator->() { return &value(); }
  const T* operator->() const { return &value(); }
  T& operator*() & { return value(); }
  const T& operator*() const& { return value(); }
  const Error& error() const { return std::get<1>(v_); }

 private:
  std::variant<T, Error> v_;
};

// Result<void>: success or an error.
class [[nodiscard]] Status {
 public:
  Status() = default;
  Status(Error error) : error_(std::move(error)) {}  // NOLINT
  bool ok() const { return !error_.has_value(); }
  explicit operator bool() const { return ok(); }
  const Error& error() const { return *error_; }

 private:
  std::optional<Error> error_;
};

inline Error make_error(ErrorCode code, std::string message) { return Error{code, std::move(message)}; }

}  // namespace zomefab
