// Status and Result<T>: values for expected failures (no path, infeasible layout, VLM timeout,
// unparsable answer, bad file). Each carries a message a user can act on. Caller errors (a
// precondition the caller could have checked) throw std::invalid_argument instead.
#pragma once

#include <cstdlib>
#include <iostream>
#include <optional>
#include <string>
#include <string_view>
#include <utility>
#include <variant>

namespace spatialcot {

enum class StatusCode {
  kOk = 0,
  kInvalidArgument,     // malformed input (text, JSON, file contents)
  kNotFound,            // a file, object or key that does not exist
  kOutOfRange,          // a value outside its allowed range
  kInfeasible,          // no solution exists (layout, path)
  kUnavailable,         // a service could not be reached or timed out
  kFailedPrecondition,  // the state does not allow the operation
  kIoError,             // reading or writing failed
  kInternal,            // a bug; should never reach a user
};

std::string_view StatusCodeName(StatusCode code);

/// The outcome of an operation that can fail in an expected way.
class [[nodiscard]] Status {
 public:
  Status() = default;
  Status(StatusCode code, std::string message) : code_(code), message_(std::move(message)) {}

  static Status Ok() { return Status(); }

  bool ok() const { return code_ == StatusCode::kOk; }
  StatusCode code() const { return code_; }
  const std::string& message() const { return message_; }
  /// "code: message", or "OK".
  std::string ToString() const;
  /// Returns a copy with "context: " put before the message.
  Status WithContext(std::string_view context) const;

  friend bool operator==(const Status& a, const Status& b) {
    return a.code_ == b.code_ && a.message_ == b.message_;
  }

 private:
  StatusCode code_ = StatusCode::kOk;
  std::string message_;
};

std::ostream& operator<<(std::ostream& os, const Status& status);

inline Status InvalidArgumentError(std::string m) {
  return {StatusCode::kInvalidArgument, std::move(m)};
}
inline Status NotFoundError(std::string m) { return {StatusCode::kNotFound, std::move(m)}; }
inline Status OutOfRangeError(std::string m) { return {StatusCode::kOutOfRange, std::move(m)}; }
inline Status InfeasibleError(std::string m) { return {StatusCode::kInfeasible, std::move(m)}; }
inline Status UnavailableError(std::string m) { return {StatusCode::kUnavailable, std::move(m)}; }
inline Status FailedPreconditionError(std::string m) {
  return {StatusCode::kFailedPrecondition, std::move(m)};
}
inline Status IoError(std::string m) { return {StatusCode::kIoError, std::move(m)}; }
inline Status InternalError(std::string m) { return {StatusCode::kInternal, std::move(m)}; }

/// A value or a non-OK Status. Accessing the value of an error Result aborts (a broken invariant:
/// the caller must check ok() first).
template <typename T>
class [[nodiscard]] Result {
 public:
  Result(T value) : data_(std::move(value)) {}        // NOLINT(google-explicit-constructor)
  Result(Status status) : data_(std::move(status)) {  // NOLINT(google-explicit-constructor)
    if (std::get<Status>(data_).ok()) {
      std::cerr << "spatialcot: Result constructed from an OK Status without a value\n";
      std::abort();
    }
  }

  bool ok() const { return std::holds_alternative<T>(data_); }
  /// OK when a value is held.
  Status status() const { return ok() ? Status::Ok() : std::get<Status>(data_); }

  const T& value() const& {
    Check();
    return std::get<T>(data_);
  }
  T& value() & {
    Check();
    return std::get<T>(data_);
  }
  T&& value() && {
    Check();
    return std::get<T>(std::move(data_));
  }
  const T& operator*() const& { return value(); }
  T& operator*() & { return value(); }
  const T* operator->() const { return &value(); }
  T* operator->() { return &value(); }
  T value_or(T fallback) const { return ok() ? std::get<T>(data_) : std::move(fallback); }

 private:
  void Check() const {
    if (!ok()) {
      std::cerr << "spatialcot: value() of an error Result: " << std::get<Status>(data_) << "\n";
      std::abort();
    }
  }
  std::variant<T, Status> data_;
};

}  // namespace spatialcot

/// Returns early from a function returning Status or Result when `expr` is not OK.
#define SPATIALCOT_RETURN_IF_ERROR(expr)                     \
  do {                                                       \
    ::spatialcot::Status _spatialcot_status = (expr);        \
    if (!_spatialcot_status.ok()) return _spatialcot_status; \
  } while (false)

#define SPATIALCOT_CONCAT_INNER_(a, b) a##b
#define SPATIALCOT_CONCAT_(a, b) SPATIALCOT_CONCAT_INNER_(a, b)
/// `SPATIALCOT_ASSIGN_OR_RETURN(auto x, MakeX());` assigns the value or returns the error.
#define SPATIALCOT_ASSIGN_OR_RETURN(lhs, expr) \
  SPATIALCOT_ASSIGN_OR_RETURN_IMPL_(SPATIALCOT_CONCAT_(_spatialcot_result_, __LINE__), lhs, expr)
#define SPATIALCOT_ASSIGN_OR_RETURN_IMPL_(tmp, lhs, expr) \
  auto tmp = (expr);                                      \
  if (!tmp.ok()) return tmp.status();                     \
  lhs = std::move(tmp).value()
