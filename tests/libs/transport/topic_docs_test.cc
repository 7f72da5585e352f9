// idl/README.md's topic table against the code's topic list (KnownTopics): every topic the
// system has is documented once, with the QoS profile and keyedness the endpoints really use.
#include <fstream>
#include <map>
#include <sstream>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "triprtd/transport/raw_endpoint.h"

namespace triprtd::transport {
namespace {

struct DocumentedTopic {
  std::string qos_profile;  // the first `…` of the QoS column
  bool keyed = false;       // the key column is not "—"
};

// The rows of the "| topic | writer → readers | QoS profile | key | …" table.
std::map<std::string, DocumentedTopic> TopicTable(const std::string& path) {
  std::ifstream in(path);
  EXPECT_TRUE(in) << "cannot read " << path;
  std::map<std::string, DocumentedTopic> rows;
  std::string line;
  bool in_table = false;
  while (std::getline(in, line)) {
    if (line.rfind("| topic | writer", 0) == 0) {
      in_table = true;
      continue;
    }
    if (!in_table) continue;
    if (line.rfind("|---", 0) == 0) continue;
    if (line.rfind("|", 0) != 0) break;  // the table ends
    std::vector<std::string> cells;
    std::stringstream row(line.substr(1));
    for (std::string cell; std::getline(row, cell, '|');) {
      const auto first = cell.find_first_not_of(' '), last = cell.find_last_not_of(' ');
      cells.push_back(first == std::string::npos ? "" : cell.substr(first, last - first + 1));
    }
    if (cells.size() < 4) {
      ADD_FAILURE() << path << ": a table row with " << cells.size() << " cells: " << line;
      continue;
    }
    DocumentedTopic t;
    const auto open = cells[2].find('`'), close = cells[2].find('`', open + 1);
    if (open != std::string::npos && close != std::string::npos)
      t.qos_profile = cells[2].substr(open + 1, close - open - 1);
    t.keyed = cells[3] != "—";
    EXPECT_FALSE(rows.contains(cells[0])) << path << ": " << cells[0] << " documented twice";
    rows[cells[0]] = t;
  }
  return rows;
}

TEST(TransportTopicDocsTest, TheIdlReadmesTopicTableIsTheCodesTopicList) {
  const std::string path = std::string(TRIPRTD_TEST_SOURCE_DIR) + "/idl/README.md";
  std::map<std::string, DocumentedTopic> documented = TopicTable(path);
  for (const TopicInfo& t : KnownTopics()) {
    const std::string name(t.topic);
    const auto it = documented.find(name);
    if (it == documented.end()) {
      ADD_FAILURE() << path << ": topic " << name << " is not in the topic table";
      continue;
    }
    EXPECT_EQ(it->second.qos_profile, t.qos_profile) << path << ": " << name << "'s QoS profile";
    EXPECT_EQ(it->second.keyed, t.keyed) << path << ": " << name << "'s key column";
    documented.erase(it);
  }
  for (const auto& [name, row] : documented)
    ADD_FAILURE() << path << ": " << name << " is documented but no topic";
}

}  // namespace
}  // namespace triprtd::transport
