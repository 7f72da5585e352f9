#include "triprtd/reach/reach_io.h"

#include <fstream>
#include <tuple>

#include <nlohmann/json.hpp>

#include "triprtd/common/check.h"
#include "triprtd/common/file_io.h"

namespace triprtd::reach {
namespace {

using nlohmann::json;

json MatrixJson(const Eigen::MatrixXd& m) {
  json rows = json::array();
  for (int r = 0; r < m.rows(); ++r) {
    json row = json::array();
    for (int c = 0; c < m.cols(); ++c) row.push_back(m(r, c));
    rows.push_back(row);
  }
  return rows;
}

Eigen::MatrixXd MatrixFrom(const json& j, int rows, const std::string& what) {
  if (!j.is_array() || static_cast<int>(j.size()) != rows)
    throw std::runtime_error(what + ": expected " + std::to_string(rows) + " rows");
  const int cols = rows ? static_cast<int>(j[0].size()) : 0;
  Eigen::MatrixXd m(rows, cols);
  for (int r = 0; r < rows; ++r) {
    if (static_cast<int>(j[r].size()) != cols) throw std::runtime_error(what + ": ragged rows");
    for (int c = 0; c < cols; ++c) m(r, c) = j[r][c].get<double>();
  }
  return m;
}

json PzJson(const PolyZonotope& z) {
  json e = json::array();
  for (int r = 0; r < z.e.rows(); ++r) {
    json row = json::array();
    for (int c = 0; c < z.e.cols(); ++c) row.push_back(z.e(r, c));
    e.push_back(row);
  }
  json c = json::array();
  for (int i = 0; i < z.dim(); ++i) c.push_back(z.c[i]);
  return {{"c", c},
          {"g", MatrixJson(z.g)},
          {"e", e},
          {"ids", std::vector<FactorId>(z.ids.begin(), z.ids.end())},
          {"gi", MatrixJson(z.gi)}};
}

PolyZonotope PzFrom(const json& j, int n, FactorId expected_id, const std::string& what) {
  PolyZonotope z;
  const json& c = j.at("c");
  if (static_cast<int>(c.size()) != n)
    throw std::runtime_error(what + ".c: expected " + std::to_string(n) + " values");
  z.c.resize(n);
  for (int i = 0; i < n; ++i) z.c[i] = c[i].get<double>();
  const Eigen::MatrixXd g = MatrixFrom(j.at("g"), n, what + ".g");
  const Eigen::MatrixXd gi = MatrixFrom(j.at("gi"), n, what + ".gi");
  const auto ids = j.at("ids").get<std::vector<FactorId>>();
  for (const auto& [count, capacity, name] :
       {std::tuple{g.cols(), Eigen::Index{kMaxDependent}, ".g: generators"},
        std::tuple{gi.cols(), Eigen::Index{kMaxIndependent}, ".gi: generators"},
        std::tuple{static_cast<Eigen::Index>(ids.size()), Eigen::Index{kMaxFactors},
                   ".ids: factors"}}) {
    if (count > capacity) {
      throw std::runtime_error(what + name + " " + std::to_string(count) + " exceed the capacity " +
                               std::to_string(capacity));
    }
  }
  z.g = g;
  z.gi = gi;
  z.ids.assign(ids.begin(), ids.end());
  const json& e = j.at("e");
  if (e.size() != z.ids.size()) throw std::runtime_error(what + ".e: one row per id expected");
  z.e.resize(static_cast<int>(z.ids.size()), z.g.cols());
  for (size_t r = 0; r < z.ids.size(); ++r) {
    if (static_cast<int>(e[r].size()) != z.g.cols())
      throw std::runtime_error(what + ".e: one column per generator expected");
    for (int col = 0; col < z.g.cols(); ++col) z.e(static_cast<int>(r), col) = e[r][col].get<int>();
  }
  for (FactorId id : z.ids) {
    if (id != expected_id)
      throw std::runtime_error(what + ": factor id " + std::to_string(id) + ", expected " +
                               std::to_string(expected_id));
  }
  try {
    z.Validate();
  } catch (const ContractViolation& error) {
    throw std::runtime_error(what + ": " + error.what());
  }
  return z;
}

}  // namespace

Result<void> SaveReachTable(const std::filesystem::path& file, const std::string& inputs_hash,
                            const ReachTable& table) {
  json steps = json::array();
  for (size_t s = 0; s < table.sets.size(); ++s) {
    json joints = json::array();
    for (int j = 0; j < biped::kNq; ++j) {
      json subs = json::array();
      for (const JointSet& set : table.sets[s][j]) {
        subs.push_back({{"rotation", PzJson(set.rotation)}, {"rate", PzJson(set.rate)}});
      }
      joints.push_back({{"joint", biped::kCoordinateNames[j]}, {"subintervals", subs}});
    }
    steps.push_back({{"step_length", table.step_lengths[s]}, {"joints", joints}});
  }
  const json j = {{"format_version", kReachFileFormatVersion},
                  {"inputs_hash", inputs_hash},
                  {"subintervals", table.subintervals},
                  {"factors", {{"human", kHumanFactor}, {"prosthesis", kProsthesisFactor}}},
                  {"contents",
                   "per step length, joint (q_h1..q_h4, q_p1) and subinterval i of 10: "
                   "rotation = (cos, sin) of the relative-angle change at tau = 1, "
                   "rate = its velocity per unit tau; factor kappa in [-1, 1] over the "
                   "subinterval"},
                  {"step_lengths", steps}};
  return WriteFileAtomically(file, j.dump(1) + "\n");
}

Result<ReachTable> LoadReachTable(const std::filesystem::path& file) {
  std::ifstream in(file);
  if (!in) return Fail(file.string() + ": cannot open");
  ReachTable table;
  try {
    const json j = json::parse(in);
    if (j.at("format_version").get<int>() != kReachFileFormatVersion) {
      return Fail(file.string() + ": unsupported format_version");
    }
    table.subintervals = j.at("subintervals").get<int>();
    if (table.subintervals < 1) throw std::runtime_error("subintervals must be >= 1");
    int s = 0;
    for (const json& step : j.at("step_lengths")) {
      const std::string where = "step_lengths[" + std::to_string(s++) + "]";
      table.step_lengths.push_back(step.at("step_length").get<double>());
      const json& joints = step.at("joints");
      if (joints.size() != biped::kNq) throw std::runtime_error(where + ".joints: expected 5");
      std::array<std::vector<JointSet>, biped::kNq> sets;
      for (int jj = 0; jj < biped::kNq; ++jj) {
        const FactorId id = jj == biped::kStanceKnee ? kProsthesisFactor : kHumanFactor;
        const json& subs = joints[jj].at("subintervals");
        if (static_cast<int>(subs.size()) != table.subintervals) {
          throw std::runtime_error(where + ".joints[" + std::to_string(jj) + "]: expected " +
                                   std::to_string(table.subintervals) + " subintervals");
        }
        for (size_t i = 0; i < subs.size(); ++i) {
          const std::string w =
              where + ".joints[" + std::to_string(jj) + "].subintervals[" + std::to_string(i) + "]";
          sets[jj].push_back({PzFrom(subs[i].at("rotation"), 2, id, w + ".rotation"),
                              PzFrom(subs[i].at("rate"), 1, id, w + ".rate")});
        }
      }
      table.sets.push_back(std::move(sets));
    }
  } catch (const std::exception& e) {
    return Fail(file.string() + ": " + e.what());
  }
  return table;
}

}  // namespace triprtd::reach
