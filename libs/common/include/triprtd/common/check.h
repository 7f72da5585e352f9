#pragma once
/// Contract checks that throw with the expected and actual values (Drake's DRAKE_THROW_UNLESS).

#include <cmath>
#include <sstream>
#include <stdexcept>
#include <string>
#include <string_view>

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
      triprtd_msg_ << message;                                                              \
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

}  // namespace triprtd
