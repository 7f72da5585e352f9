#include "triprtd/stumble/human_variant.h"

#include <charconv>
#include <cmath>
#include <numbers>

namespace triprtd::stumble {
namespace {

Result<double> ParseNumber(std::string_view text, std::string_view what) {
  double value = 0;
  const auto [end, error] = std::from_chars(text.data(), text.data() + text.size(), value);
  if (error != std::errc() || end != text.data() + text.size() || !std::isfinite(value))
    return Fail("held-out human: " + std::string(what) + ": '" + std::string(text) +
                "' is not a number");
  return value;
}

}  // namespace

Result<HumanVariant> ParseHumanVariant(std::string_view text) {
  HumanVariant v;
  v.name = std::string(text);
  if (text.empty()) return Fail("held-out human: empty (want e.g. gains=0.8)");
  std::string_view rest = text;
  for (bool more = true; more;) {
    const std::size_t comma = rest.find(',');
    const std::string_view part = rest.substr(0, comma);
    more = comma != std::string_view::npos;
    if (more) rest = rest.substr(comma + 1);
    const std::size_t eq = part.find('=');
    if (eq == std::string_view::npos)
      return Fail("held-out human '" + v.name + "': '" + std::string(part) + "' is not key=value");
    const std::string_view key = part.substr(0, eq);
    Result<double> value = ParseNumber(part.substr(eq + 1), key);
    if (!value) return std::unexpected(value.error());
    if (key == "gains") {
      if (*value <= 0) return Fail("held-out human '" + v.name + "': gains must be > 0");
      v.swing_gain_scale = *value;
    } else if (key == "delay") {
      if (*value < 0 || *value >= 1)
        return Fail("held-out human '" + v.name + "': delay must be in [0, 1) s");
      v.reaction_delay = *value;
    } else if (key == "noise") {
      if (*value < 0) return Fail("held-out human '" + v.name + "': noise must be >= 0 rad");
      v.final_noise = *value;
    } else {
      return Fail("held-out human '" + v.name + "': unknown key '" + std::string(key) +
                  "' (gains, delay, noise)");
    }
  }
  return v;
}

std::vector<HumanVariant> DefaultHeldOutHumans() {
  const double noise = 1.5 * std::numbers::pi / 180.0;
  return {{"gains=0.8", 0.8, 0, 0},
          {"gains=1.2", 1.2, 0, 0},
          {"delay=0.02", 1, 0.02, 0},
          {"delay=0.04", 1, 0.04, 0},
          {"noise=0.0262", 1, 0, noise}};
}

ToeCatchConfig WithHuman(ToeCatchConfig c, const HumanVariant& v, Rng* rng) {
  c.swing_kp *= v.swing_gain_scale;
  c.swing_kd *= v.swing_gain_scale;
  c.reaction_delay = v.reaction_delay;
  if (v.final_noise > 0) {
    c.final_hip_offset = UniformScalar(rng, -v.final_noise, v.final_noise);
    c.final_knee_offset = UniformScalar(rng, -v.final_noise, v.final_noise);
  }
  return c;
}

}  // namespace triprtd::stumble
