// The optimised-COG-height database: JSON form and the multilinear lookup (see cz_database.hpp).
#include "walk/cog_opt/cz_database.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <nlohmann/json.hpp>
#include <sstream>
#include <stdexcept>

namespace walk::cog_opt {

const char* czAxisName(CzAxis a) {
  switch (a) {
    case CzAxis::StepLength: return "step_length_m";
    case CzAxis::StepHeight: return "step_height_m";
    case CzAxis::StepTime: return "step_time_s";
  }
  return "?";
}

const CzDatabase::Robot& CzDatabase::robot(const std::string& name) const {
  std::string names;
  for (const Robot& r : robots) {
    if (r.name == name) return r;
    names += (names.empty() ? "'" : ", '") + r.name + "'";
  }
  throw std::invalid_argument("cz database: no robot '" + name + "' (it holds " + (names.empty() ? std::string("none") : names) + ")");
}

std::string toJson(const CzDatabase& db) {
  nlohmann::ordered_json j;
  j["format"] = "walk cz-database 1";
  j["robots"] = nlohmann::ordered_json::array();
  for (const CzDatabase::Robot& r : db.robots) {
    nlohmann::ordered_json jr;
    jr["name"] = r.name;
    jr["dsp_fraction"] = r.dsp_fraction;
    for (int a = 0; a < kCzAxes; ++a) jr["axes"][czAxisName(static_cast<CzAxis>(a))] = r.axes[static_cast<std::size_t>(a)];
    nlohmann::ordered_json jk = nlohmann::ordered_json::array();
    for (const CzKnot& k : r.knots) jk.push_back({k.interval, k.fraction});
    jr["knots"] = jk;
    nlohmann::ordered_json je = nlohmann::ordered_json::array();
    for (const CzDatabaseEntry& e : r.entries) {
      nlohmann::ordered_json x;
      std::vector<double> rounded(e.cz_m.size());
      for (std::size_t i = 0; i < e.cz_m.size(); ++i) rounded[i] = std::round(e.cz_m[i] * 1e6) / 1e6;  // 1 um
      x["cz_m"] = rounded;
      x["best_constant_cz_m"] = e.best_constant_cz_m;
      x["best_constant_cost"] = e.best_constant_cost;
      x["optimised_cost"] = e.optimised_cost;
      x["iterations"] = e.iterations;
      je.push_back(x);
    }
    jr["entries"] = je;
    j["robots"].push_back(jr);
  }
  return j.dump(1);
}

namespace {

template <class T>
T field(const nlohmann::json& j, const char* name, const std::string& where) {
  if (!j.is_object() || !j.contains(name)) throw std::invalid_argument("cz database: " + where + ": missing field '" + name + "'");
  try {
    return j.at(name).get<T>();
  } catch (const nlohmann::json::exception& e) {
    throw std::invalid_argument("cz database: " + where + ": field '" + name + "' has the wrong type (" + e.what() + ")");
  }
}

}  // namespace

CzDatabase parseCzDatabase(const std::string& text) {
  nlohmann::json j;
  try {
    j = nlohmann::json::parse(text);
  } catch (const nlohmann::json::parse_error& e) {
    throw std::invalid_argument(std::string("cz database: not valid JSON: ") + e.what());
  }
  CzDatabase db;
  const auto robots = field<std::vector<nlohmann::json>>(j, "robots", "top level");
  for (std::size_t ri = 0; ri < robots.size(); ++ri) {
    const nlohmann::json& jr = robots[ri];
    CzDatabase::Robot r;
    r.name = field<std::string>(jr, "name", "robot " + std::to_string(ri));
    const std::string where = "robot '" + r.name + "'";
    r.dsp_fraction = field<double>(jr, "dsp_fraction", where);
    const nlohmann::json axes = field<nlohmann::json>(jr, "axes", where);
    std::size_t count = 1;
    for (int a = 0; a < kCzAxes; ++a) {
      const char* an = czAxisName(static_cast<CzAxis>(a));
      std::vector<double>& ax = r.axes[static_cast<std::size_t>(a)];
      ax = field<std::vector<double>>(axes, an, where + " axes");
      if (ax.empty()) throw std::invalid_argument("cz database: " + where + ": axis '" + an + "' is empty");
      for (std::size_t i = 1; i < ax.size(); ++i)
        if (!(ax[i] > ax[i - 1]))
          throw std::invalid_argument("cz database: " + where + ": axis '" + an + "' is not strictly increasing at index " +
                                      std::to_string(i));
      count *= ax.size();
    }
    for (const auto& k : field<std::vector<std::pair<int, double>>>(jr, "knots", where)) r.knots.push_back({k.first, k.second});
    if (r.knots.size() < 2) throw std::invalid_argument("cz database: " + where + ": needs at least 2 knots");
    const auto entries = field<std::vector<nlohmann::json>>(jr, "entries", where);
    if (entries.size() != count)
      throw std::invalid_argument("cz database: " + where + ": " + std::to_string(entries.size()) + " entries, the grid has " +
                                  std::to_string(count));
    for (std::size_t e = 0; e < entries.size(); ++e) {
      const std::string ew = where + " entry " + std::to_string(e);
      CzDatabaseEntry x;
      x.cz_m = field<std::vector<double>>(entries[e], "cz_m", ew);
      if (x.cz_m.size() != r.knots.size())
        throw std::invalid_argument("cz database: " + ew + ": " + std::to_string(x.cz_m.size()) + " knot values, expected " +
                                    std::to_string(r.knots.size()));
      for (double c : x.cz_m)
        if (!(std::isfinite(c) && c > 0.0)) throw std::invalid_argument("cz database: " + ew + ": c_z " + std::to_string(c) + " is not positive");
      x.best_constant_cz_m = field<double>(entries[e], "best_constant_cz_m", ew);
      x.best_constant_cost = field<double>(entries[e], "best_constant_cost", ew);
      x.optimised_cost = field<double>(entries[e], "optimised_cost", ew);
      x.iterations = field<int>(entries[e], "iterations", ew);
      r.entries.push_back(std::move(x));
    }
    db.robots.push_back(std::move(r));
  }
  return db;
}

CzDatabase loadCzDatabase(const std::string& path) {
  std::ifstream f(path);
  if (!f) throw std::invalid_argument("cannot read cz database '" + path + "'");
  std::stringstream ss;
  ss << f.rdbuf();
  try {
    return parseCzDatabase(ss.str());
  } catch (const std::invalid_argument& e) {
    throw std::invalid_argument(path + ": " + e.what());
  }
}

void saveCzDatabase(const CzDatabase& db, const std::string& path) {
  std::ofstream f(path);
  if (!f) throw std::runtime_error("cannot write cz database '" + path + "'");
  f << toJson(db) << '\n';
  if (!f) throw std::runtime_error("error writing cz database '" + path + "'");
}

CzLookup::CzLookup(const CzDatabase::Robot& robot) : robot_(&robot) {
  std::size_t count = 1;
  for (const auto& ax : robot.axes) count *= ax.size();
  if (count == 0 || robot.entries.size() != count)
    throw std::invalid_argument("CzLookup: robot '" + robot.name + "' has " + std::to_string(robot.entries.size()) +
                                " entries for a grid of " + std::to_string(count));
}

void CzLookup::lookup(const CzQuery& q, std::span<double> out) const {
  const CzDatabase::Robot& r = *robot_;
  const std::size_t nk = r.knots.size();
  if (out.size() != nk) throw std::invalid_argument("CzLookup::lookup: output has " + std::to_string(out.size()) + " entries, expected " + std::to_string(nk));
  const std::array<double, kCzAxes> v{q.step_length_m, q.step_height_m, q.step_time_s};
  std::array<std::size_t, kCzAxes> lo{};
  std::array<double, kCzAxes> w{};  // weight of the upper grid value
  std::array<int, kCzAxes> two{};   // 1: interpolate on this axis, 0: single value
  for (int a = 0; a < kCzAxes; ++a) {
    const std::vector<double>& ax = r.axes[static_cast<std::size_t>(a)];
    const double eps = 1e-9 * std::max(1.0, std::abs(ax.back()));
    if (!std::isfinite(v[a]) || v[a] < ax.front() - eps || v[a] > ax.back() + eps) {
      char buf[200];
      std::snprintf(buf, sizeof buf, "cz database '%s': %s = %.4g is outside the grid [%.4g, %.4g]", r.name.c_str(),
                    czAxisName(static_cast<CzAxis>(a)), v[a], ax.front(), ax.back());
      throw std::out_of_range(buf);
    }
    if (ax.size() == 1) {
      lo[a] = 0, w[a] = 0.0, two[a] = 0;
      continue;
    }
    std::size_t i = 0;
    while (i + 2 < ax.size() && v[a] > ax[i + 1]) ++i;
    lo[a] = i;
    w[a] = std::clamp((v[a] - ax[i]) / (ax[i + 1] - ax[i]), 0.0, 1.0);
    two[a] = 1;
  }
  std::fill(out.begin(), out.end(), 0.0);
  for (int corner = 0; corner < 8; ++corner) {
    double weight = 1.0;
    std::array<int, kCzAxes> idx{};
    bool skip = false;
    for (int a = 0; a < kCzAxes; ++a) {
      const int up = (corner >> a) & 1;
      if (up && !two[a]) {
        skip = true;
        break;
      }
      idx[a] = static_cast<int>(lo[a]) + up;
      weight *= up ? w[a] : (two[a] ? 1.0 - w[a] : 1.0);
    }
    if (skip || weight == 0.0) continue;
    const std::vector<double>& cz = r.entries[r.entryIndex(idx[0], idx[1], idx[2])].cz_m;
    for (std::size_t k = 0; k < nk; ++k) out[k] += weight * cz[k];
  }
}

}  // namespace walk::cog_opt
