#include "recorder_service.h"

#include <condition_variable>
#include <deque>
#include <mutex>
#include <optional>
#include <thread>

#include <spdlog/spdlog.h>

namespace triprtd::services {

namespace {

std::uint64_t UnixNanoseconds() {
  return static_cast<std::uint64_t>(std::chrono::duration_cast<std::chrono::nanoseconds>(
                                        std::chrono::system_clock::now().time_since_epoch())
                                        .count());
}

struct Received {
  std::size_t topic = 0;  // index into State::topics
  transport::RawSample sample;
  std::uint64_t log_time_ns = 0;
};

}  // namespace

Result<std::vector<const transport::TopicInfo*>> SelectTopics(const std::vector<std::string>& patterns) {
  std::vector<const transport::TopicInfo*> selected;
  for (const std::string& pattern : patterns) {
    std::regex re;
    try {
      re = std::regex(pattern, std::regex::ECMAScript);
    } catch (const std::regex_error& error) {
      return Fail("--topics '" + pattern + "': not a regular expression (" + error.what() + ")");
    }
    bool any = false;
    for (const transport::TopicInfo& t : transport::KnownTopics()) {
      if (!std::regex_match(std::string(t.topic), re)) continue;
      any = true;
      if (std::find(selected.begin(), selected.end(), &t) == selected.end()) selected.push_back(&t);
    }
    if (!any) {
      std::string names;
      for (const transport::TopicInfo& t : transport::KnownTopics()) names.append(" ").append(t.topic);
      return Fail("--topics '" + pattern + "' matches none of the system's topics:" + names);
    }
  }
  return selected;
}

struct RecorderService::State {
  std::vector<const transport::TopicInfo*> topics;
  std::vector<RecordedTopic> recorded;
  std::vector<transport::RawReader> readers;
  std::optional<Recording> recording;
  transport::HealthPublisher* health = nullptr;

  std::mutex mutex;
  std::condition_variable arrived;
  std::deque<Received> queue;
  std::atomic<std::uint64_t> received{0};
  // Serialises takes (listener threads of different readers, and the final take in Run), so
  // a topic's samples are queued in the order they were received.
  std::mutex take_mutex;
  bool closing = false;  // under take_mutex: listeners no longer take, Run takes the rest

  // Called by Fast DDS's reception thread of reader `i` (and by Run at the end, `final`):
  // take everything it has now.
  void Drain(std::size_t i, bool final = false) {
    std::lock_guard take_lock(take_mutex);
    if (closing && !final) return;
    std::vector<Received> batch;
    while (std::optional<transport::RawSample> s = readers[i].TakeNext()) {
      batch.push_back({i, std::move(*s), UnixNanoseconds()});
    }
    if (batch.empty()) return;
    {
      std::lock_guard lock(mutex);
      for (Received& r : batch) queue.push_back(std::move(r));
    }
    received += batch.size();
    arrived.notify_one();
  }
};

RecorderService::RecorderService(std::unique_ptr<State> state) : state_(std::move(state)) {}

RecorderService::~RecorderService() {
  // The readers first: no listener callback runs after this.
  if (state_) state_->readers.clear();
}

Result<std::unique_ptr<RecorderService>> RecorderService::Create(const transport::Participant& participant,
                                                                 std::vector<const transport::TopicInfo*> topics,
                                                                 Recording recording,
                                                                 transport::HealthPublisher* health) {
  auto state = std::make_unique<State>();
  state->topics = std::move(topics);
  state->recording.emplace(std::move(recording));
  state->health = health;
  state->readers.reserve(state->topics.size());
  State* raw = state.get();
  for (std::size_t i = 0; i < state->topics.size(); ++i) {
    const transport::TopicInfo& t = *state->topics[i];
    state->recorded.push_back({std::string(t.topic), std::string(t.type_name), std::string(t.qos_profile)});
    // Reserved above, so readers[i] does not move while callbacks may already run.
    auto reader = transport::RawReader::Create(participant, t.topic, [raw, i] { raw->Drain(i); });
    if (!reader) return std::unexpected(reader.error());
    state->readers.push_back(std::move(*reader));
  }
  return std::unique_ptr<RecorderService>(new RecorderService(std::move(state)));
}

Result<void> RecorderService::Run(transport::StopSignal& stop, std::chrono::duration<double> duration) {
  State& s = *state_;
  const auto start = std::chrono::steady_clock::now();
  auto last_report = start;
  std::uint64_t written = 0;
  Result<void> status;
  auto write_all = [&](std::deque<Received>& batch) -> Result<void> {
    for (Received& r : batch) {
      const RecordedTopic& topic = s.recorded[r.topic];
      if (Result<void> ok = s.recording->Write(topic, r.sample.payload, r.log_time_ns,
                                               static_cast<std::uint64_t>(r.sample.source_timestamp_ns));
          !ok) {
        return ok;
      }
      ++written;
    }
    batch.clear();
    return {};
  };
  std::deque<Received> batch;
  while (!stop.stop_requested()) {
    if (duration.count() > 0 && std::chrono::steady_clock::now() - start >= duration) break;
    {
      std::unique_lock lock(s.mutex);
      s.arrived.wait_for(lock, std::chrono::milliseconds(50), [&] { return !s.queue.empty(); });
      batch.swap(s.queue);
    }
    if (status = write_all(batch); !status) break;
    if (std::chrono::steady_clock::now() - last_report > std::chrono::seconds(5)) {
      last_report = std::chrono::steady_clock::now();
      spdlog::info("recorder: {} samples recorded", written);
      if (s.health != nullptr) s.health->SetState(HEALTH_OK, std::to_string(written) + " samples recorded");
    }
  }
  // Whatever the readers still hold, then the queue, then the file is closed.
  {
    std::lock_guard take_lock(s.take_mutex);
    s.closing = true;
  }
  for (std::size_t i = 0; i < s.readers.size(); ++i) s.Drain(i, /*final=*/true);
  {
    std::lock_guard lock(s.mutex);
    batch.insert(batch.end(), std::make_move_iterator(s.queue.begin()), std::make_move_iterator(s.queue.end()));
    s.queue.clear();
  }
  if (status) status = write_all(batch);
  if (!status) {
    if (s.health != nullptr) s.health->ReportError(status.error().message);
    (void)s.recording->Close();
    return status;
  }
  return s.recording->Close();
}

const Recording& RecorderService::recording() const { return *state_->recording; }
std::uint64_t RecorderService::received() const { return state_->received.load(); }

}  // namespace triprtd::services
