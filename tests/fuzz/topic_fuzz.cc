// libFuzzer entry point for what a service does with one DDS sample off the wire (one target per
// topic, chosen by TRIPRTD_FUZZ_TOPIC): the TopicDataType the DataReaders use
// (transport::CheckedTopicDataType over fastddsgen's PubSubType; CDR bytes, encapsulation header
// first), then the consumer's wire conversion and validation (services/*/wire.cc and the online
// cores the services call next) on the fixture bundle. Any bytes must give a refused sample, a
// rejection with a reason or a result; never a crash, hang, abort or sanitizer report. A decoded
// sample must also re-encode to bytes that decode to the same encoding (what the recorder and
// replay rely on). Seeds: fuzz_seeds writes sample messages of every topic.
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <limits>
#include <memory>
#include <vector>

#include <fastdds/rtps/common/SerializedPayload.h>

#include "arbiter/wire.h"
#include "common/wire_state.h"
#include "fuzz_support.h"
#include "fuzz_topics.h"
#include "human_prediction/wire.h"
#include "knee_tracker/knee_wire.h"
#include "planner_worker/wire.h"
#include "triprtd/gait/gait_io.h"
#include "triprtd/online/arbiter_core.h"
#include "triprtd/online/predictor.h"
#include "triprtd/online/worker_core.h"
#include "triprtd/stumble/stumble_io.h"
#include "triprtd/targetset/target_set_io.h"

namespace triprtd::fuzz {
namespace {

using eprosima::fastrtps::rtps::SerializedPayload_t;

// Encodes `sample`; false if the type refuses it.
template <typename T>
bool Encode(eprosima::fastdds::dds::TopicDataType& type, T& sample,
            std::vector<std::uint8_t>* bytes) {
  SerializedPayload_t payload(type.getSerializedSizeProvider(&sample)());
  if (!type.serialize(&sample, &payload)) return false;
  bytes->assign(payload.data, payload.data + payload.length);
  return true;
}

// Decodes `bytes` as the DataReader would; false for a refused sample.
template <typename T>
bool Decode(eprosima::fastdds::dds::TopicDataType& type, const std::uint8_t* data, std::size_t size,
            T* sample) {
  SerializedPayload_t payload(static_cast<std::uint32_t>(size));
  if (size > 0) std::memcpy(payload.data, data, size);
  payload.length = static_cast<std::uint32_t>(size);
  if (!type.deserialize(&payload, sample)) return false;
  if (type.m_isGetKeyDefined) {
    eprosima::fastrtps::rtps::InstanceHandle_t handle;
    (void)type.getKey(sample, &handle, false);
  }
  return true;
}

// Decode, then re-encode: encode(decode(encode(x))) == encode(x).
template <typename T>
bool DecodeChecked(const std::uint8_t* data, std::size_t size, T* sample) {
  const std::unique_ptr<eprosima::fastdds::dds::TopicDataType> type = ReaderType<T>();
  if (!Decode(*type, data, size, sample)) return false;
  std::vector<std::uint8_t> once, twice;
  if (!Encode(*type, *sample, &once)) __builtin_trap();  // a decoded sample must encode
  T again;
  if (!Decode(*type, once.data(), once.size(), &again) || !Encode(*type, again, &twice) ||
      once != twice) {
    __builtin_trap();
  }
  return true;
}

// Each target uses some of these ([[maybe_unused]] for the others).

// The fixture bundle the knee tracker and planner workers run on (as the service tests build it).
const services::Bundle& FixtureBundle() {
  static const services::Bundle* bundle = [] {
    auto* b = new services::Bundle;
    const std::filesystem::path src = SourceDir();
    Result<config::OfflineConfig> config =
        config::LoadOfflineConfig(src / "deploy/config/offline.yaml");
    Result<std::vector<stumble::StepLengthFit>> fits =
        stumble::LoadFits(src / "tests/fixtures/fits_rabbit.json");
    Result<std::vector<targetset::TargetSet>> sets =
        targetset::LoadTargetSets(src / "tests/fixtures/targetsets_rabbit.json");
    Result<std::vector<gait::Gait>> gaits =
        gait::LoadGaitLibrary(src / "tests/fixtures/gait_0439.json");
    if (!config || !fits || !sets || !gaits) {
      std::fprintf(stderr, "topic fuzz: fixtures not readable under %s (set TRIPRTD_SOURCE_DIR)\n",
                   src.c_str());
      std::abort();
    }
    b->config = *config;
    b->planning = std::make_unique<online::PlanningContext>(
        online::PlanningContext::FromParts(biped::RabbitParams(), *fits, *sets));
    for (std::size_t i = 0; i < b->planning->fits().size(); ++i) b->gaits.push_back(gaits->front());
    return b;
  }();
  return *bundle;
}

// A well-formed event and prediction to pair a fuzzed sample of the other kind with.
[[maybe_unused]] StumbleEvent FixtureEvent() {
  const stumble::StepLengthFit& fit = FixtureBundle().planning->fits().at(5);
  biped::BipedState x;
  x.q = fit.onset_state.q;
  x.qd = fit.onset_state.qd;
  return services::ToStumbleEvent(x, 1, 7, 5, 1.0, 0.4, 0.5, 0.45);
}

[[maybe_unused]] HumanPrediction FixturePrediction() {
  HumanPrediction p;
  p.request_id(7);
  p.trial_id(1);
  p.kh_lo(0.4);
  p.kh_hi(0.5);
  p.predictor("oracle");
  return p;
}

[[maybe_unused]] online::PlanResultData Plan(const online::PlanRequestData& request, int worker) {
  const online::WorkerCore core(*FixtureBundle().planning, worker,
                                reach::UniformSubinterval(worker, 10));
  return core.Handle(request);
}

[[maybe_unused]] online::KneeTrackerCore& Tracker() {
  static online::KneeTrackerCore* core =
      new online::KneeTrackerCore(services::knee_wire::StepsOf(FixtureBundle()));
  return *core;
}

// The arbiter's round for one worker result: open, screen, decide, command.
[[maybe_unused]] void Arbitrate(const online::PlanResultData& result) {
  online::ArbiterCore core(10, 0.075);
  core.Begin(result.request_id == 0 ? 1 : result.request_id, 1, 0.0);
  (void)core.Offer(result, 0.01);
  const online::Decision decision = core.Decide(0.02);
  (void)services::arbiter::CommandFor(decision, FixtureEvent(), FixturePrediction());
}

}  // namespace
}  // namespace triprtd::fuzz

