// triprtd_bad_input: feeds one running service (tests/system/bad_input_test.sh) bad messages on
// every topic it reads: NaN, inf and out-of-range fields, enum values outside the IDL's,
// unknown request ids, and payloads that are not valid CDR at all (truncated, oversized
// sequence/string lengths, random bytes at the type's largest size). Checks what the service
// must do with each (answer an error naming the field, fall back, keep the nominal knee, or
// drop it and report it on Health), and then that it still serves a good message. Prints one
// line per check ("ok …" / "FAIL …"); exit 1 if any failed.
#include <chrono>
#include <cmath>
#include <cstdio>
#include <functional>
#include <limits>
#include <optional>
#include <random>
#include <string>
#include <thread>
#include <vector>

#include <CLI/CLI.hpp>

#include "readiness.h"
#include "service_support.h"
#include "triprtd/transport/endpoint.h"
#include "triprtd/transport/raw_endpoint.h"
#include "wire_state.h"

namespace {

using namespace triprtd;
using Clock = std::chrono::steady_clock;
constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();
constexpr double kInf = std::numeric_limits<double>::infinity();
constexpr auto kAnswerWait = std::chrono::seconds(3);

int failures = 0;
void Check(bool ok, const std::string& what, const std::string& detail = {}) {
  std::printf("%s %s%s%s\n", ok ? "ok" : "FAIL", what.c_str(), detail.empty() ? "" : ": ",
              detail.c_str());
  std::fflush(stdout);
  failures += !ok;
}

// One bad-input case: the field the answer must name, and how the good message is spoiled.
template <typename T>
struct Spoiled {
  std::string field;
  std::function<void(T&)> spoil;
};

// The first sample `pred` accepts within `timeout`; others are discarded.
template <typename T, typename Pred>
std::optional<T> Await(transport::Reader<T>& reader, Pred pred,
                       std::chrono::nanoseconds timeout = kAnswerWait) {
  const auto until = Clock::now() + timeout;
  while (Clock::now() < until) {
    reader.WaitFor(std::chrono::milliseconds(20));
    for (const T& x : reader.Take()) {
      if (pred(x)) return x;
    }
  }
  return std::nullopt;
}

// The service's Health error count, from its latest Health sample.
class HealthWatch {
 public:
  HealthWatch(transport::Reader<Health> reader, std::string service)
      : reader_(std::move(reader)), service_(std::move(service)) {}
  std::uint64_t Errors() {
    for (const Health& h : reader_.Take()) {
      if (h.service().to_string() == service_)
        errors_ = std::max(errors_, h.errors()), message_ = h.message().to_string();
    }
    return errors_;
  }
  // Waits until the error count exceeds `before`.
  bool RoseAbove(std::uint64_t before) {
    const auto until = Clock::now() + kAnswerWait;
    while (Clock::now() < until) {
      if (Errors() > before) return true;
      reader_.WaitFor(std::chrono::milliseconds(20));
    }
    return false;
  }
  const std::string& message() const { return message_; }

