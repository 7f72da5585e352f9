#include "triprtd/targetset/target_set_io.h"

#include <cmath>
#include <fstream>

#include <nlohmann/json.hpp>

#include "triprtd/common/file_io.h"

namespace triprtd::targetset {
namespace {

using nlohmann::json;

json PolygonJson(const ConvexPolygon& p) {
  json v = json::array(), h = json::array();
  for (const Point2& x : p.vertices) v.push_back({x.x(), x.y()});
  for (int i = 0; i < p.a.rows(); ++i) h.push_back({p.a(i, 0), p.a(i, 1), p.b[i]});
  return {{"vertices", v}, {"halfplanes_a1_a2_b", h}, {"area", p.Area()}};
}

ConvexPolygon PolygonFrom(const json& j, const std::string& what) {
  std::vector<Point2> vertices;
  for (const json& v : j.at("vertices"))
    vertices.emplace_back(v.at(0).get<double>(), v.at(1).get<double>());
  if (vertices.size() < 3) throw std::runtime_error(what + ": fewer than 3 vertices");
  ConvexPolygon p = FromVertices(vertices);
  const json& h = j.at("halfplanes_a1_a2_b");
  if (h.size() != static_cast<size_t>(p.a.rows())) {
    throw std::runtime_error(what + ": half-plane count does not match the vertices");
  }
  for (size_t i = 0; i < h.size(); ++i) {
    const auto r = static_cast<Eigen::Index>(i);
    const double a1 = h[i].at(0).get<double>(), a2 = h[i].at(1).get<double>(),
                 b = h[i].at(2).get<double>();
    if (std::abs(std::hypot(a1, a2) - 1.0) > 1e-9 || std::abs(a1 - p.a(r, 0)) > 1e-9 ||
        std::abs(a2 - p.a(r, 1)) > 1e-9 || std::abs(b - p.b[r]) > 1e-9) {
      throw std::runtime_error(what + ": half-plane " + std::to_string(i) +
                               " disagrees with the vertices");
    }
  }
  return p;
}

}  // namespace

Result<void> SaveTargetSets(const std::filesystem::path& file, const std::string& inputs_hash,
                            const std::vector<TargetSet>& sets) {
  json lengths = json::array();
  for (const TargetSet& s : sets) {
    json samples = json::array();
    for (const LabelledSample& x : s.samples) {
      samples.push_back({{"k_h", x.k_h},
                         {"k_p", x.k_p},
                         {"point", {x.point.x(), x.point.y()}},
                         {"success", x.success},
                         {"failure", x.failure},
                         {"knee_correction", x.knee_correction}});
    }
    lengths.push_back({{"gait_index", s.gait_index},
                       {"step_length", s.step_length},
                       {"target", PolygonJson(s.target)},
                       {"hull", PolygonJson(s.hull)},
                       {"successes", s.successes},
                       {"failures_inside_hull", s.shrink.failures_inside_before},
                       {"failures_inside_target", s.shrink.failures_inside_after},
                       {"cuts", s.shrink.cuts},
                       {"successes_lost", s.shrink.successes_lost},
                       {"samples", samples}});
  }
  const json j = {{"format_version", kTargetSetFileFormatVersion},
                  {"inputs_hash", inputs_hash},
                  {"coordinates", "x = p_sw,x - p_com,x [m], y = v_com,x per unit tau [m]"},
                  {"step_lengths", lengths}};
  return WriteFileAtomically(file, j.dump(1) + "\n");
}

Result<std::vector<TargetSet>> LoadTargetSets(const std::filesystem::path& file) {
  std::ifstream in(file);
  if (!in) return Fail(file.string() + ": cannot open");
  std::vector<TargetSet> out;
  try {
    const json j = json::parse(in);
    if (j.at("format_version").get<int>() != kTargetSetFileFormatVersion) {
      return Fail(file.string() + ": unsupported format_version");
    }
    int index = 0;
    for (const json& l : j.at("step_lengths")) {
      const std::string where = "step_lengths[" + std::to_string(index++) + "]";
      TargetSet s;
      s.gait_index = l.at("gait_index").get<int>();
      s.step_length = l.at("step_length").get<double>();
      s.target = PolygonFrom(l.at("target"), where + ".target");
      s.hull = PolygonFrom(l.at("hull"), where + ".hull");
      s.successes = l.at("successes").get<int>();
      s.shrink.failures_inside_before = l.at("failures_inside_hull").get<int>();
      s.shrink.failures_inside_after = l.at("failures_inside_target").get<int>();
      s.shrink.cuts = l.at("cuts").get<int>();
      s.shrink.successes_lost = l.at("successes_lost").get<int>();
      // Samples are for reports and plots; a trimmed file (tests' fixtures) may leave them out.
      for (const json& x : l.contains("samples") ? l.at("samples") : json::array()) {
        LabelledSample sample;
        sample.k_h = x.at("k_h").get<double>();
        sample.k_p = x.at("k_p").get<double>();
        sample.point = {x.at("point").at(0).get<double>(), x.at("point").at(1).get<double>()};
        sample.success = x.at("success").get<bool>();
        sample.failure = x.at("failure").get<std::string>();
        sample.knee_correction = x.at("knee_correction").get<double>();
        s.samples.push_back(sample);
      }
      out.push_back(std::move(s));
    }
  } catch (const std::exception& e) {
    return Fail(file.string() + ": " + e.what());
  }
  return out;
}

}  // namespace triprtd::targetset
