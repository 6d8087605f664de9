#include "studies/sweep_grid.hpp"

#include <yaml-cpp/yaml.h>

#include <algorithm>
#include <filesystem>
#include <map>
#include <set>

#include "predictor/config_reader.hpp"
#include "predictor/errors.hpp"
#include "predictor/json_io.hpp"
#include "scenario/scenario.hpp"
#include "studies/seed_range.hpp"

namespace trajfuse::sim {

namespace fs = std::filesystem;

namespace {

std::string line_of(const YAML::Node& n) {
  return n.Mark().line >= 0 ? ":" + std::to_string(n.Mark().line + 1) : "";
}

// A grid value as text: a scalar as written, anything else in YAML flow style.
std::string value_text(const YAML::Node& n) {
  if (n.IsScalar()) return n.as<std::string>();
  YAML::Emitter e;
  e << YAML::Flow << n;
  return e.c_str();
}

bool is_name(const std::string& s) { return is_sweep_name(s); }

// Characters an id (and so a folder name) may carry; others become '_'.
std::string id_part(const std::string& s) {
  std::string out = s;
  for (char& c : out) {
    if (!(std::isalnum(static_cast<unsigned char>(c)) || c == '_' || c == '-' || c == '.' || c == '+')) c = '_';
  }
  return out;
}

std::int64_t parse_seed(const YAML::Node& n, const std::string& where) {
  try {
    if (!n.IsScalar()) throw YAML::Exception(n.Mark(), "");
    const long long v = n.as<long long>();
    if (v < 0 || v > 2147483647LL) throw YAML::Exception(n.Mark(), "");
    return v;
  } catch (const YAML::Exception&) {
    throw InputError(where + line_of(n) + ": a seed must be a whole number from 0 to 2147483647");
  }
}

// A mapping of scalar keys, in document order.
template <typename F>
void for_each_entry(YamlMap& m, const std::string& key, F f) {
  if (!m.has(key)) return;
  const YAML::Node n = m.raw(key);
  if (n.IsNull()) return;
  if (!n.IsMap()) m.fail(key, "must be a mapping");
  for (const auto& kv : n) f(kv.first.as<std::string>(), kv.second, kv.first);
}

std::vector<Assignment> read_assignments(YamlMap& root, const std::string& key) {
  std::vector<Assignment> out;
  if (!root.has(key)) return out;
  const YAML::Node n = root.raw(key);
  if (n.IsNull()) return out;
  if (!n.IsSequence()) root.fail(key, "must be a list of mappings");
  for (const auto& e : n) {
    if (!e.IsMap() || e.size() == 0) {
      throw InputError(root.file() + line_of(e) + ": each entry of '" + key + "' must be a non-empty mapping");
    }
    Assignment a;
    for (const auto& kv : e) a.emplace_back(kv.first.as<std::string>(), value_text(kv.second));
    out.push_back(std::move(a));
  }
  return out;
}

void read_summary(YamlMap& root, SweepConfig& c) {
  for_each_entry(root, "summary", [&](const std::string& label, const YAML::Node& v, const YAML::Node& k) {
    if (!v.IsScalar()) throw InputError(root.file() + line_of(k) + ": summary." + label + " must be a path string");
    SweepField f;
    f.label = label;
    const std::string text = v.as<std::string>();
    const std::size_t colon = text.find(':');
    if (colon == std::string::npos) {
      f.path = text;
    } else {
      f.file = text.substr(0, colon);
      f.path = text.substr(colon + 1);
    }
    if (f.path.empty() || f.file.empty() || f.file.find('/') != std::string::npos) {
      throw InputError(root.file() + line_of(k) + ": summary." + label +
                       " must be 'key.path' or 'file.json:key.path' (a file in the job's folder)");
    }
    c.summary.push_back(std::move(f));
  });
}

bool has_key(const Assignment& a, const std::string& key) {
  return std::any_of(a.begin(), a.end(), [&](const auto& kv) { return kv.first == key; });
}

SweepJob make_job(const SweepConfig& c, const std::string& scenario, Assignment params, std::int64_t seed,
                  const std::string& variant) {
  SweepJob j;
  j.scenario = scenario;
  for (const auto& [name, file] : c.scenarios) {
    if (name == scenario) j.scenario_file = file;
  }
  std::sort(params.begin(), params.end());
  j.params = std::move(params);
  j.seed = seed;
  j.variant = variant;
  j.id = scenario;
  for (const auto& [k, v] : j.params) j.id += "/" + k + "=" + id_part(v);
  j.id += "/seed-" + std::to_string(seed);
  if (!variant.empty()) j.id += "/" + variant;
  return j;
}

bool matches(const SweepJob& j, const Assignment& pattern) {
  for (const auto& [k, v] : pattern) {
    if (k == "scenario") {
      if (j.scenario != v) return false;
    } else if (k == "seed") {
      if (std::to_string(j.seed) != v) return false;
    } else if (k == "variant") {
      if (j.variant != v) return false;
    } else {
      const auto it = std::find_if(j.params.begin(), j.params.end(), [&key = k](const auto& kv) { return kv.first == key; });
      if (it == j.params.end() || it->second != v) return false;
    }
  }
  return true;
}

}  // namespace

bool is_sweep_name(const std::string& s) {
  if (s.empty()) return false;
  return std::all_of(s.begin(), s.end(), [](char c) {
    return std::isalnum(static_cast<unsigned char>(c)) || c == '_' || c == '-' || c == '.';
  });
}

std::vector<std::int64_t> read_seed_list(YamlMap& root, const std::string& key) {
  std::vector<std::int64_t> seeds;
  if (!root.has(key)) root.fail(key, "is required (a list, or \"FIRST..LAST\")");
  const YAML::Node n = root.raw(key);
  const std::string where = root.file();
  if (n.IsScalar()) {
    try {
      seeds = parse_seed_range(n.as<std::string>(), kMaxSweepJobs, "");  // the one range parser
    } catch (const InputError& e) {
      root.fail(key, e.what());
    }
  } else if (n.IsSequence()) {
    for (const auto& e : n) seeds.push_back(parse_seed(e, where));
  } else {
    root.fail(key, "must be a list of whole numbers or \"FIRST..LAST\"");
  }
  if (seeds.empty()) root.fail(key, "must not be empty");
  std::set<std::int64_t> unique(seeds.begin(), seeds.end());
  if (unique.size() != seeds.size()) root.fail(key, "lists a seed twice");
  return seeds;
}

ConfigKeys::CustomRead seed_list_of(std::vector<std::int64_t>& seeds) {
  return [&seeds](YamlMap& m, const std::string& key) { seeds = read_seed_list(m, key); };
}

void declare_job_policy(ConfigKeys& keys, const std::string& section, SweepJobPolicy& policy) {
  keys.add(section + ".timeout", policy.timeout)
      .add(section + ".retries", policy.retries)
      .add_check(section, [&policy](YamlMap& j) {
        if (policy.timeout <= 0) j.fail("timeout", "must be positive (seconds)");
        if (policy.retries < 0) j.fail("retries", "must be 0 or more");
      });
}

void declare_slurm(ConfigKeys& keys, const std::string& section, SweepSlurm& slurm) {
  const std::string p = section + ".";
  keys.add(p + "shards", slurm.shards)
      .add(p + "cpus_per_task", slurm.cpus_per_task)
      .add(p + "mem", slurm.mem)
      .add(p + "time", slurm.time)
      .add(p + "partition", slurm.partition)
      .add(p + "account", slurm.account)
      .add(p + "merge_mem", slurm.merge_mem)
      .add(p + "merge_time", slurm.merge_time)
      .add_check(section, [&slurm](YamlMap& s) {
        if (slurm.shards < 1) s.fail("shards", "must be at least 1");
        if (slurm.cpus_per_task < 1) s.fail("cpus_per_task", "must be at least 1");
      });
}

namespace {

// The grid's size before expanding it: a typo such as 1..100000000 must not
// allocate gigabytes first. Grid values are counted with doubles so that no
// product overflows.
void check_grid_size(const SweepConfig& c, const std::string& name) {
  double size = static_cast<double>(c.scenarios.size()) * static_cast<double>(c.seeds.size()) *
                static_cast<double>(std::max<std::size_t>(1, c.variants.size()));
  for (const auto& [k, values] : c.parameters) size *= static_cast<double>(values.size());
  if (size > static_cast<double>(kMaxSweepJobs)) {
    throw InputError(name + ": the grid (keys 'scenarios' x 'parameters' x 'seeds' x 'variants') has " +
                     format_double(size) + " jobs; a sweep may have at most " + std::to_string(kMaxSweepJobs) +
                     " (docs/sweeps.md, \"Limits\")");
  }
}

// `scenarios` and `parameters` map names the user chooses to values, not
// keys to settings: they are read by their own functions, the rest of the
// document by the table.
void read_scenarios(YamlMap& root, const std::string& key, SweepConfig& c, const std::string& base_dir) {
  const std::string& name = root.file();
  if (!root.has(key)) root.fail(key, "is required (name: scenario file)");
  for_each_entry(root, key, [&](const std::string& n, const YAML::Node& v, const YAML::Node& k) {
    if (!is_name(n)) throw InputError(name + line_of(k) + ": scenario name '" + n + "' may hold letters, digits, '_', '-', '.'");
    if (!v.IsScalar()) throw InputError(name + line_of(k) + ": scenarios." + n + " must be a file path");
    const std::string file = fs::weakly_canonical(resolve_path(base_dir, v.as<std::string>())).string();
    if (!fs::is_regular_file(file)) throw InputError(name + line_of(v) + ": scenarios." + n + ": file not found: " + file);
    c.scenarios.emplace_back(n, file);
  });
  if (c.scenarios.empty()) root.fail(key, "must name at least one scenario");
}

void read_parameters(YamlMap& root, const std::string& key, SweepConfig& c) {
  const std::string& name = root.file();
  for_each_entry(root, key, [&](const std::string& p, const YAML::Node& v, const YAML::Node& k) {
    if (p == "scenario" || p == "seed" || p == "variant" || p.empty()) {
      throw InputError(name + line_of(k) + ": '" + p + "' cannot be a parameter name");
    }
    if (!v.IsSequence() || v.size() == 0) {
      throw InputError(name + line_of(k) + ": parameters." + p + " must be a non-empty list of values");
    }
    std::vector<std::string> values;
    for (const auto& e : v) values.push_back(value_text(e));
    std::set<std::string> unique(values.begin(), values.end());
    if (unique.size() != values.size()) throw InputError(name + line_of(k) + ": parameters." + p + " lists a value twice");
    c.parameters.emplace_back(p, std::move(values));
  });
}

void declare_sweep(ConfigKeys& k, SweepConfig& c, std::string& format, const std::string& name, const std::string& base_dir) {
  k.add("format", format)
      .add("name", c.name)
      .add("command", c.command)
      .add_check("", [&](YamlMap& root) {
        if (format != kSweepConfigFormat) root.fail("format", std::string("must be ") + kSweepConfigFormat);
        if (!is_name(c.name)) root.fail("name", "is required: letters, digits, '_', '-', '.'");
        if (c.command != "simulate" && c.command != "closed-loop") root.fail("command", "must be simulate or closed-loop");
      })
      .add_custom("scenarios", [&](YamlMap& root, const std::string& key) { read_scenarios(root, key, c, base_dir); })
      .add_custom("parameters", [&c](YamlMap& root, const std::string& key) { read_parameters(root, key, c); })
      .add_custom("seeds", seed_list_of(c.seeds))
      .add("variants", c.variants)
      .add_check("", [&c, &name](YamlMap& root) {
        for (const auto& v : c.variants) {
          if (!is_name(v)) root.fail("variants", "entry '" + v + "' may hold letters, digits, '_', '-', '.'");
        }
        if (c.command == "closed-loop" && c.variants.empty()) root.fail("variants", "is required for command closed-loop");
        if (c.command == "simulate" && !c.variants.empty()) root.fail("variants", "applies to command closed-loop only");
        check_grid_size(c, name);
      })
      .add_custom("include", [&c](YamlMap& root, const std::string& key) { c.include = read_assignments(root, key); })
      .add_custom("exclude", [&c](YamlMap& root, const std::string& key) { c.exclude = read_assignments(root, key); })
      .add_check("", [&c](YamlMap& root) {
        if (c.include.size() > static_cast<std::size_t>(kMaxSweepJobs)) {
          root.fail("include", "has more entries than a sweep may have jobs");
        }
      })
      .add("args", c.args);
  declare_job_policy(k, "job", c.job);
  k.add_custom("summary", [&c](YamlMap& root, const std::string&) { read_summary(root, c); });
  declare_slurm(k, "slurm", c.slurm);
}

}  // namespace

SweepConfig sweep_config_from_yaml(const std::string& text, const std::string& name, const std::string& base_dir) {
  const YAML::Node doc = load_yaml_text(text, name);
  YamlMap root(doc, name, "");
  SweepConfig c;
  c.file = name;
  c.text = text;
  std::string format = kSweepConfigFormat;
  ConfigKeys keys;
  declare_sweep(keys, c, format, name, base_dir);
  keys.read_into(root);
  root.finish();

  // Include and exclude may only name axes the grid has (a typo would
  // otherwise silently match nothing).
  std::set<std::string> axes = {"scenario", "seed"};
  if (c.command == "closed-loop") axes.insert("variant");
  for (const auto& [k, v] : c.parameters) axes.insert(k);
  for (const auto& e : c.exclude) {
    for (const auto& [k, v] : e) {
      if (!axes.count(k)) throw InputError(name + ": exclude names '" + k + "', which is not an axis of the grid");
    }
  }
  std::set<std::string> scenario_names;
  for (const auto& [n, f] : c.scenarios) scenario_names.insert(n);
  // An exclude value the grid does not have matches nothing: a typo that
  // would silently run the jobs meant to be left out.
  for (std::size_t i = 0; i < c.exclude.size(); ++i) {
    const std::string at = name + line_of(doc["exclude"][i]);
    for (const auto& [k, v] : c.exclude[i]) {
      bool known = false;
      if (k == "scenario") {
        known = scenario_names.count(v) > 0;
      } else if (k == "seed") {
        known = std::any_of(c.seeds.begin(), c.seeds.end(), [&value = v](std::int64_t s) { return std::to_string(s) == value; });
      } else if (k == "variant") {
        known = std::find(c.variants.begin(), c.variants.end(), v) != c.variants.end();
      } else {
        for (const auto& [pk, values] : c.parameters) {
          if (pk == k) known = std::find(values.begin(), values.end(), v) != values.end();
        }
      }
      if (!known) {
        throw InputError(at + ": exclude names " + k + " '" + v + "', which is not a value of the grid's '" + k + "'");
      }
    }
  }
  for (const auto& e : c.include) {
    if (!has_key(e, "scenario") || !has_key(e, "seed")) throw InputError(name + ": each include entry needs scenario and seed");
    if (c.command == "closed-loop" && !has_key(e, "variant")) throw InputError(name + ": each include entry needs a variant");
    if (c.command == "simulate" && has_key(e, "variant")) throw InputError(name + ": include: variant applies to closed-loop only");
    for (const auto& [k, v] : e) {
      if (k == "scenario" && !scenario_names.count(v)) throw InputError(name + ": include names unknown scenario '" + v + "'");
      if (k == "seed") parse_seed(YAML::Node(v), name + ": include seed");
      if (k == "variant" && !is_name(v)) throw InputError(name + ": include variant '" + v + "' is not a name");
    }
  }
  return c;
}

SweepConfig load_sweep_config(const std::string& path) {
  if (!fs::is_regular_file(path)) throw InputError(path + ": sweep config not found");
  const std::string base = fs::absolute(path).parent_path().string();
  return sweep_config_from_yaml(read_text_file(path), path, base);
}

std::vector<SweepJob> expand_grid(const SweepConfig& c) {
  std::vector<Assignment> combos = {{}};
  for (const auto& [key, values] : c.parameters) {
    std::vector<Assignment> next;
    for (const auto& combo : combos) {
      for (const auto& v : values) {
        Assignment a = combo;
        a.emplace_back(key, v);
        next.push_back(std::move(a));
      }
    }
    combos = std::move(next);
  }
  const std::vector<std::string> variants = c.variants.empty() ? std::vector<std::string>{""} : c.variants;

  std::vector<SweepJob> jobs;
  for (const auto& [scenario, file] : c.scenarios) {
    for (const auto& combo : combos) {
      for (const std::int64_t seed : c.seeds) {
        for (const auto& variant : variants) {
          SweepJob j = make_job(c, scenario, combo, seed, variant);
          const bool excluded = std::any_of(c.exclude.begin(), c.exclude.end(), [&](const auto& e) { return matches(j, e); });
          if (!excluded) jobs.push_back(std::move(j));
        }
      }
    }
  }
  for (const auto& e : c.include) {
    std::string scenario, variant;
    std::int64_t seed = 0;
    Assignment params;
    for (const auto& [k, v] : e) {
      if (k == "scenario") {
        scenario = v;
      } else if (k == "seed") {
        seed = std::stoll(v);
      } else if (k == "variant") {
        variant = v;
      } else {
        params.emplace_back(k, v);
      }
    }
    jobs.push_back(make_job(c, scenario, std::move(params), seed, variant));
  }

  std::sort(jobs.begin(), jobs.end(), [](const SweepJob& a, const SweepJob& b) { return a.id < b.id; });
  std::vector<SweepJob> unique;
  for (auto& j : jobs) {
    if (!unique.empty() && unique.back().id == j.id) {
      // An include that repeats a grid job is the same job; two different
      // jobs whose values only differ in characters an id cannot carry are not.
      if (unique.back().params != j.params) throw InputError(c.file + ": two different jobs get the id '" + j.id + "'");
      continue;
    }
    unique.push_back(std::move(j));
  }
  return unique;
}

std::vector<std::string> job_arguments(const SweepConfig& c, const SweepJob& j, const std::string& out_dir) {
  std::vector<std::string> a;
  if (c.command == "simulate") {
    a = {"simulate", "--scenario", j.scenario_file, "--seed", std::to_string(j.seed)};
  } else {
    a = {"closed-loop", "--scenario", j.scenario_file, "--seeds",
         std::to_string(j.seed) + ".." + std::to_string(j.seed), "--predictor", j.variant};
  }
  for (const auto& [k, v] : j.params) {
    a.push_back("--set");
    a.push_back(k + "=" + v);
  }
  a.insert(a.end(), c.args.begin(), c.args.end());
  for (const auto& [variant, args] : c.variant_args) {
    if (variant == j.variant) a.insert(a.end(), args.begin(), args.end());
  }
  a.push_back("--out");
  a.push_back(out_dir);
  return a;
}

std::string job_dir(const std::string& sweep_out, const SweepJob& job) {
  return (fs::path(sweep_out) / "jobs" / job.id).string();
}

}  // namespace trajfuse::sim
