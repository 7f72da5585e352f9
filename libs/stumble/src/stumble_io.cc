#include "triprtd/stumble/stumble_io.h"

#include <cmath>
#include <fstream>
#include <sstream>

#include <nlohmann/json.hpp>

#include "triprtd/common/file_io.h"

namespace triprtd::stumble {
namespace {

using nlohmann::json;

json Vec(const biped::Vec5& v) { return json::array({v[0], v[1], v[2], v[3], v[4]}); }

biped::Vec5 VecFrom(const json& j, const char* what) {
  if (!j.is_array() || j.size() != biped::kNq) {
    throw std::runtime_error(std::string(what) + ": expected 5 numbers");
  }
  biped::Vec5 v;
  for (int i = 0; i < biped::kNq; ++i) {
    v[i] = j[i].get<double>();
    if (!std::isfinite(v[i])) throw std::runtime_error(std::string(what) + ": non-finite value");
  }
  return v;
}

json StateJson(const biped::BipedState& x) {
  return {{"q", Vec(x.q)}, {"qd", Vec(x.qd)}, {"prosthesis_in_stance", x.prosthesis_in_stance}};
}

biped::BipedState StateFrom(const json& j, const std::string& what) {
  biped::BipedState x;
  x.q = VecFrom(j.at("q"), (what + ".q").c_str());
  x.qd = VecFrom(j.at("qd"), (what + ".qd").c_str());
  x.prosthesis_in_stance = j.at("prosthesis_in_stance").get<bool>();
  return x;
}

Result<json> ReadJson(const std::filesystem::path& file, int version) {
  std::ifstream in(file);
  if (!in) return Fail(file.string() + ": cannot open");
  try {
    json j = json::parse(in);
    if (j.at("format_version").get<int>() != version) {
      return Fail(file.string() + ": format_version " +
                  std::to_string(j["format_version"].get<int>()) + ", expected " +
                  std::to_string(version));
    }
    return j;
  } catch (const std::exception& e) {
    return Fail(file.string() + ": " + e.what());
  }
}

Result<void> WriteJson(const std::filesystem::path& file, const json& j) {
  return WriteFileAtomically(file, j.dump(1) + "\n");
}

json OutcomeJson(const StumbleOutcome& o, bool with_samples) {
  json j = {{"recovered", o.recovered},
            {"completed_stumble_step", o.completed_stumble_step},
            {"failure", o.failure},
            {"distance_to_gait", o.distance_to_gait},
            {"times", {o.times.onset, o.times.release, o.times.strike}},
            {"step_length", o.result.steps.empty() ? 0.0 : o.result.steps[0].step_length}};
  if (!with_samples) return j;
  j["onset_state"] = StateJson(o.onset_state);
  j["pre_impact"] = StateJson(o.pre_impact);
  json t = json::array(), q = json::array(), qd = json::array();
  for (const biped::Sample& s : o.result.samples) {
    t.push_back(s.t);
    q.push_back(Vec(s.x.q));
    qd.push_back(Vec(s.x.qd));
  }
  j["samples"] = {{"t", t}, {"q", q}, {"qd", qd}};
  return j;
}

StumbleOutcome OutcomeFrom(const json& j, const std::string& what) {
  StumbleOutcome o;
  o.recovered = j.at("recovered").get<bool>();
  o.completed_stumble_step = j.at("completed_stumble_step").get<bool>();
  o.failure = j.at("failure").get<std::string>();
  o.distance_to_gait = j.at("distance_to_gait").get<double>();
  const json& times = j.at("times");
  o.times = {times.at(0).get<double>(), times.at(1).get<double>(), times.at(2).get<double>()};
  biped::StepRecord step;
  step.step_length = j.at("step_length").get<double>();
  o.result.steps.push_back(step);
  if (!j.contains("samples")) return o;
  o.onset_state = StateFrom(j.at("onset_state"), what + ".onset_state");
  o.pre_impact = StateFrom(j.at("pre_impact"), what + ".pre_impact");
  const json& s = j.at("samples");
  const json &t = s.at("t"), &q = s.at("q"), &qd = s.at("qd");
  if (t.size() != q.size() || t.size() != qd.size()) {
    throw std::runtime_error(what + ".samples: t, q and qd differ in length");
  }
  for (size_t i = 0; i < t.size(); ++i) {
    biped::Sample sample;
    sample.t = t[i].get<double>();
    sample.x.q = VecFrom(q[i], (what + ".samples.q").c_str());
    sample.x.qd = VecFrom(qd[i], (what + ".samples.qd").c_str());
    o.result.samples.push_back(sample);
  }
  return o;
}

json FitJson(const JointVelocityFit& f) {
  json during = json::array(), after = json::array();
  for (int i = 0; i < kFitCoefficients; ++i) {
    during.push_back(f.during[i]);
    after.push_back(f.after[i]);
  }
  return {{"during", during}, {"after", after}};
}

JointVelocityFit FitFrom(const json& j, const std::string& what) {
  JointVelocityFit f;
  const json &d = j.at("during"), &a = j.at("after");
  if (d.size() != kFitCoefficients || a.size() != kFitCoefficients) {
    throw std::runtime_error(what + ": expected 6 coefficients per piece");
  }
  for (int i = 0; i < kFitCoefficients; ++i) {
    f.during[i] = d[i].get<double>();
    f.after[i] = a[i].get<double>();
    if (!std::isfinite(f.during[i]) || !std::isfinite(f.after[i])) {
      throw std::runtime_error(what + ": non-finite coefficient");
    }
  }
  return f;
}

template <typename T>
json Array(const T& values) {
  json out = json::array();
  for (double v : values) out.push_back(std::isfinite(v) ? json(v) : json(nullptr));
  return out;
}

}  // namespace

Result<std::string> ReadInputsHash(const std::filesystem::path& file) {
  std::ifstream in(file);
  if (!in) return Fail(file.string() + ": cannot open");
  try {
    return json::parse(in).at("inputs_hash").get<std::string>();
  } catch (const std::exception& e) {
    return Fail(file.string() + ": " + e.what());
  }
}

Result<void> SaveRecoveries(const std::filesystem::path& file, const std::string& inputs_hash,
                            const std::vector<StepLengthRecoveries>& library) {
  json lengths = json::array();
  for (const StepLengthRecoveries& r : library) {
    json trials = json::array();
    for (const RecoveryTrial& t : r.trials) {
      trials.push_back({{"k", t.k},
                        {"knee", {t.knee.during, t.knee.after}},
                        {"interpolated", t.interpolated},
                        {"robustness", t.robustness},
                        {"outcome", OutcomeJson(t.outcome, true)},
                        {"nominal", OutcomeJson(t.nominal, false)}});
    }
    lengths.push_back({{"gait_index", r.gait_index},
                       {"step_length", r.step_length},
                       {"plan_k0", {r.plan_k0.during, r.plan_k0.after}},
                       {"plan_k1", {r.plan_k1.during, r.plan_k1.after}},
                       {"least_robustness", r.least_robustness},
                       {"grid_recovering", r.grid_recovering},
                       {"grid_plans", r.grid_plans},
                       {"trials", trials}});
  }
  return WriteJson(file, {{"format_version", kStumbleFileFormatVersion},
                          {"inputs_hash", inputs_hash},
                          {"step_lengths", lengths}});
}

Result<std::vector<StepLengthRecoveries>> LoadRecoveries(const std::filesystem::path& file,
                                                         std::string* inputs_hash) {
  Result<json> j = ReadJson(file, kStumbleFileFormatVersion);
  if (!j) return std::unexpected(j.error());
  std::vector<StepLengthRecoveries> out;
  try {
    if (inputs_hash) *inputs_hash = j->at("inputs_hash").get<std::string>();
    int index = 0;
    for (const json& l : j->at("step_lengths")) {
      const std::string where = "step_lengths[" + std::to_string(index++) + "]";
      StepLengthRecoveries r;
      r.gait_index = l.at("gait_index").get<int>();
      r.step_length = l.at("step_length").get<double>();
      r.plan_k0 = {l.at("plan_k0").at(0).get<double>(), l.at("plan_k0").at(1).get<double>()};
      r.plan_k1 = {l.at("plan_k1").at(0).get<double>(), l.at("plan_k1").at(1).get<double>()};
      r.least_robustness = l.at("least_robustness").get<int>();
      r.grid_recovering = l.at("grid_recovering").get<int>();
      r.grid_plans = l.at("grid_plans").get<int>();
      int ti = 0;
      for (const json& t : l.at("trials")) {
        const std::string tw = where + ".trials[" + std::to_string(ti++) + "]";
        RecoveryTrial trial;
        trial.k = t.at("k").get<double>();
        if (!(trial.k >= 0.0 && trial.k <= 1.0)) throw std::runtime_error(tw + ".k outside [0, 1]");
        trial.knee = {t.at("knee").at(0).get<double>(), t.at("knee").at(1).get<double>()};
        trial.interpolated = t.at("interpolated").get<bool>();
        trial.robustness = t.at("robustness").get<int>();
        trial.outcome = OutcomeFrom(t.at("outcome"), tw + ".outcome");
        trial.nominal = OutcomeFrom(t.at("nominal"), tw + ".nominal");
        r.trials.push_back(std::move(trial));
      }
      out.push_back(std::move(r));
    }
  } catch (const std::exception& e) {
    return Fail(file.string() + ": " + e.what());
  }
  return out;
}

Result<void> SaveFits(const std::filesystem::path& file, const std::string& inputs_hash,
                      const std::vector<StepLengthFit>& fits) {
  json lengths = json::array();
  for (const StepLengthFit& f : fits) {
    json joints = json::array();
    for (const JointVelocityFit& jf : f.joints) joints.push_back(FitJson(jf));
    lengths.push_back({{"gait_index", f.gait_index},
                       {"step_length", f.step_length},
                       {"onset_state", StateJson(f.onset_state)},
                       {"joints", joints},
                       {"catch_duration", {f.catch_duration.c0, f.catch_duration.c1}},
                       {"after_duration", {f.after_duration.c0, f.after_duration.c1}},
                       {"fit_trials", f.fit_trials},
                       {"held_out_trials", f.held_out_trials},
                       {"held_out_rms", Array(f.held_out_rms)},
                       {"fit_rms", Array(f.fit_rms)},
                       {"heel_strike_error", Array(f.heel_strike_error)},
                       {"duration_rms", f.duration_rms}});
  }
  return WriteJson(file, {{"format_version", kFitFileFormatVersion},
                          {"inputs_hash", inputs_hash},
                          {"step_lengths", lengths}});
}

Result<std::vector<StepLengthFit>> LoadFits(const std::filesystem::path& file,
                                            std::string* inputs_hash) {
  Result<json> j = ReadJson(file, kFitFileFormatVersion);
  if (!j) return std::unexpected(j.error());
  std::vector<StepLengthFit> out;
  try {
    if (inputs_hash) *inputs_hash = j->at("inputs_hash").get<std::string>();
    int index = 0;
    for (const json& l : j->at("step_lengths")) {
      const std::string where = "step_lengths[" + std::to_string(index++) + "]";
      StepLengthFit f;
      f.gait_index = l.at("gait_index").get<int>();
      f.step_length = l.at("step_length").get<double>();
      f.onset_state = StateFrom(l.at("onset_state"), where + ".onset_state");
      const json& joints = l.at("joints");
      if (joints.size() != biped::kNq) throw std::runtime_error(where + ".joints: expected 5");
      for (int i = 0; i < biped::kNq; ++i) {
        f.joints[i] = FitFrom(joints[i], where + ".joints[" + std::to_string(i) + "]");
      }
      f.catch_duration = {l.at("catch_duration").at(0).get<double>(),
                          l.at("catch_duration").at(1).get<double>()};
      f.after_duration = {l.at("after_duration").at(0).get<double>(),
                          l.at("after_duration").at(1).get<double>()};
      for (double k : {0.0, 1.0}) {
        if (!(f.catch_duration(k) > 0.0) || !(f.after_duration(k) > 0.0)) {
          throw std::runtime_error(where + ": durations must be > 0 over k in [0, 1]");
        }
      }
      f.fit_trials = l.at("fit_trials").get<std::vector<int>>();
      f.held_out_trials = l.at("held_out_trials").get<std::vector<int>>();
      for (int i = 0; i < biped::kNq; ++i) {
        f.held_out_rms[i] = l.at("held_out_rms").at(i).is_null()
                                ? std::nan("")
                                : l["held_out_rms"][i].get<double>();
        f.fit_rms[i] =
            l.at("fit_rms").at(i).is_null() ? std::nan("") : l["fit_rms"][i].get<double>();
      }
      for (const json& e : l.at("heel_strike_error")) {
        f.heel_strike_error.push_back(e.is_null() ? std::nan("") : e.get<double>());
      }
      f.duration_rms = l.at("duration_rms").get<double>();
      out.push_back(std::move(f));
    }
  } catch (const std::exception& e) {
    return Fail(file.string() + ": " + e.what());
  }
  return out;
}

}  // namespace triprtd::stumble
