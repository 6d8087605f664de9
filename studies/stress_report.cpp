#include "studies/stress_report.hpp"

#include <cmath>
#include <cstdio>
#include <filesystem>

#include "eval/html_page.hpp"
#include "eval/report.hpp"
#include "eval/svg.hpp"
#include "predictor/json_io.hpp"
#include "studies/closed_loop_report.hpp"
#include "studies/closed_loop_study_stats.hpp"

namespace trajfuse::sim {

namespace fs = std::filesystem;
using Json = nlohmann::ordered_json;

namespace {

Json num(double v) { return std::isfinite(v) ? Json(v) : Json(nullptr); }
Json num(const std::optional<double>& v) { return v ? num(*v) : Json(nullptr); }

std::string fmt(double v, int decimals) {
  if (!std::isfinite(v)) return "n/a";
  char buf[48];
  std::snprintf(buf, sizeof buf, "%.*f", decimals, v);
  return buf;
}

// A level position in the family's units, with the censored ends spelled out.
std::string position_text(const StressFamily& f, double position) {
  // Between the hardest level and "never" (a bootstrap quantile between censored and not): beyond the last level.
  if (position > static_cast<double>(f.levels.size() - 1)) return "> " + f.levels.back();
  if (position <= 0.0) return "<= " + f.levels.front();
  const auto v = position_value(f.level_values, position);
  return v ? fmt(*v, 2) : "n/a";
}

std::string critical_text(const StressFamily& f, const CriticalDifficulty& c) {
  return position_text(f, c.estimate.position) + " [" + position_text(f, c.low) + ", " + position_text(f, c.high) + "]";
}

Json position_json(const StressFamily& f, double position) {
  return Json{{"position", position}, {"value", num(position_value(f.level_values, position))},
              {"text", position_text(f, position)}};
}

const StressCell& cell(const StressFamilyResult& f, std::size_t level, std::size_t variant, std::size_t variants) {
  return f.cells[level * variants + variant];
}

const char* kColors[] = {"#7f7f7f", "#1f77b4", "#2ca02c", "#ff7f0e", "#d62728", "#9467bd", "#8c564b", "#e377c2"};

std::vector<TextTable> family_tables(const StressFamilyResult& f, const std::vector<std::string>& variants) {
  TextTable rate;
  rate.title = f.family.name + ": ego collision rate (runs with a collision / runs) [Wilson 95 %]";
  rate.header = {f.family.label};
  for (const auto& v : variants) rate.header.push_back(v);
  for (std::size_t l = 0; l < f.family.levels.size(); ++l) {
    std::vector<std::string> row = {f.family.levels[l]};
    for (std::size_t v = 0; v < variants.size(); ++v) {
      const StressCell& c = cell(f, l, v, variants.size());
      row.push_back(std::to_string(c.collided_runs) + "/" + std::to_string(c.runs) + " = " + fmt(c.rate.rate, 2) + " [" +
                    fmt(c.rate.low, 2) + ", " + fmt(c.rate.high, 2) + "]");
    }
    rate.rows.push_back(row);
  }
  TextTable more;
  more.title = f.family.name + ": hard brakes per 100 km / tick warning recall / precision / median lead time (s) / min TTC (s)";
  more.header = rate.header;
  for (std::size_t l = 0; l < f.family.levels.size(); ++l) {
    std::vector<std::string> row = {f.family.levels[l]};
    for (std::size_t v = 0; v < variants.size(); ++v) {
      const StressCell& c = cell(f, l, v, variants.size());
      const auto hb = per_100km(static_cast<double>(c.hard_brakes), c.distance_m);
      row.push_back((hb ? fmt(*hb, 0) : std::string("n/a")) + " / " + fmt(c.warning_recall, 2) + " / " +
                    fmt(c.warning_precision, 2) + " / " + fmt(c.median_lead_time, 1) + " / " +
                    (c.min_ttc ? fmt(*c.min_ttc, 2) : std::string("n/a")));
    }
    more.rows.push_back(row);
  }
  TextTable crit;
  crit.title = f.family.name + ": critical difficulty (collision rate crosses 50 %) [bootstrap over seeds]";
  crit.header = {"variant", f.family.label, "level position"};
  for (const auto& [v, c] : f.critical) {
    crit.rows.push_back({v, critical_text(f.family, c),
                         fmt(c.estimate.position, 2) + " [" + fmt(c.low, 2) + ", " + fmt(c.high, 2) + "]"});
  }
  crit.note = "Positions count levels from 0 (the easiest); '<= first' means the variant collides in half the runs "
              "already at the easiest level, '> last' that it never does.";
  TextTable pairs;
  pairs.title = f.family.name + ": paired critical difficulty (same seeds), difference in level positions";
  pairs.header = {"comparison", "difference [interval]", "verdict"};
  for (const auto& p : f.pairs) {
    pairs.rows.push_back({p.variant + " - " + p.reference,
                          p.critical ? fmt(p.critical->estimate, 2) + " [" + fmt(p.critical->low, 2) + ", " +
                                           fmt(p.critical->high, 2) + "]"
                                     : std::string("n/a"),
                          p.variant + ": " + p.verdict});
  }
  return {rate, crit, pairs, more};
}

}  // namespace

Json stress_json(const StressConfig& c, const StressResult& r, const Json& provenance) {
  Json j;
  j["format"] = kStressFormat;
  j["provenance"] = provenance;
  j["seeds"] = r.seeds;
  j["variants"] = r.variants;
  j["duration"] = c.duration;
  j["confidence"] = r.confidence;
  j["bootstrap"] = {{"resamples", c.bootstrap_resamples}, {"seed", c.bootstrap_seed}};
  Json fams = Json::array();
  for (const auto& f : r.families) {
    Json fj;
    fj["name"] = f.family.name;
    fj["description"] = f.family.description;
    fj["scenario"] = f.family.scenario_file;
    fj["parameter"] = f.family.parameter;
    fj["label"] = f.family.label;
    fj["range"] = {f.family.range_lo, f.family.range_hi};
    Json levels = Json::array();
    for (std::size_t l = 0; l < f.family.levels.size(); ++l) {
      Json vs = Json::object();
      for (std::size_t v = 0; v < r.variants.size(); ++v) {
        const StressCell& x = cell(f, l, v, r.variants.size());
        vs[x.variant] = {{"runs", x.runs},
                         {"collided_runs", x.collided_runs},
                         {"collisions", x.collisions},
                         {"collision_rate", x.rate.rate},
                         {"collision_rate_low", x.rate.low},
                         {"collision_rate_high", x.rate.high},
                         {"hard_brakes", x.hard_brakes},
                         {"ego_distance_m", x.distance_m},
                         {"hard_brakes_per_100km", num(per_100km(static_cast<double>(x.hard_brakes), x.distance_m))},
                         {"warning_recall", num(x.warning_recall)},
                         {"warning_precision", num(x.warning_precision)},
                         {"event_recall", num(x.event_recall)},
                         {"median_lead_time_s", num(x.median_lead_time)},
                         {"min_ttc_s", num(x.min_ttc)},
                         {"collided_by_seed", x.collided}};
      }
      levels.push_back({{"level", f.family.levels[l]}, {"value", f.family.level_values[l]}, {"variants", vs}});
    }
    fj["levels"] = levels;
    Json crit = Json::object();
    for (const auto& [v, cd] : f.critical) {
      crit[v] = {{"estimate", position_json(f.family, cd.estimate.position)},
                 {"censored", cd.estimate.censored},
                 {"low", position_json(f.family, cd.low)},
                 {"high", position_json(f.family, cd.high)},
                 {"seeds", cd.seeds}};
    }
    fj["critical_difficulty"] = crit;
    Json pairs = Json::array();
    for (const auto& p : f.pairs) {
      pairs.push_back({{"variant", p.variant},
                       {"reference", p.reference},
                       {"difference_positions", p.critical ? num(p.critical->estimate) : Json(nullptr)},
                       {"low", p.critical ? num(p.critical->low) : Json(nullptr)},
                       {"high", p.critical ? num(p.critical->high) : Json(nullptr)},
                       {"verdict", p.verdict}});
    }
    fj["paired"] = pairs;
    fams.push_back(fj);
  }
  j["families"] = fams;
  return j;
}

std::string stress_figure(const StressFamilyResult& f, const std::vector<std::string>& variants, double confidence) {
  LineChart chart;
  chart.title = f.family.name + ": collision rate against difficulty";
  chart.subtitle = f.family.description + " (bands: Wilson " + fmt(100.0 * confidence, 0) + " %)";
  chart.x_label = f.family.label + " (easy to hard: " + f.family.levels.front() + " -> " + f.family.levels.back() + ")";
  chart.y_label = "runs with an ego collision";
  chart.y_min = 0.0;
  chart.y_max = 1.0;
  for (std::size_t v = 0; v < variants.size(); ++v) {
    LineSeries line, low, high;
    line.name = low.name = high.name = variants[v];
    line.legend_group = low.legend_group = high.legend_group = variants[v];
    line.color = low.color = high.color = kColors[v % (sizeof kColors / sizeof kColors[0])];
    line.markers = true;
    low.dash = high.dash = "3,3";
    low.opacity = high.opacity = 0.45;
    low.width = high.width = 1.0;
    for (std::size_t l = 0; l < f.family.levels.size(); ++l) {
      const StressCell& c = cell(f, l, v, variants.size());
      line.points.push_back({c.value, c.rate.rate});
      low.points.push_back({c.value, c.rate.low});
      high.points.push_back({c.value, c.rate.high});
    }
    chart.series.push_back(line);
    chart.series.push_back(low);
    chart.series.push_back(high);
  }
  LineSeries half;
  half.name = "50 %";
  half.color = "#000000";
  half.dash = "6,4";
  half.width = 1.0;
  half.points = {{f.family.level_values.front(), 0.5}, {f.family.level_values.back(), 0.5}};
  chart.series.push_back(half);
  return render_line_chart(chart);
}

std::string stress_summary_text(const StressResult& r) {
  std::string s;
  for (const auto& f : r.families) {
    s += f.family.name + " (" + f.family.parameter + "), critical difficulty:";
    for (const auto& [v, c] : f.critical) s += "  " + v + " " + critical_text(f.family, c);
    s += "\n";
  }
  return s;
}

std::vector<std::string> write_stress_report(const std::string& dir, const StressConfig& c, const StressResult& r,
                                             const Json& provenance) {
  const fs::path root(dir);
  fs::create_directories(root / "figures");
  std::vector<std::string> written = {"stress.json", "stress.md", "stress.html"};
  write_text_file_atomic((root / "stress.json").string(), dump_json(stress_json(c, r, provenance)) + "\n");

  const std::string prov = "trajfuse " + provenance.value("trajfuse_version", std::string()) + " (commit " +
                           provenance.value("git_commit", std::string()) + "), config " +
                           provenance.value("config_file", std::string());
  std::string vs;
  for (const auto& v : r.variants) vs += " " + v;
  std::string md = "# trajfuse stress study\n\n- " + prov + "\n- " + std::to_string(r.families.size()) +
                   " families, " + std::to_string(r.seeds.size()) + " seeds per level, variants:" + vs + ", " +
                   fmt(c.duration, 0) + " s per run\n- checkpoints: " +
                   provenance.value("baseline_checkpoint", std::string()) + ", " +
                   provenance.value("fusion_checkpoint", std::string()) + "\n\n";
  // Its style is the report style without figure captions (html_page.hpp).
  const char* css =
      "body{font-family:\"DejaVu Sans\",Arial,Helvetica,sans-serif;margin:2em auto;max-width:1100px;color:#222;"
      "padding:0 1em}\ntable{border-collapse:collapse;margin:1em 0 .3em}\ncaption{text-align:left;font-weight:bold;"
      "padding:.3em 0}\nth,td{border:1px solid #ccc;padding:.25em .6em}\ntd{text-align:right;font-variant-numeric:"
      "tabular-nums}\nthead th{background:#f2f2f2}\ntbody th{text-align:left;font-weight:normal}\n.note{color:#555;"
      "font-size:.9em;margin:0 0 1.2em}\nsvg{max-width:100%;height:auto}\n";
  std::string html =
      "<h1>trajfuse stress study</h1>\n<ul>\n<li>" + xml_escape(prov) + "</li>\n<li>" +
      std::to_string(r.families.size()) + " families, " + std::to_string(r.seeds.size()) +
      " seeds per level, variants:" + xml_escape(vs) + "</li>\n</ul>\n";
  for (const auto& f : r.families) {
    const std::string file = "figures/stress_" + f.family.name + ".svg";
    const std::string svg = stress_figure(f, r.variants, r.confidence);
    write_text_file_atomic((root / file).string(), svg);
    written.push_back(file);
    md += "## " + f.family.name + "\n\n" + f.family.description + " Difficulty: `" + f.family.parameter + "` (" +
          f.family.label + "), levels easy to hard.\n\n![" + f.family.name + "](" + file + ")\n\n";
    html += "<h2>" + xml_escape(f.family.name) + "</h2>\n<p>" + xml_escape(f.family.description) + " Difficulty: <code>" +
            xml_escape(f.family.parameter) + "</code></p>\n";
    html += "<figure>\n" + inline_svg(svg) + "</figure>\n";
    for (const auto& t : family_tables(f, r.variants)) {
      md += render_markdown_table(t);
      html += html_table(t);
    }
  }
  write_text_file_atomic((root / "stress.md").string(), md);
  write_text_file_atomic((root / "stress.html").string(), html_page("trajfuse stress study", css, html));
  return written;
}

}  // namespace trajfuse::sim
