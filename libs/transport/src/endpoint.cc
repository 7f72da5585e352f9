#include "triprtd/transport/endpoint.h"

#include <atomic>
#include <condition_variable>
#include <mutex>

#include <fastdds/dds/publisher/DataWriter.hpp>
#include <fastdds/dds/publisher/DataWriterListener.hpp>
#include <fastdds/dds/subscriber/DataReader.hpp>
#include <fastdds/dds/subscriber/DataReaderListener.hpp>
#include <fastdds/dds/subscriber/SampleInfo.hpp>

#include "endpoint_internal.h"
#include "participant_internal.h"

namespace triprtd::transport::internal {

namespace dds = eprosima::fastdds::dds;
using eprosima::fastrtps::types::ReturnCode_t;

// ---- WriterCore ----

struct WriterCore::State final : dds::DataWriterListener {
  std::shared_ptr<ParticipantCore> participant;
  std::string topic_name;
  dds::Topic* topic = nullptr;
  dds::Publisher* publisher = nullptr;
  dds::DataWriter* writer = nullptr;
  MatchedCount matched;
  std::atomic<std::uint64_t> written{0};

  void on_publication_matched(dds::DataWriter* /*writer*/,
                              const dds::PublicationMatchedStatus& info) override {
    matched.Set(info.current_count);
  }

  ~State() override {
    // The writer first: after delete_datawriter no callback runs on this listener.
    if (writer != nullptr) publisher->delete_datawriter(writer);
    if (topic != nullptr) participant->ReleaseTopic(topic);
  }
};

WriterCore::WriterCore(std::unique_ptr<State> state) : state_(std::move(state)) {}
WriterCore::~WriterCore() = default;

Result<std::unique_ptr<WriterCore>> WriterCore::Create(const Participant& participant,
                                                       std::unique_ptr<dds::TopicDataType> type,
                                                       const std::string& topic,
                                                       const std::string& qos_profile) {
  auto state = std::make_unique<State>();
  state->participant = participant.core();
  state->topic_name = topic;
  auto publisher = state->participant->publisher();
  if (!publisher) return std::unexpected(publisher.error());
  state->publisher = *publisher;
  dds::DataWriterQos qos;
  if (state->publisher->get_datawriter_qos_from_profile(qos_profile, qos) !=
      ReturnCode_t::RETCODE_OK) {
    return Fail("DDS topic '" + topic + "': data_writer profile '" + qos_profile +
                "' not found in " + state->participant->files());
  }
  auto acquired = state->participant->AcquireTopic(topic, std::move(type));
  if (!acquired) return std::unexpected(acquired.error());
  state->topic = *acquired;
  state->writer = state->publisher->create_datawriter_with_profile(
      state->topic, qos_profile, state.get(), dds::StatusMask::publication_matched());
  if (state->writer == nullptr) {
    return Fail("DDS topic '" + topic + "': could not create a DataWriter with profile '" +
                qos_profile + "' (inconsistent QoS? Fast DDS's log says why)");
  }
  return std::unique_ptr<WriterCore>(new WriterCore(std::move(state)));
}

Result<void> WriterCore::Write(const void* sample) {
  // DataWriter::write takes void* but only reads the sample.
  if (!state_->writer->write(const_cast<void*>(sample))) {
    return Fail("DDS topic '" + state_->topic_name + "': write failed");
  }
  ++state_->written;
  return {};
}

std::uint64_t WriterCore::written() const { return state_->written.load(); }

int WriterCore::matched() const { return state_->matched.Get(); }
bool WriterCore::WaitForMatched(int n, std::chrono::nanoseconds timeout) const {
  return state_->matched.WaitFor(n, timeout);
}
bool WriterCore::WaitForAcknowledgments(std::chrono::nanoseconds timeout) const {
  return state_->writer->wait_for_acknowledgments(ToDuration(timeout)) == ReturnCode_t::RETCODE_OK;
}
const std::string& WriterCore::topic() const { return state_->topic_name; }
dds::DataWriter* WriterCore::get() const { return state_->writer; }

// ---- ReaderCore ----

struct ReaderCore::State final : dds::DataReaderListener {
  std::shared_ptr<ParticipantCore> participant;
  std::string topic_name;
  dds::Topic* topic = nullptr;
  dds::Subscriber* subscriber = nullptr;
  dds::DataReader* reader = nullptr;
  MatchedCount matched;
  std::atomic<std::uint64_t> taken{0};

  void on_subscription_matched(dds::DataReader* /*reader*/,
                               const dds::SubscriptionMatchedStatus& info) override {
    matched.Set(info.current_count);
  }

  ~State() override {
    if (reader != nullptr) subscriber->delete_datareader(reader);
    if (topic != nullptr) participant->ReleaseTopic(topic);
  }
};

ReaderCore::ReaderCore(std::unique_ptr<State> state) : state_(std::move(state)) {}
ReaderCore::~ReaderCore() = default;

Result<std::unique_ptr<ReaderCore>> ReaderCore::Create(const Participant& participant,
                                                       std::unique_ptr<dds::TopicDataType> type,
                                                       const std::string& topic,
                                                       const std::string& qos_profile) {
  auto state = std::make_unique<State>();
  state->participant = participant.core();
  state->topic_name = topic;
  auto subscriber = state->participant->subscriber();
  if (!subscriber) return std::unexpected(subscriber.error());
  state->subscriber = *subscriber;
  dds::DataReaderQos qos;
  if (state->subscriber->get_datareader_qos_from_profile(qos_profile, qos) !=
      ReturnCode_t::RETCODE_OK) {
    return Fail("DDS topic '" + topic + "': data_reader profile '" + qos_profile +
                "' not found in " + state->participant->files());
  }
  auto acquired = state->participant->AcquireTopic(topic, std::move(type));
  if (!acquired) return std::unexpected(acquired.error());
  state->topic = *acquired;
  // Only the matched status: data arrival is waited for with wait_for_unread_message.
  state->reader = state->subscriber->create_datareader_with_profile(
      state->topic, qos_profile, state.get(), dds::StatusMask::subscription_matched());
  if (state->reader == nullptr) {
    return Fail("DDS topic '" + topic + "': could not create a DataReader with profile '" +
                qos_profile + "' (inconsistent QoS? Fast DDS's log says why)");
  }
  return std::unique_ptr<ReaderCore>(new ReaderCore(std::move(state)));
}

bool ReaderCore::TakeNext(void* sample) {
  dds::SampleInfo info;
  while (state_->reader->take_next_sample(sample, &info) == ReturnCode_t::RETCODE_OK) {
    if (info.valid_data) {
      ++state_->taken;
      return true;
    }
    // else a disposal or unregistration: no data to hand out
  }
  return false;
}

std::uint64_t ReaderCore::taken() const { return state_->taken.load(); }

bool ReaderCore::WaitForData(std::chrono::nanoseconds timeout) {
  return state_->reader->wait_for_unread_message(ToDuration(timeout));
}

int ReaderCore::matched() const { return state_->matched.Get(); }
bool ReaderCore::WaitForMatched(int n, std::chrono::nanoseconds timeout) const {
  return state_->matched.WaitFor(n, timeout);
}
const std::string& ReaderCore::topic() const { return state_->topic_name; }
dds::DataReader* ReaderCore::get() const { return state_->reader; }

}  // namespace triprtd::transport::internal
