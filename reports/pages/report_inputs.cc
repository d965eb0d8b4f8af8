#include "reports/pages/report_inputs.h"

#include <cmath>
#include <cstdint>
#include <set>

#include "reports/files/json_fields.h"

namespace perch {
namespace {

// A rate or an interval bound: a number in [0, 1], or null where `null_allowed` (a rate over no
// valid sample, a grid point that did not run).
double CheckRate(const JsonFields& f, const nlohmann::json& value, const std::string& name, bool null_allowed) {
  if (value.is_null() && null_allowed) return NAN;
  const double rate = f.NumberValue(value, name);
  if (!(rate >= 0.0 && rate <= 1.0)) f.Fail("field " + name + " = " + value.dump() + ". Expected a rate in [0, 1]");
  return rate;
}

void CheckInterval(const JsonFields& f, const nlohmann::json& v, const std::string& key, const std::string& path) {
  const nlohmann::json& interval = f.Array(v, key, path);
  if (interval.size() != 2) f.Fail("field " + path + key + " is not a list of two bounds");
  const double low = CheckRate(f, interval[0], path + key + "[0]", false);
  const double high = CheckRate(f, interval[1], path + key + "[1]", false);
  if (low > high) f.Fail("field " + path + key + " = " + interval.dump() + ": its lower bound exceeds its upper");
}

// Every member of `key` a count of at most `most`.
void CheckCounts(const JsonFields& f, const nlohmann::json& v, const std::string& key, const std::string& path,
                 std::int64_t most) {
  const nlohmann::json& counts = f.Object(v, key, path);
  for (const auto& [name, value] : counts.items()) {
    if (f.Count(counts, name, path + key + ".") > most) {
      f.Fail("field " + path + key + "." + name + " = " + value.dump() + " exceeds " + std::to_string(most) +
             " (the samples it counts among)");
    }
  }
}

void CheckVariant(const JsonFields& f, const nlohmann::json& v, const std::string& path, std::int64_t samples,
                  const std::set<std::string>& criteria) {
  if (!v.is_object()) f.Fail("field " + path.substr(0, path.size() - 1) + " is not an object");
  f.String(v, "name", path);
  const std::int64_t valid = f.Count(v, "valid_samples", path);
  const std::int64_t invalid = v.contains("invalid_samples") ? f.Count(v, "invalid_samples", path) : 0;
  if (valid + invalid != samples) {
    f.Fail("fields " + path + "valid_samples + " + path + "invalid_samples = " + std::to_string(valid + invalid) +
           ", not the study's samples = " + std::to_string(samples));
  }
  const std::int64_t successes = f.Count(v, "successes", path);
  if (successes > valid) f.Fail("field " + path + "successes = " + std::to_string(successes) + " exceeds valid_samples");
  const double rate = CheckRate(f, f.Get(v, "success_rate", path), path + "success_rate", valid == 0);
  if (valid > 0 && std::fabs(rate - static_cast<double>(successes) / static_cast<double>(valid)) > 1e-9) {
    f.Fail("field " + path + "success_rate = " + f.Get(v, "success_rate", path).dump() + " is not successes / "
           "valid_samples = " + std::to_string(successes) + " / " + std::to_string(valid));
  }
  if (valid == 0 && !f.Get(v, "success_rate", path).is_null()) {
    f.Fail("field " + path + "success_rate: a rate over no valid sample is null");
  }
  CheckInterval(f, v, "wilson_95", path);
  CheckInterval(f, v, "clopper_pearson_95", path);
  CheckCounts(f, v, "criterion_failures", path, valid);
  if (v.contains("sole_criterion_failures")) CheckCounts(f, v, "sole_criterion_failures", path, valid);
  CheckCounts(f, v, "outcomes", path, samples);
  if (v.contains("no_contact")) f.Count(v, "no_contact", path);
  std::set<std::string> own;
  for (const auto& [name, value] : f.Object(v, "criterion_failures", path).items()) own.insert(name);
  if (own != criteria) f.Fail("field " + path + "criterion_failures names other criteria than variants[0]'s");
}

}  // namespace

Status CheckSummaryJson(const nlohmann::json& s, const std::string& file) {
  const JsonFields f(file);
  try {
    if (!s.is_object()) f.Fail("not a perch summary: expected a JSON object");
    const std::int64_t samples = f.Count(s, "samples", "");
    const std::int64_t valid = f.Count(s, "valid_samples", "");
    const std::int64_t invalid = f.Count(s, "invalid_samples", "");
    if (valid + invalid != samples) {
      f.Fail("fields valid_samples + invalid_samples = " + std::to_string(valid + invalid) + ", not samples = " +
             std::to_string(samples));
    }
    const nlohmann::json& variants = f.Array(s, "variants", "");
    if (variants.empty()) f.Fail("field variants is an empty list (a study runs at least one controller)");
    std::set<std::string> criteria;
    for (const auto& [name, value] : f.Object(variants[0], "criterion_failures", "variants[0].").items()) {
      criteria.insert(name);
    }
    for (std::size_t k = 0; k < variants.size(); ++k) {
      CheckVariant(f, variants[k], "variants[" + std::to_string(k) + "].", samples, criteria);
    }
    return Status::Ok();
  } catch (const JsonFieldError& e) {
    return Status::BadInput(e.what());
  }
}

namespace {

// A grid field (success_rate, most_failing): nested [i][j] over two axes, flat [i] over one.
void CheckGrid(const JsonFields& f, const nlohmann::json& v, const std::string& key, const std::string& path,
               const std::vector<std::int64_t>& points, bool rates) {
  const nlohmann::json& grid = f.Array(v, key, path);
  const auto check_cell = [&](const nlohmann::json& cell, const std::string& name) {
    if (rates) {
      CheckRate(f, cell, name, true);
    } else if (!cell.is_null()) {
      f.StringValue(cell, name);
    }
  };
  if (static_cast<std::int64_t>(grid.size()) != points[0]) {
    f.Fail("field " + path + key + " has " + std::to_string(grid.size()) + " rows, not axes[0].points = " +
           std::to_string(points[0]));
  }
  for (std::size_t i = 0; i < grid.size(); ++i) {
    const std::string row = path + key + "[" + std::to_string(i) + "]";
    if (points.size() == 1) {
      check_cell(grid[i], row);
      continue;
    }
    if (!grid[i].is_array() || static_cast<std::int64_t>(grid[i].size()) != points[1]) {
      f.Fail("field " + row + " is not a list of axes[1].points = " + std::to_string(points[1]) + " values");
    }
    for (std::size_t j = 0; j < grid[i].size(); ++j) check_cell(grid[i][j], row + "[" + std::to_string(j) + "]");
  }
}

}  // namespace

Status CheckSweepJson(const nlohmann::json& s, const std::string& file) {
  const JsonFields f(file);
  try {
    if (!s.is_object()) f.Fail("not a perch sweep: expected a JSON object");
    const nlohmann::json& axes = f.Array(s, "axes", "");
    if (axes.empty() || axes.size() > 2) f.Fail("field axes is not a list of one or two axes");
    std::vector<std::int64_t> points;
    for (std::size_t k = 0; k < axes.size(); ++k) {
      const std::string path = "axes[" + std::to_string(k) + "].";
      f.String(axes[k], "target", path);
      f.Number(axes[k], "min", path);
      f.Number(axes[k], "max", path);
      points.push_back(f.Integer(axes[k], "points", path, 1, std::int64_t{1} << 31));
    }
    const std::int64_t nodes = f.Count(s, "nodes", "");
    for (const char* key : {"nodes_evaluated", "nodes_not_run"}) {
      if (s.contains(key) && f.Count(s, key, "") > nodes) {
        f.Fail(std::string("field ") + key + " = " + s[key].dump() + " exceeds nodes = " + std::to_string(nodes));
      }
    }
    for (const char* key : {"runs", "uniform_runs", "inner_samples"}) {
      if (s.contains(key)) f.Count(s, key, "");
    }
    if (s.contains("run_fraction_of_uniform")) {
      const double share = f.Number(s, "run_fraction_of_uniform", "");
      if (!(share >= 0.0 && share <= 1.0)) f.Fail("field run_fraction_of_uniform = " + s["run_fraction_of_uniform"].dump() + ". Expected a share in [0, 1]");
    }
    const nlohmann::json& variants = f.Array(s, "variants", "");
    if (variants.empty()) f.Fail("field variants is an empty list (a sweep runs at least one controller)");
    for (std::size_t k = 0; k < variants.size(); ++k) {
      const std::string path = "variants[" + std::to_string(k) + "].";
      if (!variants[k].is_object()) f.Fail("field variants[" + std::to_string(k) + "] is not an object");
      f.String(variants[k], "name", path);
      CheckGrid(f, variants[k], "success_rate", path, points, true);
      CheckGrid(f, variants[k], "most_failing", path, points, false);
    }
    return Status::Ok();
  } catch (const JsonFieldError& e) {
    return Status::BadInput(e.what());
  }
}

}  // namespace perch
