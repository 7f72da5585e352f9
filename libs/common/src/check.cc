#include "triprtd/common/check.h"

namespace triprtd::internal {

void ThrowContractViolation(std::string_view condition, std::string_view message,
                            std::string_view file, int line) {
  std::ostringstream out;
  out << message << " [failed: " << condition << " at " << file << ":" << line << "]";
  throw ContractViolation(out.str());
}

}  // namespace triprtd::internal
