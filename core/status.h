// Status / StatusOr for bad data and bad configuration (error tier (b) of
// docs/architecture.md, "Error handling"). Programmer errors use glog CHECK instead.
#ifndef BRIDGENAV_CORE_STATUS_H_
#define BRIDGENAV_CORE_STATUS_H_

#include <optional>
#include <string>
#include <utility>

#include <glog/logging.h>

namespace bridgenav {

class Status {
 public:
  Status() = default;  // OK
  static Status Ok() { return Status(); }
  static Status Error(std::string message) {
    Status s;
    s.ok_ = false;
    s.message_ = std::move(message);
    return s;
  }
  bool ok() const { return ok_; }
  const std::string& message() const { return message_; }
  // Prepends context ("while reading X: ") to an error; OK stays OK.
  Status WithContext(const std::string& context) const {
    return ok_ ? *this : Error(context + ": " + message_);
  }

 private:
  bool ok_ = true;
  std::string message_;
};

// "file:line: field 'name': what" -- the one format of data errors.
// line <= 0 omits the line; an empty field omits the field.
std::string FormatDataError(const std::string& file, int line,
                            const std::string& field, const std::string& what);

inline Status DataError(const std::string& file, int line,
                        const std::string& field, const std::string& what) {
  return Status::Error(FormatDataError(file, line, field, what));
}

template <typename T>
class StatusOr {
 public:
  StatusOr(Status status) : status_(std::move(status)) {  // NOLINT
    CHECK(!status_.ok()) << "StatusOr built from an OK status without value";
  }
  StatusOr(T value) : value_(std::move(value)) {}  // NOLINT

  bool ok() const { return status_.ok(); }
  const Status& status() const { return status_; }
  // The value, or the error with "context: " prepended.
  StatusOr<T> WithContext(const std::string& context) && {
    if (ok()) return std::move(*this);
    return status_.WithContext(context);
  }
  const T& value() const& {
    CHECK(ok()) << status_.message();
    return *value_;
  }
  T& value() & {
    CHECK(ok()) << status_.message();
    return *value_;
  }
  T&& value() && {
    CHECK(ok()) << status_.message();
    return std::move(*value_);
  }
  const T& operator*() const& { return value(); }
  T& operator*() & { return value(); }
  const T* operator->() const { return &value(); }
  T* operator->() { return &value(); }

 private:
  Status status_;
  std::optional<T> value_;
};

}  // namespace bridgenav

// Returns early from a function returning Status (or StatusOr) on error.
#define BRIDGENAV_RETURN_IF_ERROR(expr)      \
  do {                                       \
    ::bridgenav::Status _st = (expr);        \
    if (!_st.ok()) return _st;               \
  } while (0)

// Evaluates a StatusOr expression; on error returns its status from the
// enclosing function, else moves the value into `lhs` (a declaration such as
// `auto x` / `const Foo x`, or an existing variable):
//   BRIDGENAV_ASSIGN_OR_RETURN(auto imu, io::ReadImuCsv(path));
// It expands to several statements: under an `if`, use braces.
#define BRIDGENAV_ASSIGN_OR_RETURN(lhs, expr) \
  BRIDGENAV_ASSIGN_OR_RETURN_IMPL_(BRIDGENAV_STATUS_CONCAT_(status_or_, __LINE__), lhs, expr)
#define BRIDGENAV_STATUS_CONCAT_INNER_(a, b) a##b
#define BRIDGENAV_STATUS_CONCAT_(a, b) BRIDGENAV_STATUS_CONCAT_INNER_(a, b)
#define BRIDGENAV_ASSIGN_OR_RETURN_IMPL_(tmp, lhs, expr) \
  auto tmp = (expr);                                      \
  if (!tmp.ok()) return tmp.status();                     \
  lhs = std::move(tmp).value()

#endif  // BRIDGENAV_CORE_STATUS_H_
