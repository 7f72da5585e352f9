#include "triprtd/config/biped_params.h"

#include <string>

#include "triprtd/config/config_node.h"

namespace triprtd::config {
namespace {

using biped::LengthsMatch;
using biped::LinkParams;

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

Result<biped::BipedParams> LoadBipedParams(const std::filesystem::path& file,
                                           std::string_view set_name) {
  Result<ConfigNode> root = ConfigNode::LoadFile(file);
  if (!root) return std::unexpected(root.error());
  return ParseConfig([&]() -> biped::BipedParams {
    const ConfigNode sets = root->Child("parameter_sets");
    if (!sets.Has(set_name)) {
      std::string known;
      for (const std::string& key : sets.Keys()) known += (known.empty() ? "" : ", ") + key;
      sets.Throw(set_name, "unknown parameter set (known: " + known + ")");
    }
    const ConfigNode set = sets.Child(set_name);
    set.RejectUnknownKeys(
        {"gravity", "friction_coefficient", "torso", "femur", "tibia", "prosthetic_tibia"});
    biped::BipedParams params;
    params.name = std::string(set_name);
    params.gravity = set.GetDoubleOr("gravity", 9.81);
    if (!(params.gravity > 0.0)) set.Throw("gravity", "must be > 0");
    params.friction_coefficient = set.GetDoubleOr("friction_coefficient", 0.6);
    if (!(params.friction_coefficient > 0.0)) set.Throw("friction_coefficient", "must be > 0");
    params.torso = ParseLink(set, "torso", nullptr);
    params.femur = ParseLink(set, "femur", nullptr);
    params.tibia = ParseLink(set, "tibia", nullptr);
    // The prosthetic shank defaults to the intact tibia; its length, if given, must match.
    params.prosthetic_tibia = set.Has("prosthetic_tibia")
                                  ? ParseLink(set, "prosthetic_tibia", &params.tibia)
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

}  // namespace triprtd::config
