#include "recorded_messages.h"

#include <algorithm>
#include <limits>
#include <map>
#include <regex>

namespace triprtd::replay {

Result<RecordedMessages> LoadRecordedMessages(const std::vector<std::filesystem::path>& files,
                                              const Selection& selection) {
  std::vector<std::regex> patterns;
  for (const std::string& p : selection.topic_patterns) {
    try {
      patterns.emplace_back(p, std::regex::ECMAScript);
    } catch (const std::regex_error& error) {
      return Fail("--topics '" + p + "': not a regular expression (" + error.what() + ")");
    }
  }
  const auto selected = [&](const std::string& topic) {
    if (patterns.empty()) return true;
    return std::any_of(patterns.begin(), patterns.end(),
                       [&](const std::regex& re) { return std::regex_match(topic, re); });
  };
  if (files.empty()) return Fail("no recording given");
  RecordedMessages out;
  std::map<std::string, int> topic_index;
  bool any_message = false;
  for (const auto& file : files) {
    auto reader = mcap::Reader::Open(file);
    if (!reader) return std::unexpected(reader.error());
    Result<void> read =
        reader->ForEachMessage([&](const mcap::Channel& channel, const mcap::Schema* schema,
                                   const mcap::Message& message) {
          if (!any_message || message.log_time_ns < out.first_log_time_ns)
            out.first_log_time_ns = message.log_time_ns;
          any_message = true;
          if (!selected(channel.topic)) return true;
          auto [it, added] =
              topic_index.try_emplace(channel.topic, static_cast<int>(out.topics.size()));
          if (added) {
            const auto keyed = channel.metadata.find("dds_keyed");
            out.topics.push_back({channel.topic, schema != nullptr ? schema->name : "",
                                  keyed != channel.metadata.end() && keyed->second == "true"});
          }
          out.messages.push_back(
              {it->second, message.log_time_ns, message.publish_time_ns, message.data});
          return true;
        });
    if (!read) return std::unexpected(read.error());
    auto info = reader->ReadInfo();
    if (!info) return std::unexpected(info.error());
    for (const mcap::Channel& c : info->channels) {
      if (selected(c.topic) && c.message_encoding != "cdr") {
        return Fail(file.string() + ": channel '" + c.topic + "' has message encoding '" +
                    c.message_encoding + "', replay publishes only 'cdr'");
      }
    }
  }
  const auto start_ns =
      out.first_log_time_ns + static_cast<std::uint64_t>(std::max(0.0, selection.start_s) * 1e9);
  const auto end_ns = selection.duration_s > 0
                          ? start_ns + static_cast<std::uint64_t>(selection.duration_s * 1e9)
                          : std::numeric_limits<std::uint64_t>::max();
  std::erase_if(out.messages, [&](const RecordedMessage& m) {
    return m.log_time_ns < start_ns || m.log_time_ns >= end_ns;
  });
  std::stable_sort(out.messages.begin(), out.messages.end(),
                   [](const RecordedMessage& a, const RecordedMessage& b) {
                     return a.log_time_ns < b.log_time_ns;
                   });
  if (out.messages.empty()) {
    std::string which = "any topic";
    if (!selection.topic_patterns.empty()) {
      which = "topics matching";
      for (const std::string& p : selection.topic_patterns) which += " '" + p + "'";
    }
    return Fail("the recording has no messages on " + which +
                (selection.start_s > 0
                     ? " after --start " + std::to_string(selection.start_s) + " s"
                     : ""));
  }
  return out;
}

double DueSeconds(const RecordedMessages& recording, const RecordedMessage& m, double rate) {
  const std::uint64_t first = recording.messages.front().log_time_ns;
  return static_cast<double>(m.log_time_ns - first) * 1e-9 / rate;
}

std::vector<TopicComparison> ComparePayloads(const RecordedMessages& a, const RecordedMessages& b) {
  using Payloads = std::vector<const std::vector<std::uint8_t>*>;
  struct Side {
    std::map<std::string, Payloads> payloads;
    std::map<std::string, bool> keyed;
  };
  const auto by_topic = [](const RecordedMessages& r) {
    Side out;
    for (const RecordedMessage& m : r.messages) {
      const RecordedTopic& t = r.topics[static_cast<std::size_t>(m.topic)];
      out.payloads[t.name].push_back(&m.payload);
      out.keyed[t.name] = t.keyed;
    }
    return out;
  };
  Side sa = by_topic(a);
  Side sb = by_topic(b);
  std::map<std::string, bool> names;
  for (const auto& [t, k] : sa.keyed) names[t] = k;
  for (const auto& [t, k] : sb.keyed) names[t] = names[t] || k;
  // Any total order will do for the multisets; by size, then bytes (std::vector's own
  // operator< trips a false -Wstringop-overread in g++ 12).
  const auto less = [](const std::vector<std::uint8_t>* x, const std::vector<std::uint8_t>* y) {
    if (x->size() != y->size()) return x->size() < y->size();
    for (std::size_t i = 0; i < x->size(); ++i) {
      if ((*x)[i] != (*y)[i]) return (*x)[i] < (*y)[i];
    }
    return false;
  };
  const auto same = [](const std::vector<std::uint8_t>* x, const std::vector<std::uint8_t>* y) {
    return *x == *y;
  };
  std::vector<TopicComparison> out;
  for (const auto& [topic, keyed] : names) {
    Payloads& va = sa.payloads[topic];
    Payloads& vb = sb.payloads[topic];
    if (keyed) {
      std::sort(va.begin(), va.end(), less);
      std::sort(vb.begin(), vb.end(), less);
    }
    const auto [ia, ib] = std::mismatch(va.begin(), va.end(), vb.begin(), vb.end(), same);
    out.push_back({topic, keyed, va.size(), vb.size(), ia == va.end() && ib == vb.end(),
                   static_cast<std::size_t>(ia - va.begin())});
  }
  return out;
}

}  // namespace triprtd::replay
