#pragma once
/// Shared helpers for DDS tests: the project's profile files, a per-process domain id from the
/// tests' allocator (ctest runs every test case as its own process, in parallel), template filling,
/// /dev/shm scans.

#include <fcntl.h>
#include <sys/file.h>
#include <unistd.h>

#include <chrono>
#include <cstdint>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <set>
#include <sstream>
#include <string>

#include <gtest/gtest.h>

#include "triprtd/transport/participant.h"

namespace triprtd::testing::dds {

inline std::filesystem::path SourceDir() {
  const char* dir = std::getenv("TRIPRTD_SOURCE_DIR");
  return dir != nullptr ? std::filesystem::path(dir)
                        : std::filesystem::path(TRIPRTD_TEST_SOURCE_DIR);
}

inline std::filesystem::path ProfilesFile() {
  return SourceDir() / "deploy" / "dds" / "profiles.xml";
}

/// This test process's domain id in 1..232, from the allocator every test shares
/// (tests/support/dds_domain.sh): the id's lock file under $TRIPRTD_DOMAIN_LOCKS (default
/// /tmp/triprtd_dds_domains) is held with flock until the process exits, so test processes
/// that ctest runs side by side never share a domain. The search starts at a pid-dependent id.
/// Domain 0 is left to real deployments.
inline std::uint32_t TestDomainId() {
  static const std::uint32_t id = [] {
    const char* env = std::getenv("TRIPRTD_DOMAIN_LOCKS");
    const std::filesystem::path dir =
        env != nullptr && *env != '\0' ? env : "/tmp/triprtd_dds_domains";
    std::error_code ec;
    std::filesystem::create_directories(dir, ec);
    const std::uint32_t n = transport::kMaxDomainId;
    for (std::uint32_t tries = 0; tries < n; ++tries) {
      const std::uint32_t candidate = 1 + (static_cast<std::uint32_t>(getpid()) + tries) % n;
      const std::string file = (dir / (std::to_string(candidate) + ".lock")).string();
      const int fd = open(file.c_str(), O_CREAT | O_WRONLY | O_CLOEXEC, 0666);
      if (fd < 0) continue;
      if (flock(fd, LOCK_EX | LOCK_NB) == 0) return candidate;  // held (fd kept) until exit
      close(fd);
    }
    ADD_FAILURE() << "no free DDS domain id in 1.." << n << " (locks in " << dir << ")";
    std::abort();
  }();
  return id;
}

inline constexpr std::chrono::seconds kTimeout{10};

/// The project's profiles, loaded; fails the test if they do not load.
inline transport::ParticipantFactory LoadProfiles() {
  auto factory = transport::ParticipantFactory::Load({ProfilesFile()});
  if (!factory) {
    ADD_FAILURE() << factory.error().message;
    std::abort();
  }
  return *factory;
}

inline transport::Participant MakeParticipant(
    const transport::ParticipantFactory& factory,
    const std::string& profile = transport::kLoopbackUdpProfile) {
  auto participant = factory.Create(profile, TestDomainId());
  if (!participant) {
    ADD_FAILURE() << participant.error().message;
    std::abort();
  }
  return *participant;
}

inline std::string Slurp(const std::filesystem::path& file) {
  std::ifstream in(file, std::ios::binary);
  std::ostringstream text;
  text << in.rdbuf();
  return text.str();
}

inline std::string ReplaceAll(std::string text, const std::string& from, const std::string& to) {
  for (std::size_t at = text.find(from); at != std::string::npos;
       at = text.find(from, at + to.size())) {
    text.replace(at, from.size(), to);
  }
  return text;
}

/// Writes `text` to a per-process file in the temp directory (Fast DDS loads a path once per
/// process, and a second file defining the same profile names would be refused).
inline std::filesystem::path WriteTempFile(const std::string& name, const std::string& text) {
  const auto file = std::filesystem::temp_directory_path() /
                    ("triprtd_dds_" + std::to_string(getpid()) + "_" + name);
  std::ofstream(file, std::ios::binary) << text;
  return file;
}

/// Names in /dev/shm.
inline std::set<std::string> ShmEntries() {
  std::set<std::string> out;
  std::error_code ec;
  for (const auto& entry : std::filesystem::directory_iterator("/dev/shm", ec)) {
    out.insert(entry.path().filename().string());
  }
  return out;
}

/// Names of the /dev/shm files this process has mapped right now (/proc/self/maps).
inline std::set<std::string> ShmMappedBySelf() {
  std::set<std::string> out;
  std::ifstream maps("/proc/self/maps");
  for (std::string line; std::getline(maps, line);) {
    const auto at = line.find("/dev/shm/");
    if (at == std::string::npos) continue;
    std::string name = line.substr(at + 9);
    if (const auto deleted = name.find(" (deleted)"); deleted != std::string::npos)
      name.resize(deleted);
    out.insert(name);
  }
  return out;
}

/// Local "a.b.c.d:port" of every UDP socket this process has open (/proc/self/fd → inodes,
/// matched against /proc/net/udp).
inline std::set<std::string> OwnUdpSocketAddresses() {
  std::set<std::string> inodes;
  std::error_code ec;
  for (const auto& fd : std::filesystem::directory_iterator("/proc/self/fd", ec)) {
    const std::string target = std::filesystem::read_symlink(fd.path(), ec).string();
    if (target.starts_with("socket:[")) inodes.insert(target.substr(8, target.size() - 9));
  }
  std::set<std::string> out;
  std::ifstream udp("/proc/net/udp");
  std::string line;
  std::getline(udp, line);  // header
  while (std::getline(udp, line)) {
    std::istringstream fields(line);
    std::string slot, local, remote, state, queues, timer, retransmits, uid, timeout, inode;
    fields >> slot >> local >> remote >> state >> queues >> timer >> retransmits >> uid >>
        timeout >> inode;
    if (!inodes.contains(inode)) continue;
    // "0100007F:2F70": the IPv4 address as a host-order (little-endian) hex word, port in hex.
    const unsigned long ip = std::stoul(local.substr(0, 8), nullptr, 16);
    const unsigned long port = std::stoul(local.substr(9), nullptr, 16);
    out.insert(std::to_string(ip & 0xff) + "." + std::to_string((ip >> 8) & 0xff) + "." +
               std::to_string((ip >> 16) & 0xff) + "." + std::to_string(ip >> 24) + ":" +
               std::to_string(port));
  }
  return out;
}

/// Count of IPv4 multicast group memberships on this host (/proc/net/igmp "Group" lines).
inline int MulticastMemberships() {
  std::ifstream igmp("/proc/net/igmp");
  int n = 0;
  for (std::string line; std::getline(igmp, line);) {
    if (!line.empty() && (line[0] == '\t' || line[0] == ' ')) ++n;
  }
  return n;
}

inline void ReportMeasured(const std::string& name, double value) {
  std::cout << "[ measured ] " << name << " = " << value << std::endl;
  ::testing::Test::RecordProperty(name, std::to_string(value));
}

}  // namespace triprtd::testing::dds
