// The replay tests' oracle: decodes two recordings' planning topics with fastddsgen's types and
// compares what was decided, leaving out what legitimately differs between runs (the workers'
// phase timings). PlanResult per (request, worker): status, solver, k_p*, cost, margin, K̄p and
// the exact feasible set; KneeCommand and PlanRequest: every field.
// Usage: compare_decisions EXPECTED.mcap ACTUAL.mcap TOPIC...   (exit 0: the same, 1: differ)
#include <cstdio>
#include <map>
#include <string>
#include <tuple>
#include <vector>

#include <fastcdr/Cdr.h>
#include <fastcdr/FastBuffer.h>

#include "triprtd/idl/control.h"
#include "triprtd/idl/planning.h"
#include "triprtd/mcap/mcap.h"

namespace {

using namespace triprtd;

template <typename T>
bool Decode(const std::vector<std::uint8_t>& payload, T* out) {
  if (payload.size() < 4) return false;
  // Skip the 4-byte encapsulation header; its second byte says the endianness.
  eprosima::fastcdr::FastBuffer buffer(
      reinterpret_cast<char*>(const_cast<std::uint8_t*>(payload.data())) + 4, payload.size() - 4);
  eprosima::fastcdr::Cdr cdr(buffer,
                             payload[1] == 1 ? eprosima::fastcdr::Cdr::LITTLE_ENDIANNESS
                                             : eprosima::fastcdr::Cdr::BIG_ENDIANNESS,
                             eprosima::fastcdr::Cdr::DDS_CDR);
  try {
    out->deserialize(cdr);
  } catch (...) {
    return false;
  }
  return true;
}

std::map<std::string, std::vector<std::vector<std::uint8_t>>> Payloads(const char* file) {
  std::map<std::string, std::vector<std::vector<std::uint8_t>>> out;
  auto reader = mcap::Reader::Open(file);
  if (!reader) {
    std::fprintf(stderr, "%s\n", reader.error().message.c_str());
    std::exit(2);
  }
  auto ok = reader->ForEachMessage(
      [&](const mcap::Channel& c, const mcap::Schema*, const mcap::Message& m) {
        out[c.topic].push_back(m.data);
        return true;
      });
  if (!ok) {
    std::fprintf(stderr, "%s\n", ok.error().message.c_str());
    std::exit(2);
  }
  return out;
}

std::string Describe(const PlanResult& r) {
  std::string feasible;
  char line[512];
  for (const Interval& i : r.feasible()) {
    std::snprintf(line, sizeof line, "[%.17g, %.17g]", i.lo(), i.hi());
    feasible += line;
  }
  std::snprintf(line, sizeof line,
                "worker %u status %d solver %d kp* %.17g cost %.17g margin %.17g K_p [%g,%g] %s",
                r.worker_id(), static_cast<int>(r.status()), static_cast<int>(r.solver()),
                r.kp_star(), r.cost(), r.margin_m(), r.kp_lo(), r.kp_hi(), feasible.c_str());
  return line;
}

// (request, worker) → the decision part of the result.
std::map<std::pair<std::uint64_t, std::uint32_t>, std::string> Results(
    const std::vector<std::vector<std::uint8_t>>& ps) {
  std::map<std::pair<std::uint64_t, std::uint32_t>, std::string> out;
  for (const auto& p : ps) {
    PlanResult r;
    if (!Decode(p, &r)) {
      out[{0, 0}] = "undecodable";
      continue;
    }
    out[{r.request_id(), r.worker_id()}] = Describe(r);
  }
  return out;
}

template <typename T>
std::vector<T> All(const std::vector<std::vector<std::uint8_t>>& ps) {
  std::vector<T> out;
  for (const auto& p : ps) {
    T t;
    if (Decode(p, &t)) out.push_back(t);
  }
  return out;
}

// Every field, in order; all payloads must decode.
template <typename T>
bool SameSequence(const std::vector<T>& e, const std::vector<T>& g, std::size_t e_payloads,
                  std::size_t g_payloads, int* equal, int* compared) {
  for (std::size_t i = 0; i < std::min(e.size(), g.size()); ++i) {
    ++*compared;
    if (e[i] == g[i]) {
      ++*equal;
    } else {
      std::printf("  message %zu differs\n", i);
    }
  }
  return *equal == *compared && e.size() == g.size() && e.size() == e_payloads &&
         g.size() == g_payloads;
}

}  // namespace

int main(int argc, char** argv) {
  if (argc < 4) {
    std::fprintf(stderr, "usage: compare_decisions EXPECTED.mcap ACTUAL.mcap TOPIC...\n");
    return 2;
  }
  const auto expected = Payloads(argv[1]);
  const auto actual = Payloads(argv[2]);
  const auto get = [](const auto& m, const std::string& t) {
    static const std::vector<std::vector<std::uint8_t>> kNone;
    return m.contains(t) ? m.at(t) : kNone;
  };
  bool same = true;
  for (int a = 3; a < argc; ++a) {
    const std::string topic = argv[a];
    const auto& e = get(expected, topic);
    const auto& g = get(actual, topic);
    int equal = 0;
    int compared = 0;
    if (topic == "PlanResult") {
      const auto re = Results(e);
      const auto rg = Results(g);
      for (const auto& [key, d] : re) {
        ++compared;
        if (rg.contains(key) && rg.at(key) == d) {
          ++equal;
        } else {
          std::printf("  PlanResult request %llu worker %u:\n    expected %s\n    got      %s\n",
                      static_cast<unsigned long long>(key.first), key.second, d.c_str(),
                      rg.contains(key) ? rg.at(key).c_str() : "(none)");
        }
      }
      same &= equal == compared && rg.size() == re.size();
    } else if (topic == "KneeCommand") {
      same &= SameSequence(All<KneeCommand>(e), All<KneeCommand>(g), e.size(), g.size(), &equal,
                           &compared);
    } else if (topic == "PlanRequest") {
      same &= SameSequence(All<PlanRequest>(e), All<PlanRequest>(g), e.size(), g.size(), &equal,
                           &compared);
    } else {
      std::fprintf(stderr, "compare_decisions: no decision view of topic '%s'\n", topic.c_str());
      return 2;
    }
    std::printf("%-12s %d / %d the same (expected %zu messages, got %zu)\n", topic.c_str(), equal,
                compared, e.size(), g.size());
  }
  return same ? 0 : 1;
}
