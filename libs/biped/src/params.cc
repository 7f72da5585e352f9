#include "triprtd/biped/params.h"

#include <cmath>
#include <sstream>

#include "triprtd/common/config.h"

namespace triprtd::biped {
namespace {

// Relative tolerance on femur = tibia length: the phase formula is exact only when equal.
constexpr double kLengthMatchTolerance = 1e-9;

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

bool LengthsMatch(double a, double b) {
  return std::abs(a - b) <= kLengthMatchTolerance * std::max(std::abs(a), std::abs(b));
}

LinkParams ParseLink(const ConfigNode& set, std::string_view key, const LinkParams* length_from) {
  const ConfigNode node = set.Child(key);
  LinkParams link;
  if (length_from != nullptr) {
    node.RejectUnknownKeys({"mass", "com", "inertia", "length"});
    link.length = node.Has("length") ? node.GetPositive("length") : length_from->length;
  } else {
    node.RejectUnknownKeys({"mass", "length", "com", "inertia"});
    link.length = node.GetPositive("length");
  }
  link.mass = node.GetPositive("mass");
  link.inertia = node.GetPositive("inertia");
  link.com = node.GetDoubleIn("com", 0.0, link.length);
  return link;
}

}  // namespace

Result<void> BipedParams::Validate() const {
  if (!(gravity > 0.0) || !std::isfinite(gravity)) {
    return Fail("gravity: must be > 0, got " + std::to_string(gravity));
  }
  if (!(friction_coefficient > 0.0) || !std::isfinite(friction_coefficient)) {
    return Fail("friction_coefficient: must be > 0, got " + std::to_string(friction_coefficient));
  }
  for (auto [link, link_name] : {std::pair{&torso, "torso"}, std::pair{&femur, "femur"},
                                 std::pair{&tibia, "tibia"},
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

Result<BipedParams> LoadBipedParams(const std::filesystem::path& file, std::string_view set_name) {
  Result<ConfigNode> root = ConfigNode::LoadFile(file);
  if (!root) return std::unexpected(root.error());
  return ParseConfig([&]() -> BipedParams {
    const ConfigNode sets = root->Child("parameter_sets");
    if (!sets.Has(set_name)) {
      std::string known;
      for (const std::string& key : sets.Keys()) known += (known.empty() ? "" : ", ") + key;
      sets.Throw(set_name, "unknown parameter set (known: " + known + ")");
    }
    const ConfigNode set = sets.Child(set_name);
    set.RejectUnknownKeys(
        {"gravity", "friction_coefficient", "torso", "femur", "tibia", "prosthetic_tibia"});
    BipedParams params;
    params.name = std::string(set_name);
    params.gravity = set.GetDoubleOr("gravity", 9.81);
    if (!(params.gravity > 0.0)) set.Throw("gravity", "must be > 0");
    params.friction_coefficient = set.GetDoubleOr("friction_coefficient", 0.6);
    if (!(params.friction_coefficient > 0.0)) set.Throw("friction_coefficient", "must be > 0");
    params.torso = ParseLink(set, "torso", nullptr);
    params.femur = ParseLink(set, "femur", nullptr);
    params.tibia = ParseLink(set, "tibia", nullptr);
    // The prosthetic shank defaults to the intact tibia; its length, if given, must match.
    params.prosthetic_tibia =
        set.Has("prosthetic_tibia") ? ParseLink(set, "prosthetic_tibia", &params.tibia)
                                    : params.tibia;
    if (!LengthsMatch(params.femur.length, params.tibia.length)) {
      set.Child("tibia").Throw("length",
                               "must equal femur.length (" + std::to_string(params.femur.length) +
                                   "): theta = -q_h1 - q_h2 - q_p1/2 assumes equal lengths");
    }
    if (!LengthsMatch(params.prosthetic_tibia.length, params.tibia.length)) {
      set.Child("prosthetic_tibia")
          .Throw("length", "must equal tibia.length (" + std::to_string(params.tibia.length) + ")");
    }
    if (Result<void> valid = params.Validate(); !valid) {
      set.Throw("", valid.error().message);
    }
    return params;
  });
}

}  // namespace triprtd::biped