 private:
  transport::Reader<Health> reader_;
  std::string service_;
  std::uint64_t errors_ = 0;
  std::string message_;
};

// Payloads that are not valid CDR for `topic`: cut short, a length field of 2^31 where a
// sequence or string starts (found by scanning: every 4-byte-aligned offset), random bytes.
std::vector<std::vector<std::uint8_t>> Garbage(const std::vector<std::uint8_t>& valid,
                                               std::mt19937& rng) {
  std::vector<std::vector<std::uint8_t>> out;
  out.push_back({0x00, 0x01, 0x00, 0x00});  // header only
  out.push_back(
      std::vector<std::uint8_t>(valid.begin(), valid.begin() + valid.size() / 2));  // cut in half
  out.push_back({0x00, 0x01, 0x00, 0x00, 0xff, 0xff});  // a partial field
  for (std::size_t at = 4; at + 4 <= valid.size(); at += 4) {
    std::vector<std::uint8_t> v = valid;
    v[at] = 0x00, v[at + 1] = 0x00, v[at + 2] = 0x00, v[at + 3] = 0x80;  // 2^31, little endian
    out.push_back(v);
  }
  std::uniform_int_distribution<int> byte(0, 255);
  for (int i = 0; i < 8; ++i) {
    std::vector<std::uint8_t> v(valid.size());
    for (auto& b : v) b = static_cast<std::uint8_t>(byte(rng));
    v[0] = 0x00, v[1] = 0x01;  // a plausible CDR little-endian header, so the decoder runs
    out.push_back(v);
  }
  return out;
}

// Serializes a sample the way its writer would (for the garbage's starting point).
template <typename T>
std::vector<std::uint8_t> Serialize(const T& sample) {
  typename transport::TopicTraits<T>::PubSubType type;
  eprosima::fastrtps::rtps::SerializedPayload_t payload(
      type.getSerializedSizeProvider(const_cast<T*>(&sample))());
  type.serialize(const_cast<T*>(&sample), &payload);
  return std::vector<std::uint8_t>(payload.data, payload.data + payload.length);
}

// Writes every garbage payload on `topic` from a raw participant; counts what was refused
// before it left (a payload larger than the type's bound never reaches the wire).
template <typename T>
int SendGarbage(const transport::Participant& raw, const std::string& topic, const T& valid,
                std::mt19937& rng) {
  // The topic's own QoS (a transient-local reader does not match a volatile writer).
  std::string profile;
  for (const transport::TopicInfo& t : transport::KnownTopics()) {
    if (t.topic == topic) profile = std::string(t.qos_profile);
  }
  auto writer = transport::RawWriter::Create(raw, topic, profile);
  if (!writer) {
    Check(false, "raw writer on " + topic, writer.error().message);
    return 0;
  }
  writer->WaitForMatched(1, std::chrono::seconds(5));
  int sent = 0;
  for (const auto& bytes : Garbage(Serialize(valid), rng)) sent += writer->Write(bytes).has_value();
  writer->WaitForAcknowledgments(std::chrono::seconds(3));
  return sent;
}

struct Context {
  services::ServiceRuntime* rt;
  const transport::Participant* raw;
  services::Bundle* bundle;
  std::mt19937 rng{7};
  std::uint64_t next_id = (static_cast<std::uint64_t>(std::time(nullptr)) << 20) + (3u << 18);
};

// A writer that sees the service's reader matched may still write before that reader has
// matched the writer, and the reader drops the sample for good (readiness.h): wait for the
// service's HEALTH_OK, which it gives once its readers have a writer.
void AwaitServing(Context& c, const std::string& service) {
  Result<void> ok =
      services::WaitForHealthy(*c.rt->participant, {{service, 1}}, std::chrono::seconds(10));
  Check(ok.has_value(), service + " says OK: its readers have matched this program's writers",
        ok ? "" : ok.error().message);
}

StumbleEvent GoodEvent(Context& c, std::uint64_t id) {
  const auto& fit = c.bundle->planning->fits().front();
  return services::ToStumbleEvent(fit.onset_state, 1, id, 0, 0.0, 0.0, 0.1, 0.05);
}

PlanRequest GoodRequest(Context& c, std::uint64_t id) {
  const auto& fit = c.bundle->planning->fits().front();
  PlanRequest q;
  q.request_id(id);
  q.trial_id(1);
  std::array<double, 5> q0{};
  for (int i = 0; i < 5; ++i) q0[i] = fit.onset_state.q[i];
  q.q0_rad(q0);
  q.step_length_index(0);
  q.kh_lo(0.0);
  q.kh_hi(0.1);
  q.cost(COST_ZERO);
  q.preferred_kp(0.5);
  q.deadline_s(0.5);
  q.solver(SOLVER_EXACT);
  return q;
}

// A recovery command the planner could have sent (k_p* 0.5 of the first step length), valid
// for every tick, under a fresh request id.
KneeCommand GoodCommand(Context& c, std::uint32_t trial) {
  KneeCommand x;
  x.request_id(++c.next_id);
  x.trial_id(trial);
  x.mode(KNEE_RECOVERY);
  x.kp_star(0.5);
  x.step_length_index(0);
  x.kh_model(0.05);
  x.valid_from_tick(0);
  x.valid_until_tick(std::numeric_limits<std::uint64_t>::max());
  x.kp_subinterval(5);
  return x;
}

// ---- planner_worker: PlanRequest in, PlanResult out ----
void Worker(Context& c) {
  auto requests = transport::Writer<PlanRequest>::Create(*c.rt->participant);
  auto results = transport::Reader<PlanResult>::Create(*c.rt->participant);
  if (!requests || !results) return Check(false, "endpoints");
  Check(requests->WaitForMatched(1, std::chrono::seconds(10)),
        "a worker's PlanRequest reader matched");
  AwaitServing(c, "planner_worker");
  const std::vector<Spoiled<PlanRequest>> cases{
      {"q0[1]",
       [](PlanRequest& q) {
         auto a = q.q0_rad();
         a[1] = kNaN;
         q.q0_rad(a);
       }},
      {"q0[3]",
       [](PlanRequest& q) {
         auto a = q.q0_rad();
         a[3] = kInf;
         q.q0_rad(a);
       }},
      {"kh_hi", [](PlanRequest& q) { q.kh_hi(kInf); }},
      {"kh_lo", [](PlanRequest& q) { q.kh_lo(-0.5); }},
      {"kh_lo",
       [](PlanRequest& q) {
         q.kh_lo(0.8);
         q.kh_hi(0.2);
       }},
      {"step_length_index", [](PlanRequest& q) { q.step_length_index(99); }},
      {"step_length_index", [](PlanRequest& q) { q.step_length_index(-1); }},
      {"deadline_s", [](PlanRequest& q) { q.deadline_s(kNaN); }},
      {"deadline_s", [](PlanRequest& q) { q.deadline_s(-1.0); }},
      {"preferred_kp",
       [](PlanRequest& q) {
         q.cost(COST_PREFERRED);
         q.preferred_kp(7.0);
       }},
      {"cost", [](PlanRequest& q) { q.cost(static_cast<CostKind>(42)); }},
      {"solver", [](PlanRequest& q) { q.solver(static_cast<SolverKind>(9)); }},
      {"request_id", [](PlanRequest& q) { q.request_id(0); }},
  };
  for (const Spoiled<PlanRequest>& k : cases) {
    PlanRequest q = GoodRequest(c, ++c.next_id);
    k.spoil(q);
    (void)requests->Write(q);
    const auto r =
        Await(*results, [&](const PlanResult& p) { return p.request_id() == q.request_id(); });
    Check(r && r->status() == PLAN_BAD_INPUT &&
              r->detail().to_string().find(k.field) != std::string::npos,
          "worker: bad " + k.field + " answered PLAN_BAD_INPUT naming it",
          r ? "status " + std::to_string(r->status()) + ", detail '" + r->detail().to_string() + "'"
            : "no answer");
  }
  const int sent = SendGarbage(*c.raw, "PlanRequest", GoodRequest(c, ++c.next_id), c.rng);
  Check(sent > 0, "worker: " + std::to_string(sent) + " malformed PlanRequest payloads sent");
  const PlanRequest good = GoodRequest(c, ++c.next_id);
  (void)requests->Write(good);
  const auto r =
      Await(*results, [&](const PlanResult& p) { return p.request_id() == good.request_id(); });
  Check(r && r->status() != PLAN_BAD_INPUT,
        "worker: still answers a good request after the garbage",
        r ? "status " + std::to_string(r->status()) : "no answer");
}

// ---- arbiter (--workers 1): StumbleEvent, HumanPrediction, PlanResult in; KneeCommand out.
// This program is its one worker.
void Arbiter(Context& c) {
  auto events = transport::Writer<StumbleEvent>::Create(*c.rt->participant);
  auto predictions = transport::Writer<HumanPrediction>::Create(*c.rt->participant);
  auto results = transport::Writer<PlanResult>::Create(*c.rt->participant);
  auto commands = transport::Reader<KneeCommand>::Create(*c.rt->participant);
  if (!events || !predictions || !results || !commands) return Check(false, "endpoints");
  Check(events->WaitForMatched(1, std::chrono::seconds(10)) &&
            commands->WaitForMatched(1, std::chrono::seconds(10)),
        "the arbiter matched");
  AwaitServing(c, "arbiter");
  const auto prediction_for = [](const StumbleEvent& e) {
    HumanPrediction p;
    p.request_id(e.request_id());
    p.trial_id(e.trial_id());
    p.kh_lo(0.0);
    p.kh_hi(0.1);
    p.predictor("bad_input");
    return p;
  };
  const auto fallback_naming = [&](std::uint64_t id, const std::string& field,
                                   const std::string& what) {
    const auto k = Await(*commands, [&](const KneeCommand& x) { return x.request_id() == id; });
    Check(
        k && k->mode() == KNEE_FALLBACK && k->reason().to_string().find(field) != std::string::npos,
        "arbiter: " + what + " → KNEE_FALLBACK naming " + field,
        k ? "mode " + std::to_string(k->mode()) + ", reason '" + k->reason().to_string() + "'"
          : "no KneeCommand");
  };
  for (const Spoiled<StumbleEvent>& k : std::vector<Spoiled<StumbleEvent>>{
           {"q0_rad",
            [](StumbleEvent& e) {
              auto a = e.q0_rad();
              a[0] = kNaN;
              e.q0_rad(a);
            }},
           {"qd0_rad_s",
            [](StumbleEvent& e) {
              auto a = e.qd0_rad_s();
              a[2] = -kInf;
              e.qd0_rad_s(a);
            }},
           {"onset_time_s", [](StumbleEvent& e) { e.onset_time_s(kNaN); }},
           {"step_length_index", [](StumbleEvent& e) { e.step_length_index(-3); }},
       }) {
    StumbleEvent e = GoodEvent(c, ++c.next_id);
    k.spoil(e);
    (void)events->Write(e);
    (void)predictions->Write(prediction_for(e));
    fallback_naming(e.request_id(), k.field, "bad StumbleEvent " + k.field);
  }
  for (const Spoiled<HumanPrediction>& k : std::vector<Spoiled<HumanPrediction>>{
           {"kh_lo", [](HumanPrediction& p) { p.kh_lo(kNaN); }},
           {"kh_hi", [](HumanPrediction& p) { p.kh_hi(1.5); }},
           {"kh_lo",
            [](HumanPrediction& p) {
              p.kh_lo(0.9);
              p.kh_hi(0.1);
            }},
           {"trial_id", [](HumanPrediction& p) { p.trial_id(p.trial_id() + 5); }},
       }) {
    const StumbleEvent e = GoodEvent(c, ++c.next_id);
    HumanPrediction p = prediction_for(e);
    k.spoil(p);
    (void)events->Write(e);
    (void)predictions->Write(p);
    fallback_naming(e.request_id(), k.field, "bad HumanPrediction " + k.field);
  }
  // Results for request ids no round has, and garbage on all three inputs.
  PlanResult stray;
  stray.request_id(123456789);
  stray.worker_id(0);
  stray.kp_lo(0.0);
  stray.kp_hi(1.0);
  stray.status(PLAN_FEASIBLE);
  stray.kp_star(0.5);
  stray.margin_m(0.01);  // a feasible result has room inside X_T
  for (int i = 0; i < 5; ++i) stray.request_id(stray.request_id() + 1), (void)results->Write(stray);
  int sent = SendGarbage(*c.raw, "StumbleEvent", GoodEvent(c, ++c.next_id), c.rng);
  sent += SendGarbage(*c.raw, "HumanPrediction", prediction_for(GoodEvent(c, c.next_id)), c.rng);
  sent += SendGarbage(*c.raw, "PlanResult", stray, c.rng);
  Check(sent > 0,
        "arbiter: " + std::to_string(sent) + " malformed payloads sent on its three inputs");
  // A good round: a malformed answer first (k_p* NaN, then outside its K̄p, then worker 7 of
  // 1), then the good one, which is the one applied. A worker answers as soon as it has the
  // round's inputs, so the answers may reach the arbiter before it has opened the round.
  const StumbleEvent e = GoodEvent(c, ++c.next_id);
  (void)events->Write(e);
  (void)predictions->Write(prediction_for(e));
  PlanResult answer = stray;
  answer.request_id(e.request_id());
  for (const auto& spoil : std::vector<std::function<void(PlanResult&)>>{
           [](PlanResult& p) { p.kp_star(kNaN); }, [](PlanResult& p) { p.kp_star(1.5); },
           [](PlanResult& p) { p.worker_id(7); },
           [](PlanResult& p) { p.status(static_cast<PlanStatus>(77)); }}) {
    PlanResult bad = answer;
    spoil(bad);
    (void)results->Write(bad);
  }
  answer.kp_star(0.375);
  (void)results->Write(answer);
  const auto k =
      Await(*commands, [&](const KneeCommand& x) { return x.request_id() == e.request_id(); });
  Check(k && k->mode() == KNEE_RECOVERY && k->kp_star() == 0.375,
        "arbiter: the good result, not a malformed one, is applied",
        k ? "mode " + std::to_string(k->mode()) + " k_p* " + std::to_string(k->kp_star()) + " '" +
                k->reason().to_string() + "'"
          : "no KneeCommand");
}

// ---- knee_tracker: KneeCommand and SensorState in; KneeTorque out ----
void Tracker(Context& c, HealthWatch& health) {
  auto commands = transport::Writer<KneeCommand>::Create(*c.rt->participant);
  auto states = transport::Writer<SensorState>::Create(
      *c.rt->participant, {"SensorState", std::string(transport::kReliableStream)});
  auto torques = transport::Reader<KneeTorque>::Create(
      *c.rt->participant, {"KneeTorque", std::string(transport::kReliableStream)});
  if (!commands || !states || !torques) return Check(false, "endpoints");
  Check(commands->WaitForMatched(1, std::chrono::seconds(10)) &&
            states->WaitForMatched(1, std::chrono::seconds(10)),
        "the tracker matched");
  AwaitServing(c, "knee_tracker");
  const auto& fit = c.bundle->planning->fits().front();
  std::uint64_t tick = 0;
  const auto torque_for = [&](const SensorState& s) {
    (void)states->Write(s);
    return Await(*torques, [&](const KneeTorque& k) {
      return k.tick() == s.tick() && k.trial_id() == s.trial_id();
    });
  };
  for (const Spoiled<KneeCommand>& k : std::vector<Spoiled<KneeCommand>>{
           {"kp_star", [](KneeCommand& x) { x.kp_star(kNaN); }},
           {"kp_star", [](KneeCommand& x) { x.kp_star(3.0); }},
           {"kh_model", [](KneeCommand& x) { x.kh_model(-kInf); }},
           {"step_length_index", [](KneeCommand& x) { x.step_length_index(1000); }},
           {"valid_from_tick",
            [](KneeCommand& x) {
              x.valid_from_tick(9);
              x.valid_until_tick(3);
            }},
           {"mode", [](KneeCommand& x) { x.mode(static_cast<KneeMode>(11)); }},
       }) {
    KneeCommand x = GoodCommand(c, 2);
    k.spoil(x);
    const std::uint64_t before = health.Errors();
    (void)commands->Write(x);
    const bool reported = health.RoseAbove(before);
    // The knee then follows the nominal controller for that request id, not the command.
    const auto t =
        torque_for(services::ToSensorState(fit.onset_state, 2, ++tick, 0.0, x.request_id()));
    Check(reported && t && std::isfinite(t->torque_nm()),
          "tracker: bad KneeCommand " + k.field +
              " rejected with a Health error, the knee stays nominal",
          !reported ? "no Health error"
          : !t      ? "no KneeTorque"
                    : health.message());
  }
  {  // A SensorState that is not finite: a passive knee (0 N·m) and a Health error.
    SensorState s = services::ToSensorState(fit.onset_state, 2, ++tick, 0.0, 0);
    auto q = s.q_rad();
    q[4] = kNaN;
    s.q_rad(q);
    const std::uint64_t before = health.Errors();
    const auto t = torque_for(s);
    Check(t && t->torque_nm() == 0.0 && health.RoseAbove(before),
          "tracker: NaN SensorState → passive knee and Health error",
          t ? std::to_string(t->torque_nm()) : "no KneeTorque");
  }
  int sent = SendGarbage(*c.raw, "KneeCommand", KneeCommand{}, c.rng);
  sent += SendGarbage(*c.raw, "SensorState", services::ToSensorState(fit.onset_state, 2, 1, 0.0, 0),
                      c.rng);
  Check(sent > 0,
        "tracker: " + std::to_string(sent) + " malformed payloads sent on its two inputs");
  const auto t = torque_for(services::ToSensorState(fit.onset_state, 2, ++tick, 0.0, 0));
  Check(t && std::isfinite(t->torque_nm()),
        "tracker: still answers a good SensorState after the garbage");
}

// ---- knee_tracker started with a tight safety envelope (bad_input_test.sh): a plannable
// recovery command must be refused naming the limit (angle, rate), or its torque clamped to the
// limit and flagged (torque); each with a Health error.
void Envelope(Context& c, HealthWatch& health, const std::string& limit, double torque_max) {
  auto commands = transport::Writer<KneeCommand>::Create(*c.rt->participant);
  auto states = transport::Writer<SensorState>::Create(
      *c.rt->participant, {"SensorState", std::string(transport::kReliableStream)});
  auto torques = transport::Reader<KneeTorque>::Create(
      *c.rt->participant, {"KneeTorque", std::string(transport::kReliableStream)});
  if (!commands || !states || !torques) return Check(false, "endpoints");
  Check(commands->WaitForMatched(1, std::chrono::seconds(10)) &&
            states->WaitForMatched(1, std::chrono::seconds(10)),
        "the tracker matched");
  AwaitServing(c, "knee_tracker");
  const KneeCommand x = GoodCommand(c, 3);
  const std::uint64_t before = health.Errors();
  (void)commands->Write(x);
  const auto& fit = c.bundle->planning->fits().front();
  int saturated = 0;
  double largest = 0.0;
  for (std::uint64_t tick = 1; tick <= 20; ++tick) {
    (void)states->Write(services::ToSensorState(fit.onset_state, 3, tick,
                                                0.001 * static_cast<double>(tick), x.request_id()));
    const auto t =
        Await(*torques, [&](const KneeTorque& k) { return k.tick() == tick && k.trial_id() == 3; });
    if (!t)
      return Check(false, "envelope " + limit + ": no KneeTorque for tick " + std::to_string(tick));
    saturated += t->saturated();
    largest = std::max(largest, std::abs(t->torque_nm()));
  }
  const bool reported = health.RoseAbove(before);
  if (limit == "torque") {
    Check(reported && saturated > 0 && largest <= torque_max &&
              health.message().find("clamped") != std::string::npos,
          "envelope torque: the recovery's torque clamped to ±" + std::to_string(torque_max) +
              " N·m, flagged, on Health",
          std::to_string(saturated) + " of 20 ticks saturated, largest |τ| " +
              std::to_string(largest) + ", Health '" + health.message() + "'");
  } else {
    const std::string name = limit == "angle" ? "knee angle" : "knee rate";
    Check(reported && health.message().find("outside the safety envelope") != std::string::npos &&
              health.message().find(name) != std::string::npos && saturated == 0,
          "envelope " + limit + ": the recovery command refused naming the " + name +
              " on Health; the knee stays nominal",
          "Health '" + health.message() + "'");
  }
}

// ---- human_prediction: StumbleEvent in; HumanPrediction out ----
void Prediction(Context& c, HealthWatch& health) {
  auto events = transport::Writer<StumbleEvent>::Create(*c.rt->participant);
  auto predictions = transport::Reader<HumanPrediction>::Create(*c.rt->participant);
  if (!events || !predictions) return Check(false, "endpoints");
  Check(events->WaitForMatched(1, std::chrono::seconds(10)), "the predictor matched");
  AwaitServing(c, "human_prediction");
  for (const auto& [what, spoil] :
       std::vector<std::pair<std::string, std::function<void(StumbleEvent&)>>>{
           {"truth_kh NaN", [](StumbleEvent& e) { e.truth_kh(kNaN); }},
           {"truth_kh_hi 4", [](StumbleEvent& e) { e.truth_kh_hi(4.0); }},
           {"truth_kh_lo > truth_kh_hi",
            [](StumbleEvent& e) {
              e.truth_kh_lo(0.9);
              e.truth_kh_hi(0.1);
            }},
       }) {
    StumbleEvent e = GoodEvent(c, ++c.next_id);
    spoil(e);
    const std::uint64_t before = health.Errors();
    (void)events->Write(e);
    const bool reported = health.RoseAbove(before);
    const auto p = Await(
        *predictions, [&](const HumanPrediction& x) { return x.request_id() == e.request_id(); },
        std::chrono::milliseconds(300));
    Check(reported && !p,
          "prediction: StumbleEvent with " + what + " reported on Health, not predicted",
          health.message());
  }
  const int sent = SendGarbage(*c.raw, "StumbleEvent", GoodEvent(c, ++c.next_id), c.rng);
  Check(sent > 0, "prediction: " + std::to_string(sent) + " malformed StumbleEvent payloads sent");
  const StumbleEvent e = GoodEvent(c, ++c.next_id);
  (void)events->Write(e);
  const auto p = Await(*predictions,
                       [&](const HumanPrediction& x) { return x.request_id() == e.request_id(); });
  Check(p.has_value(), "prediction: still predicts a good StumbleEvent after the garbage");
}

// ---- recorder: every topic in, verbatim. Garbage is recorded as it came; keyed topics'
// instance keys are computed from the bytes, which must not crash it.
void Recorder(Context& c) {
  int sent = 0;
  for (const transport::TopicInfo& t : transport::KnownTopics()) {
    PlanResult keyed;
    if (t.topic == "PlanResult")
      sent += SendGarbage(*c.raw, "PlanResult", keyed, c.rng);
    else if (t.topic == "Health")
      sent += SendGarbage(*c.raw, "Health", Health{}, c.rng);
    else if (t.topic == "StumbleEvent")
      sent += SendGarbage(*c.raw, "StumbleEvent", GoodEvent(c, 1), c.rng);
    else if (t.topic == "KneeCommand")
      sent += SendGarbage(*c.raw, "KneeCommand", KneeCommand{}, c.rng);
  }
  Check(sent > 0, "recorder: " + std::to_string(sent) +
                      " malformed payloads sent (keyed and unkeyed topics)");
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{
      "TRIP-RTD bad-input injector: feeds one running service bad messages and checks its answers"};
  services::ServiceOptions options;
  services::AddServiceOptions(app, &options);
  std::string target, envelope;
  double torque_max = 0.0;
  app.add_option("--target", target,
                 "planner_worker | arbiter | knee_tracker | human_prediction | recorder")
      ->required()
      ->check(CLI::IsMember(
          {"planner_worker", "arbiter", "knee_tracker", "human_prediction", "recorder"}));
  app.add_option("--envelope", envelope,
                 "knee_tracker only: it runs with a tight angle, rate or torque limit; check that")
      ->check(CLI::IsMember({"angle", "rate", "torque"}));
  app.add_option("--torque-max", torque_max,
                 "The tracker's --torque-max (with --envelope torque) [N·m]");
  if (std::optional<int> rc = services::ParseArguments(app, argc, argv, "bad_input")) return *rc;
  auto bundle = services::LoadBundle(options);
  if (!bundle) return services::Refuse("bad_input", bundle.error().message);
  auto rt = services::StartService(options, "bad_input");
  if (!rt) return services::Refuse("bad_input", rt.error().message);
  // Raw and typed endpoints of one type may not share a participant.
  auto raw = rt->factory->Create(options.profile, options.domain);
  if (!raw) return services::Refuse("bad_input", raw.error().message);
  auto health_reader = transport::Reader<Health>::Create(*rt->participant);
  if (!health_reader) return services::Refuse("bad_input", health_reader.error().message);
  HealthWatch health(std::move(*health_reader), target);
  Context c{&*rt, &*raw, &*bundle};
  if (target == "planner_worker") Worker(c);
  if (target == "arbiter") Arbiter(c);
  if (target == "knee_tracker" && envelope.empty()) Tracker(c, health);
  if (target == "knee_tracker" && !envelope.empty()) Envelope(c, health, envelope, torque_max);
  if (target == "human_prediction") Prediction(c, health);
  if (target == "recorder") Recorder(c);
  std::printf("bad_input %s: %d failed; stopping\n", target.c_str(), failures);
  std::fflush(stdout);  // a crash while the participants go must not swallow the verdict
  return failures == 0 ? 0 : 1;
}
