#include "triprtd/transport/data_wait.h"

#include <fastdds/dds/core/condition/StatusCondition.hpp>
#include <fastdds/dds/core/condition/WaitSet.hpp>
#include <fastdds/dds/core/status/StatusMask.hpp>
#include <fastdds/dds/subscriber/DataReader.hpp>
#include <fastdds/dds/topic/TopicDescription.hpp>

#include "endpoint_internal.h"
#include "triprtd/common/check.h"

namespace triprtd::transport {

namespace dds = eprosima::fastdds::dds;

struct DataWait::State {
  std::vector<dds::DataReader*> readers;
  dds::WaitSet wait_set;
};

DataWait::DataWait(const std::vector<dds::DataReader*>& readers)
    : state_(std::make_unique<State>()) {
  state_->readers = readers;
  for (dds::DataReader* r : readers) {
    TRIPRTD_THROW_UNLESS(r != nullptr, "DataWait: a reader is null");
    dds::StatusCondition& condition = r->get_statuscondition();
    condition.set_enabled_statuses(dds::StatusMask::data_available());
    TRIPRTD_THROW_UNLESS(
        state_->wait_set.attach_condition(condition) == ReturnCode_t::RETCODE_OK,
        "DataWait: cannot attach the reader of " << r->get_topicdescription()->get_name());
  }
}

DataWait::~DataWait() {
  if (!state_) return;
  for (dds::DataReader* r : state_->readers) {
    (void)state_->wait_set.detach_condition(r->get_statuscondition());
  }
}

DataWait::DataWait(DataWait&&) noexcept = default;
DataWait& DataWait::operator=(DataWait&&) noexcept = default;

bool DataWait::Wait(std::chrono::nanoseconds timeout) {
  // DATA_AVAILABLE is reset by a take; a sample left behind would not wake the wait set.
  for (dds::DataReader* r : state_->readers) {
    if (r->get_unread_count() > 0) return true;
  }
  dds::ConditionSeq active;
  if (state_->wait_set.wait(active, internal::ToDuration(timeout)) != ReturnCode_t::RETCODE_OK) {
    return false;
  }
  for (dds::DataReader* r : state_->readers) {
    if (r->get_unread_count() > 0) return true;
  }
  return false;
}

}  // namespace triprtd::transport
