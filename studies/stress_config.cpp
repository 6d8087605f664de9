#include "studies/stress_config.hpp"

#include <yaml-cpp/yaml.h>

#include <algorithm>
#include <filesystem>
#include <set>

#include "predictor/config_keys.hpp"
#include "predictor/errors.hpp"
#include "predictor/json_io.hpp"
#include "predictor/online_chain.hpp"
#include "scenario/scenario.hpp"
#include "scenario/scenario_overrides.hpp"

namespace trajfuse::sim {

namespace fs = std::filesystem;

namespace {

std::string line_of(const YAML::Node& n) {
  return n.Mark().line >= 0 ? ":" + std::to_string(n.Mark().line + 1) : "";
}

std::string absolute_from(const std::string& base, const std::string& p) {
  return fs::weakly_canonical(resolve_path(base, p)).string();
}

StressTraining read_training(YamlMap m) {
  StressTraining t;
  ConfigKeys k;
  k.add_custom("seeds", seed_list_of(t.seeds))
      .add_custom("heldout_seeds", seed_list_of(t.heldout_seeds))
      .add("duration", t.duration)
      .add("baseline_epochs", t.baseline_epochs)
      .add("fusion_epochs", t.fusion_epochs);
  k.read_into(m);
  m.finish();
  if (t.baseline_epochs < 0) m.fail("baseline_epochs", "must be 0 (the config's) or more");
  if (t.fusion_epochs < 0) m.fail("fusion_epochs", "must be 0 (the config's) or more");
  if (!(t.duration > 0.0)) m.fail("duration", "must be positive (s recorded per training simulation)");
  for (auto s : t.heldout_seeds) {
    if (std::find(t.seeds.begin(), t.seeds.end(), s) != t.seeds.end()) {
      m.fail("heldout_seeds", "shares seed " + std::to_string(s) + " with seeds");
    }
  }
  return t;
}

void check_disjoint(const YamlMap& m, const std::string& key, const std::vector<std::int64_t>& stress,
                    const StressTraining& t) {
  for (auto s : stress) {
    const bool in_train = std::find(t.seeds.begin(), t.seeds.end(), s) != t.seeds.end();
    const bool in_held = std::find(t.heldout_seeds.begin(), t.heldout_seeds.end(), s) != t.heldout_seeds.end();
    if (in_train || in_held) {
      m.fail(key, "stress seed " + std::to_string(s) + " is also a training seed: they must be disjoint");
    }
  }
}

void check_variants(const YamlMap& m, const std::string& key, const std::vector<std::string>& variants) {
  if (variants.empty()) m.fail(key, "must name at least one variant");
  std::set<std::string> seen;
  for (const auto& v : variants) {
    try {
      parse_online_variant(v);
    } catch (const InputError&) {
      m.fail(key, "unknown variant '" + v + "' (none, cv, ekf_mean, baseline, fused, oracle)");
    }
    if (v == "external") m.fail(key, "external is not supported by stress (no per-run command)");
    if (!seen.insert(v).second) m.fail(key, "lists '" + v + "' twice");
  }
}

// The difficulty levels: numbers within the family's range (read before
// them), each refused at its own line.
void read_levels(YamlMap& m, const std::string& key, StressFamily& f) {
  const YAML::Node levels = m.raw(key);
  if (!levels.IsSequence() || levels.size() < 2) m.fail(key, "must list at least 2 difficulty values, easy to hard");
  for (const auto& l : levels) {
    double v = 0.0;
    try {
      v = l.as<double>();
    } catch (const YAML::Exception&) {
      throw InputError(m.file() + line_of(l) + ": " + m.key_path(key) + ": '" + l.as<std::string>("?") +
                       "' is not a number");
    }
    if (!(v >= f.range_lo && v <= f.range_hi)) {
      throw InputError(m.file() + line_of(l) + ": " + m.key_path(key) + ": " + l.as<std::string>() +
                       " is outside the family's range [" + format_double(f.range_lo) + ", " +
                       format_double(f.range_hi) + "]");
    }
    f.levels.push_back(l.as<std::string>());
    f.level_values.push_back(v);
  }
  const bool up = f.level_values[1] > f.level_values[0];
  for (std::size_t i = 1; i < f.level_values.size(); ++i) {
    if (up ? !(f.level_values[i] > f.level_values[i - 1]) : !(f.level_values[i] < f.level_values[i - 1])) {
      m.fail(key, "must be strictly increasing or strictly decreasing (easy to hard)");
    }
  }
}

// One entry of `families`: its keys and the rules between them, checked
// where the entry stands. `range` is read into `range` first.
void declare_family(ConfigKeys& k, StressFamily& f, std::vector<double>& range, const std::string& base) {
  k.add("scenario", f.scenario_file)
      .add_check("", [&f, &base](YamlMap& m) {
        if (f.scenario_file.empty()) m.fail("scenario", "is required (a scenario YAML file)");
        f.scenario_file = absolute_from(base, f.scenario_file);
        if (!fs::is_regular_file(f.scenario_file)) m.fail("scenario", "file not found: " + f.scenario_file);
      })
      .add("description", f.description)
      .add("parameter", f.parameter)
      .add_check("", [&f](YamlMap& m) {
        if (f.parameter.empty()) m.fail("parameter", "is required (the difficulty's scenario key path)");
      })
      .add("label", f.label)
      .add("range", range)
      .add_check("", [&f, &range](YamlMap& m) {
        if (f.label.empty()) f.label = f.parameter;
        if (range.size() != 2 || !(range[0] < range[1])) m.fail("range", "is required: [lo, hi] with lo < hi");
        f.range_lo = range[0];
        f.range_hi = range[1];
      })
      .add_custom("levels", [&f](YamlMap& m, const std::string& key) { read_levels(m, key, f); })
      .add("quick_levels", f.quick_levels)
      .add_check("", [&f](YamlMap& m) {
        for (const auto& q : f.quick_levels) {
          if (std::find(f.levels.begin(), f.levels.end(), q) == f.levels.end()) {
            m.fail("quick_levels", "level '" + q + "' is not one of the family's levels");
          }
        }
      });
}

// Each level through the scenario's strict reader: a wrong key path or a
// value the scenario refuses is exit 2 now, not in every run.
void check_levels(const StressFamily& f, const std::string& file) {
  for (const auto& l : f.levels) {
    try {
      load_scenario_with_overrides(f.scenario_file, {ScenarioOverride{f.parameter, l}});
    } catch (const InputError& e) {
      throw InputError(file + ": families." + f.name + ".parameter = " + f.parameter + " at level " + l + ": " + e.what());
    }
  }
}

void read_quick(YamlMap q, StressConfig& c) {
  StressQuick quick;
  ConfigKeys k;
  k.add_custom("seeds", seed_list_of(quick.seeds))
      .add("variants", quick.variants)
      .add_check("", [&quick](YamlMap& m) {
        if (!quick.variants.empty()) check_variants(m, "variants", quick.variants);
      })
      .add("families", quick.families)
      .add_check("", [&quick, &c](YamlMap& m) {
        for (const auto& f : quick.families) {
          const bool known = std::any_of(c.families.begin(), c.families.end(), [&](const auto& x) { return x.name == f; });
          if (!known) m.fail("families", "family '" + f + "' does not exist (not under families)");
        }
      })
      .add_custom("training", [&quick](YamlMap& m, const std::string& key) {
        if (m.has(key)) quick.training = read_training(m.child(key));
      });
  k.read_into(q);
  q.finish();
  const StressTraining* t = quick.training ? &*quick.training : (c.training ? &*c.training : nullptr);
  if (t) check_disjoint(q, "seeds", quick.seeds, *t);
  c.quick = std::move(quick);
}

void check_checkpoints(YamlMap& ck, StressConfig& c, const std::string& base) {
  if (!c.baseline_checkpoint.empty()) c.baseline_checkpoint = absolute_from(base, c.baseline_checkpoint);
  if (!c.fusion_checkpoint.empty()) c.fusion_checkpoint = absolute_from(base, c.fusion_checkpoint);
  if (!c.baseline_checkpoint.empty() && !fs::is_regular_file(c.baseline_checkpoint)) {
    ck.fail("baseline", "checkpoint not found: " + c.baseline_checkpoint);
  }
  if (!c.fusion_checkpoint.empty() && !fs::is_regular_file(c.fusion_checkpoint)) {
    ck.fail("fusion", "checkpoint not found: " + c.fusion_checkpoint);
  }
  if (c.baseline_checkpoint.empty() != c.fusion_checkpoint.empty()) {
    ck.fail(c.baseline_checkpoint.empty() ? "baseline" : "fusion", "name both checkpoints or neither (then training)");
  }
}

void declare_stress(ConfigKeys& k, StressConfig& c, std::string& format, int& seed, std::vector<std::vector<double>>& ranges,
                    const std::string& base) {
  k.add("format", format)
      .add_check("", [&format](YamlMap& root) {
        if (format != kStressConfigFormat) root.fail("format", std::string("must be ") + kStressConfigFormat);
      })
      .add("name", c.name)
      .add_check("", [&c](YamlMap& root) {
        if (!is_sweep_name(c.name)) root.fail("name", "is required: letters, digits, '_', '-', '.'");
      })
      .add_custom("seeds", seed_list_of(c.seeds))
      .add("variants", c.variants)
      .add_check("", [&c](YamlMap& root) { check_variants(root, "variants", c.variants); })
      .add("duration", c.duration, {rule([](double x) { return x > 0.0; }, "must be positive (s recorded per run)")})
      .add("oracle_iterations", c.oracle_iterations, {rule([](double x) { return x >= 0; }, "must be 0 or more")})
      .add("checkpoints.baseline", c.baseline_checkpoint)
      .add("checkpoints.fusion", c.fusion_checkpoint)
      .add_check("checkpoints", [&c, &base](YamlMap& ck) { check_checkpoints(ck, c, base); })
      .add_custom("training", [&c](YamlMap& root, const std::string& key) {
        if (root.has(key)) c.training = read_training(root.child(key));
      })
      .add_check("", [&c](YamlMap& root) {
        if (c.training) check_disjoint(root, "seeds", c.seeds, *c.training);
      })
      .add_map(
          "families",
          [&c, &ranges, &base](ConfigKeys& e, const ConfigKeys::EntryInfo& info) {
            if (!is_sweep_name(info.name)) {
              throw InputError(info.where + ": family name '" + info.name + "' may hold letters, digits, '_', '-', '.'");
            }
            StressFamily& f = c.families.emplace_back();
            f.name = info.name;
            declare_family(e, f, ranges.emplace_back(), base);
          },
          {"must map family names to their definitions", 1, "is required (name: {scenario, parameter, range, levels})"})
      .add_custom("quick", [&c](YamlMap& root, const std::string& key) {
        if (root.has(key)) read_quick(root.child(key), c);
      })
      .add("bootstrap.resamples", c.bootstrap_resamples, {at_least(1)})
      .add("bootstrap.seed", seed)
      .add("bootstrap.confidence", c.confidence,
           {rule([](double x) { return x > 0.0 && x < 1.0; }, "must be in (0, 1)")});
  declare_job_policy(k, "job", c.job);
  declare_slurm(k, "slurm", c.slurm);
}

}  // namespace

StressConfig stress_config_from_yaml(const std::string& text, const std::string& name, const std::string& base) {
  const YAML::Node doc = load_yaml_text(text, name);
  YamlMap root(doc, name, "");
  StressConfig c;
  c.file = name;
  c.text = text;
  std::string format = kStressConfigFormat;
  int seed = static_cast<int>(c.bootstrap_seed);
  // The families' ranges as read (an entry's table lives only while its
  // entry is read, so a later entry moving the list harms none).
  std::vector<std::vector<double>> ranges;
  ConfigKeys keys;
  declare_stress(keys, c, format, seed, ranges, base);
  keys.read_into(root);
  root.finish();
  c.bootstrap_seed = static_cast<std::uint64_t>(seed);
  for (const auto& f : c.families) check_levels(f, name);
  if (stress_needs_checkpoints(c) && c.baseline_checkpoint.empty() && !c.training) {
    throw InputError(name + ": checkpoints.baseline: variants baseline/fused need checkpoints: name them under "
                     "checkpoints or give a training section");
  }
  return c;
}

StressConfig load_stress_config(const std::string& path) {
  if (!fs::is_regular_file(path)) throw InputError(path + ": stress config not found");
  const std::string base = fs::absolute(path).parent_path().string();
  return stress_config_from_yaml(read_text_file(path), path, base);
}

bool stress_needs_checkpoints(const StressConfig& c) {
  return std::any_of(c.variants.begin(), c.variants.end(), [](const auto& v) { return v == "baseline" || v == "fused"; });
}

StressConfig quick_view(const StressConfig& c) {
  if (!c.quick) throw InputError(c.file + ": quick: --quick needs a quick section");
  StressConfig q = c;
  q.seeds = c.quick->seeds;
  if (!c.quick->variants.empty()) q.variants = c.quick->variants;
  if (c.quick->training) q.training = c.quick->training;
  if (!c.quick->families.empty()) {
    q.families.clear();
    for (const auto& f : c.families) {
      if (std::find(c.quick->families.begin(), c.quick->families.end(), f.name) != c.quick->families.end()) {
        q.families.push_back(f);
      }
    }
  }
  for (auto& f : q.families) {
    if (f.quick_levels.empty()) continue;
    StressFamily g = f;
    g.levels.clear();
    g.level_values.clear();
    for (std::size_t i = 0; i < f.levels.size(); ++i) {
      if (std::find(f.quick_levels.begin(), f.quick_levels.end(), f.levels[i]) == f.quick_levels.end()) continue;
      g.levels.push_back(f.levels[i]);
      g.level_values.push_back(f.level_values[i]);
    }
    f = std::move(g);
  }
  return q;
}

SweepConfig stress_sweep(const StressConfig& c, const std::string& baseline, const std::string& fusion,
                         const std::string& identity) {
  SweepConfig s;
  s.name = c.name;
  s.command = "closed-loop";
  s.variants = c.variants;
  for (const auto& f : c.families) {
    s.scenarios.emplace_back(f.name, f.scenario_file);
    for (const auto& level : f.levels) {
      for (const auto seed : c.seeds) {
        for (const auto& v : c.variants) {
          s.include.push_back({{"scenario", f.name}, {"seed", std::to_string(seed)}, {"variant", v}, {f.parameter, level}});
        }
      }
    }
  }
  s.args = {"--duration", format_double(c.duration), "--oracle-iterations", std::to_string(c.oracle_iterations), "--quiet"};
  s.variant_args = {{"baseline", {"--baseline-checkpoint", baseline}},
                    {"fused", {"--baseline-checkpoint", baseline, "--fusion-checkpoint", fusion}}};
  s.job = c.job;
  s.slurm = c.slurm;
  s.summary = {{"collisions", "metrics.json", "collisions"}, {"hard_brakes", "metrics.json", "hard_brakes"}};
  s.file = c.file;
  s.text = identity;
  return s;
}

}  // namespace trajfuse::sim
