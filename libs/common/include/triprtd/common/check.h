#pragma once
/// Contract checks that throw with the expected and actual values (Drake's DRAKE_THROW_UNLESS).

#include <cmath>
#include <sstream>
#include <stdexcept>
#include <string>
#include <string_view>
#include <utility>

#include "triprtd/common/result.h"

namespace triprtd {

/// Thrown for contract violations: wrong sizes, non-finite inputs, out-of-range arguments.
class ContractViolation : public std::invalid_argument {
 public:
  using std::invalid_argument::invalid_argument;
};

namespace internal {
[[noreturn]] void ThrowContractViolation(std::string_view condition, std::string_view message,
                                         std::string_view file, int line);
}  // namespace internal

/// Throws ContractViolation with `message` unless `condition` holds.
#define TRIPRTD_THROW_UNLESS(condition, message)                                            \
  do {                                                                                      \
    if (!(condition)) {                                                                     \
      std::ostringstream triprtd_msg_;                                                      \
      /* `message` is a stream expression ("a " << x): parentheses would break it */        \
      triprtd_msg_ << message; /* NOLINT(bugprone-macro-parentheses) */                     \
      ::triprtd::internal::ThrowContractViolation(#condition, triprtd_msg_.str(), __FILE__, \
                                                  __LINE__);                                \
    }                                                                                       \
  } while (false)

/// Throws unless every entry of `values` is finite; `what` names the quantity and
/// `names` (optional) names each entry, so the message says which one was bad.
template <typename Vector>
void ThrowUnlessFinite(const Vector& values, std::string_view what,
                       const char* const* names = nullptr) {
  for (int i = 0; i < static_cast<int>(values.size()); ++i) {
    if (!std::isfinite(values[i])) {
      std::ostringstream msg;
      msg << what << "[" << i << "]";
      if (names != nullptr) msg << " (" << names[i] << ")";
      msg << " is not finite (got " << values[i] << ")";
      throw ContractViolation(msg.str());
    }
  }
}

/// The value of a Result that the caller's own contract guarantees (an index it made, an
/// interval it built): throws ContractViolation naming `what` and the error instead of
/// dereferencing an error, which would be undefined behaviour.
template <typename T>
T ValueOrThrow(Result<T>&& result, std::string_view what) {
  if (!result) throw ContractViolation(std::string(what) + ": " + result.error().message);
  return std::move(*result);
}

}  // namespace triprtd
