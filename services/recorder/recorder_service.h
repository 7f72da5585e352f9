#pragma once
/// The recorder's DDS side: a raw (payload-verbatim) DataReader on every selected topic, keep
/// all and reliable where the topic is. The Run thread takes every sample in batches (each
/// stamped with its DDS reception time, MCAP's log_time) and appends it to the Recording.
/// Nothing is dropped on the way: a full reader history makes the DDS writers retransmit.

#include <chrono>
#include <cstdint>
#include <map>
#include <memory>
#include <regex>
#include <string>
#include <vector>

#include "recording.h"
#include "triprtd/common/result.h"
#include "triprtd/transport/health_publisher.h"
#include "triprtd/transport/participant.h"
#include "triprtd/transport/raw_endpoint.h"
#include "triprtd/transport/stop_signal.h"

namespace triprtd::services {

/// The known topics (transport::KnownTopics) whose names fully match any of `patterns`
/// (ECMAScript regex; a plain name matches itself). Fails naming a pattern that is not a valid
/// regex or that matches no topic.
Result<std::vector<const transport::TopicInfo*>> SelectTopics(
    const std::vector<std::string>& patterns);

/// A recorded topic whose reader must have matched `writers` writers before the recorder says
/// HEALTH_OK: a driver that waits for that (readiness.h) loses no first sample to it.
struct AwaitedWriters {
  std::string topic;
  int writers = 1;
};

/// Parses "StumbleEvent,PlanResult*10" (`*N`: N writers); every topic must be one of `topics`.
/// Errors name the entry.
Result<std::vector<AwaitedWriters>> ParseAwaitedWriters(
    const std::string& text, const std::vector<const transport::TopicInfo*>& topics);

class RecorderService {
 public:
  /// Health says OK once every `await` topic has its writers (or after kInputWait), at once
  /// without any.
  static Result<std::unique_ptr<RecorderService>> Create(
      const transport::Participant& participant, std::vector<const transport::TopicInfo*> topics,
      Recording recording, transport::HealthPublisher* health,
      std::vector<AwaitedWriters> await = {});
  ~RecorderService();

  /// Records until `stop` is requested, or `duration` has passed (if > 0), taking what the
  /// readers hold every `batch_period`; then takes what is left and closes the recording.
  Result<void> Run(transport::StopSignal& stop, std::chrono::duration<double> duration,
                   std::chrono::milliseconds batch_period = std::chrono::milliseconds(5));

  const Recording& recording() const;
  std::uint64_t received() const;

  struct State;

 private:
  explicit RecorderService(std::unique_ptr<State> state);
  std::unique_ptr<State> state_;
};

}  // namespace triprtd::services
