#include "recorder_service.h"

#include <algorithm>
#include <optional>

#include <spdlog/spdlog.h>

#include "readiness.h"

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

Result<std::vector<const transport::TopicInfo*>> SelectTopics(
    const std::vector<std::string>& patterns) {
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
      for (const transport::TopicInfo& t : transport::KnownTopics())
        names.append(" ").append(t.topic);
      return Fail(std::string("--topics '")
                      .append(pattern)
                      .append("' matches none of the system's topics:")
                      .append(names));
    }
  }
  return selected;
}

Result<std::vector<AwaitedWriters>> ParseAwaitedWriters(
    const std::string& text, const std::vector<const transport::TopicInfo*>& topics) {
  Result<std::vector<HealthyNeed>> parsed = ParseHealthyNeeds(text);
  if (!parsed) return std::unexpected(parsed.error());
  std::vector<AwaitedWriters> out;
  for (const HealthyNeed& need : *parsed) {
    const bool recorded =
        std::any_of(topics.begin(), topics.end(),
                    [&](const transport::TopicInfo* t) { return t->topic == need.service; });
    if (!recorded)
      return Fail("'" + need.service + "' is not one of the recorded topics (--topics)");
    out.push_back({need.service, need.count});
  }
  return out;
}

struct RecorderService::State {
  std::vector<const transport::TopicInfo*> topics;
  std::vector<AwaitedWriters> await;
  std::vector<RecordedTopic> recorded;
  std::vector<transport::RawReader> readers;
  std::unique_ptr<Recording> recording;  // set by Create
  transport::HealthPublisher* health = nullptr;
  std::uint64_t received = 0;

  std::vector<std::uint64_t> last_log_time;  // per reader

  // Everything the readers hold now. log_time is the DDS reception time, made non-decreasing
  // per topic in the order the reader delivers (a sample recovered by a retransmission was
  // received later than its successors but is delivered before them), and the batch is
  // merged across topics by it. Within a topic the file order is then the delivery order;
  // across the instances of a keyed topic DDS defines none (a reader hands samples out
  // instance by instance).
  void TakeAll(std::vector<Received>* batch) {
    last_log_time.resize(readers.size(), 0);
    std::vector<transport::RawSample> taken;
    for (std::size_t i = 0; i < readers.size(); ++i) {
      taken.clear();
      readers[i].TakeAll(&taken);
      for (transport::RawSample& sample : taken) {
        const std::int64_t received_ns = sample.reception_timestamp_ns;
        const std::uint64_t t =
            received_ns > 0 ? static_cast<std::uint64_t>(received_ns) : UnixNanoseconds();
        last_log_time[i] = std::max(last_log_time[i], t);
        batch->push_back({i, std::move(sample), last_log_time[i]});
      }
    }
    std::stable_sort(batch->begin(), batch->end(), [](const Received& a, const Received& b) {
      return a.log_time_ns < b.log_time_ns;
    });
    received += batch->size();
  }
};

RecorderService::RecorderService(std::unique_ptr<State> state) : state_(std::move(state)) {}

RecorderService::~RecorderService() {
  // Stop receiving (readers unmatched at once) before the recording is closed.
  if (state_) state_->readers.clear();
}

Result<std::unique_ptr<RecorderService>> RecorderService::Create(
    const transport::Participant& participant, std::vector<const transport::TopicInfo*> topics,
    Recording recording, transport::HealthPublisher* health, std::vector<AwaitedWriters> await) {
  auto state = std::make_unique<State>();
  state->topics = std::move(topics);
  state->await = std::move(await);
  state->recording = std::make_unique<Recording>(std::move(recording));
  state->health = health;
  state->readers.reserve(state->topics.size());
  for (std::size_t i = 0; i < state->topics.size(); ++i) {
    const transport::TopicInfo& t = *state->topics[i];
    state->recorded.push_back(
        {std::string(t.topic), std::string(t.type_name), std::string(t.qos_profile), t.keyed});
    auto reader = transport::RawReader::Create(participant, t.topic);
    if (!reader) return std::unexpected(reader.error());
    state->readers.push_back(std::move(*reader));
  }
  return std::unique_ptr<RecorderService>(new RecorderService(std::move(state)));
}

Result<void> RecorderService::Run(transport::StopSignal& stop,
                                  std::chrono::duration<double> duration,
                                  std::chrono::milliseconds batch_period) {
  State& s = *state_;
  const auto start = std::chrono::steady_clock::now();
  auto last_report = start;
  std::uint64_t written = 0;
  Result<void> status;
  auto write_all = [&](std::vector<Received>& batch) -> Result<void> {
    for (Received& r : batch) {
      const RecordedTopic& topic = s.recorded[r.topic];
      if (Result<void> ok =
              s.recording->Write(topic, r.sample.payload, r.log_time_ns,
                                 static_cast<std::uint64_t>(r.sample.source_timestamp_ns));
          !ok) {
        return ok;
      }
      ++written;
    }
    batch.clear();
    return {};
  };
  std::vector<InputGate::Input> inputs;
  for (const AwaitedWriters& a : s.await) {
    for (std::size_t i = 0; i < s.topics.size(); ++i) {
      if (s.topics[i]->topic != a.topic) continue;
      const transport::RawReader* reader = &s.readers[i];
      inputs.push_back({a.topic, [reader] { return reader->matched(); }, a.writers});
    }
  }
  InputGate gate("recorder", std::move(inputs), kInputWait, "recording");
  const auto announce_when_ready = [&] {
    if (gate.Opens()) AnnounceReady(s.health, "recording");
  };
  announce_when_ready();
  std::vector<Received> batch;
  while (!stop.stop_requested()) {
    announce_when_ready();
    if (duration.count() > 0 && std::chrono::steady_clock::now() - start >= duration) break;
    // Taken in batches, not per sample: waking for every lockstep tick cost the recorder
    // ~60 µs of CPU per sample; the readers keep everything meanwhile (keep all).
    if (stop.WaitFor(batch_period)) break;
    s.TakeAll(&batch);
    if (status = write_all(batch); !status) break;
    if (std::chrono::steady_clock::now() - last_report > std::chrono::seconds(5)) {
      last_report = std::chrono::steady_clock::now();
      spdlog::info("recorder: {} samples recorded", written);
      if (gate.open()) AnnounceReady(s.health, std::to_string(written) + " samples recorded");
    }
  }
  // What the readers still hold, then the file is closed.
  if (status) {
    s.TakeAll(&batch);
    status = write_all(batch);
  }
  if (!status) {
    if (s.health != nullptr) s.health->ReportError(status.error().message);
    (void)s.recording->Close();
    return status;
  }
  return s.recording->Close();
}

const Recording& RecorderService::recording() const { return *state_->recording; }
std::uint64_t RecorderService::received() const { return state_->received; }

}  // namespace triprtd::services
