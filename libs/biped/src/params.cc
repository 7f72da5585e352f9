#include "triprtd/biped/params.h"

#include <algorithm>
#include <cmath>
#include <sstream>

namespace triprtd::biped {
namespace {

std::string CheckLink(const LinkParams& link, std::string_view name, bool check_length) {
  std::ostringstream out;
  auto positive = [&](double value, std::string_view field) {
    if (!(value > 0.0) || !std::isfinite(value)) {
      out << name << "." << field << ": must be > 0, got " << value;
      return false;
    }
    return true;
  };
  if (!positive(link.mass, "mass")) return out.str();
  if (check_length && !positive(link.length, "length")) return out.str();
  if (!positive(link.inertia, "inertia")) return out.str();
  if (!(link.com >= 0.0 && link.com <= link.length)) {
    out << name << ".com: must be in [0, length = " << link.length << "], got " << link.com;
    return out.str();
  }
  return {};
}

}  // namespace

Result<void> BipedParams::Validate() const {
  if (!(gravity > 0.0) || !std::isfinite(gravity)) {
    return Fail("gravity: must be > 0, got " + std::to_string(gravity));
  }
  if (!(friction_coefficient > 0.0) || !std::isfinite(friction_coefficient)) {
    return Fail("friction_coefficient: must be > 0, got " + std::to_string(friction_coefficient));
  }
  for (auto [link, link_name] :
       {std::pair{&torso, "torso"}, std::pair{&femur, "femur"}, std::pair{&tibia, "tibia"},
        std::pair{&prosthetic_tibia, "prosthetic_tibia"}}) {
    if (std::string problem = CheckLink(*link, link_name, true); !problem.empty()) {
      return Fail(problem);
    }
  }
  if (!LengthsMatch(femur.length, tibia.length)) {
    return Fail("femur.length (" + std::to_string(femur.length) + ") must equal tibia.length (" +
                std::to_string(tibia.length) +
                "): the phase variable theta = -q_h1 - q_h2 - q_p1/2 assumes equal lengths");
  }
  if (!LengthsMatch(prosthetic_tibia.length, tibia.length)) {
    return Fail("prosthetic_tibia.length (" + std::to_string(prosthetic_tibia.length) +
                ") must equal tibia.length (" + std::to_string(tibia.length) + ")");
  }
  return {};
}

BipedParams RabbitParams() { return BipedParams{}; }

bool LengthsMatch(double a, double b) {
  return std::abs(a - b) <= kLengthMatchTolerance * std::max(std::abs(a), std::abs(b));
}

}  // namespace triprtd::biped