extern "C" int LLVMFuzzerInitialize(int*, char***) {
  (void)triprtd::fuzz::FixtureBundle();
  return 0;
}

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  using namespace triprtd;
  using namespace triprtd::fuzz;
#if TRIPRTD_FUZZ_TOPIC == 1  // SensorState: knee tracker (torque every tick)
  SensorState s;
  if (!DecodeChecked(data, size, &s)) return 0;
  (void)services::ToBipedState(s);
  (void)services::knee_wire::ToWire(Tracker().Torque(services::knee_wire::FromWire(s)));
#elif TRIPRTD_FUZZ_TOPIC == 2  // StumbleEvent: arbiter (starts a round), human prediction
  StumbleEvent e;
  if (!DecodeChecked(data, size, &e)) return 0;
  const online::TrialTruth truth = services::human_prediction::TruthFromWire(e);
  const online::OraclePredictor oracle;
  const online::NoisyPredictor noisy(0.2, 0.1, 42);
  for (const online::HumanPredictor* predictor :
       {static_cast<const online::HumanPredictor*>(&oracle),
        static_cast<const online::HumanPredictor*>(&noisy)}) {
    if (auto p = predictor->Predict(e.request_id(), e.trial_id(), truth)) {
      (void)services::human_prediction::ToWire(*p);
    }
  }
  if (services::Malformation(e).empty()) {
    const PlanRequest r = services::MakePlanRequest(e, FixturePrediction(), {});
    (void)Plan(services::planner_worker::FromWire(r), 4);
  }
#elif TRIPRTD_FUZZ_TOPIC == 3  // TrialOutcome: recorded, reported
  TrialOutcome o;
  (void)DecodeChecked(data, size, &o);
#elif TRIPRTD_FUZZ_TOPIC == 4  // HumanPrediction: arbiter
  HumanPrediction p;
  if (!DecodeChecked(data, size, &p)) return 0;
  if (services::Malformation(p).empty()) {
    online::Decision fallback;
    fallback.request_id = p.request_id();
    fallback.reason = "no results";
    (void)services::arbiter::CommandFor(fallback, FixtureEvent(), p);
  }
#elif TRIPRTD_FUZZ_TOPIC == 5  // PlanRequest: planner worker (plans it, answers)
  PlanRequest r;
  if (!DecodeChecked(data, size, &r)) return 0;
  const online::PlanRequestData request = services::planner_worker::FromWire(r);
  const online::PlanResultData result = Plan(request, static_cast<int>(r.trial_id() % 10));
  PlanResult w = services::planner_worker::ToWire(result, request.solver);
  std::vector<std::uint8_t> bytes;
  if (!Encode(*ReaderType<PlanResult>(), w, &bytes)) __builtin_trap();  // the answer must encode
#elif TRIPRTD_FUZZ_TOPIC == 6  // PlanResult: arbiter
  PlanResult w;
  if (!DecodeChecked(data, size, &w)) return 0;
  Arbitrate(services::arbiter::FromWire(w));
#elif TRIPRTD_FUZZ_TOPIC == 7  // KneeCommand: knee tracker
  KneeCommand c;
  if (!DecodeChecked(data, size, &c)) return 0;
  (void)Tracker().Accept(services::knee_wire::FromWire(c));
  SensorState s = services::ToSensorState(biped::BipedState{}, c.trial_id(), c.valid_from_tick(),
                                          0.01, c.request_id());
  const StumbleEvent e = FixtureEvent();
  s.q_rad(e.q0_rad());
  s.qd_rad_s(e.qd0_rad_s());
  (void)services::knee_wire::ToWire(Tracker().Torque(services::knee_wire::FromWire(s)));
#elif TRIPRTD_FUZZ_TOPIC == 8  // KneeTorque: simulator
  KneeTorque t;
  (void)DecodeChecked(data, size, &t);
#elif TRIPRTD_FUZZ_TOPIC == 9  // Health: recorder, launcher status
  Health h;
  (void)DecodeChecked(data, size, &h);
#else
#error "TRIPRTD_FUZZ_TOPIC must name a topic (1..9)"
#endif
  return 0;
}
