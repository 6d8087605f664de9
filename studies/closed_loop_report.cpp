#include "studies/closed_loop_report.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <map>

#include "formats/csv_field.hpp"
#include "eval/svg.hpp"
#include "formats/tracks_csv.hpp"
#include "predictor/errors.hpp"
#include "predictor/json_io.hpp"

namespace trajfuse::sim {

namespace fs = std::filesystem;

namespace {

// The figure's window around the encounter, s (presentation only).
constexpr double kSecondsBefore = 4.0;
constexpr double kSecondsAfter = 2.0;

std::string fmt(double v, int decimals) {
  if (!std::isfinite(v)) return "n/a";
  char buf[48];
  std::snprintf(buf, sizeof buf, "%.*f", decimals, v);
  return buf;
}
std::string fmt(const std::optional<double>& v, int decimals) { return v ? fmt(*v, decimals) : "n/a"; }

std::string fmt_ci(const std::optional<Interval>& iv) {
  if (!iv) return "n/a";
  return fmt(iv->estimate, 2) + " [" + fmt(iv->low, 2) + ", " + fmt(iv->high, 2) + "]";
}

}  // namespace

namespace {

const RunRecord* find_run(const std::vector<RunRecord>& runs, const std::string& scenario, const std::string& variant,
                          std::uint64_t seed) {
  for (const auto& r : runs) {
    const RunKey& k = r.metrics.key;
    if (k.scenario == scenario && k.variant == variant && k.seed == seed) return &r;
  }
  return nullptr;
}

// Corners of a vehicle's rectangle, closed (5 points).
std::vector<Point2> footprint(double x, double y, double heading, double length, double width) {
  const double c = std::cos(heading), s = std::sin(heading);
  const double hl = length / 2, hw = width / 2;
  std::vector<Point2> pts;
  for (const auto& [a, b] : {std::pair{hl, hw}, {-hl, hw}, {-hl, -hw}, {hl, -hw}, {hl, hw}}) {
    pts.emplace_back(x + a * c - b * s, y + a * s + b * c);
  }
  return pts;
}

const Track* find_track(const TrackSet& tracks, const std::string& agent, std::int64_t t_ms) {
  // A vehicle's track can be split at gaps: take the piece covering t.
  const Track* best = nullptr;
  for (const auto& tr : tracks) {
    if (tr.agent != agent || tr.points.empty()) continue;
    if (!best) best = &tr;
    if (tr.points.front().t_ms <= t_ms && t_ms <= tr.points.back().t_ms) return &tr;
  }
  return best;
}

std::string safe_file_part(const std::string& name) {
  std::string s = name;
  for (char& c : s) {
    if (!(std::isalnum(static_cast<unsigned char>(c)) || c == '_' || c == '-' || c == '.')) c = '_';
  }
  return s;
}

}  // namespace

std::string events_csv(const std::vector<StudyEvent>& events) {
  std::string s = std::string(kEventsCsvHeader) + "\n";
  for (const auto& e : events) {
    append_csv_field(s, e.scenario);
    s += "," + std::to_string(e.seed) + ",";
    append_csv_field(s, e.variant);
    s += "," + e.kind + ",";
    append_csv_field(s, e.ego);
    s += ",";
    append_csv_field(s, e.other);
    s += ",";
    append_double(s, e.start);
    s += ",";
    append_double(s, e.end);
    s += e.caught ? ",1," : ",0,";
    if (e.lead_time) append_double(s, *e.lead_time);
    s += "\n";
  }
  return s;
}

std::vector<TextTable> closed_loop_tables(const StudyAggregate& a) {
  std::vector<TextTable> out;
  for (const auto& sc : a.scenarios) {
    TextTable t;
    t.title = "Closed-loop outcomes: " + sc;
    t.header = {"Variant", "Runs", "Ego km", "Collisions", "per 100 km", "Hard brakes", "per 100 km",
                "Progress per ego (m)", "Min TTC (s)", "Max DRAC (m/s^2)", "Min PET (s)"};
    TextTable w;
    w.title = "Collision warnings in closed loop: " + sc;
    w.header = {"Variant", "Tick precision", "Tick recall", "Tick F1", "False warnings per hour",
                "Conflict events caught", "Median lead time (s)", "Ego collisions warned"};
    for (const auto& s : a.summaries) {
      if (s.scenario != sc) continue;
      std::string runs = std::to_string(s.seeds.size());
      if (!s.missing_seeds.empty()) runs += " (" + std::to_string(s.missing_seeds.size()) + " missing)";
      t.rows.push_back({s.variant, runs, fmt(s.ego_distance_m / 1000.0, 2), std::to_string(s.collisions),
                        fmt(per_100km(static_cast<double>(s.collisions), s.ego_distance_m), 2),
                        std::to_string(s.hard_brakes),
                        fmt(per_100km(static_cast<double>(s.hard_brakes), s.ego_distance_m), 2),
                        fmt(s.egos > 0 ? s.progress_m / s.egos : NAN, 1), fmt(s.min_ttc, 2), fmt(s.max_drac, 2),
                        fmt(s.min_pet, 2)});
      const WarningMetrics& m = s.warnings;
      w.rows.push_back({s.variant, fmt(m.precision, 3), fmt(m.recall, 3), fmt(m.f1, 3),
                        fmt(m.false_warnings_per_hour, 1),
                        std::to_string(m.caught) + " / " + std::to_string(m.events), fmt(m.lead.median, 2),
                        std::to_string(s.ego_collisions.warned) + " / " + std::to_string(s.ego_collisions.count)});
    }
    t.note = "Collisions: distinct pairs involving an ego from SUMO's collision list; hard brakes: ego "
             "accelerations below the threshold, a run of steps counted once; per 100 km of ego driving. "
             "SSM extremes over all runs (n/a: none measured).";
    w.note = "Ticks: (ego, other within the radius) pairs every tick, predicted = the variant's prediction "
             "against the nominal plan, true = the recorded futures. An event is caught when the warning "
             "is in force at its first tick.";
    out.push_back(std::move(t));
    out.push_back(std::move(w));
  }
  if (!a.comparisons.empty()) {
    TextTable c;
    c.title = "Paired comparisons over the same seeds (variant minus reference)";
    c.header = {"Scenario", "Comparison", "Seeds", "Collisions", "Delta collisions per 100 km [95 % CI]",
                "Hard brakes", "Delta hard brakes per 100 km [95 % CI]"};
    for (const auto& p : a.comparisons) {
      c.rows.push_back({p.scenario, p.variant + " vs " + p.reference, std::to_string(p.seeds.size()),
                        std::to_string(p.collisions_variant) + " vs " + std::to_string(p.collisions_reference),
                        fmt_ci(p.collisions_per_100km_difference),
                        std::to_string(p.hard_brakes_variant) + " vs " + std::to_string(p.hard_brakes_reference),
                        fmt_ci(p.hard_brakes_per_100km_difference)});
    }
    c.note = "Rates are sums over the paired seeds; intervals: percentile bootstrap over seeds (" +
             std::to_string(a.scoring.bootstrap_resamples) + " resamples, seed " +
             std::to_string(a.scoring.bootstrap_seed) + "), both variants resampled with the same seeds.";
    out.push_back(std::move(c));
  }
  return out;
}

std::vector<std::string> closed_loop_verdicts(const StudyAggregate& a) {
  std::vector<std::string> out;
  for (const auto& sc : a.scenarios) {
    std::vector<const PairedComparison*> cmp;
    for (const auto& p : a.comparisons) {
      if (p.scenario == sc) cmp.push_back(&p);
    }
    if (cmp.size() < 2) {
      out.push_back(sc + ": no verdict (needs the variants fused, baseline and cv).");
      continue;
    }
    bool fewer = true, no_more_braking = true;
    std::string numbers;
    for (const auto* p : cmp) {
      const auto& c = p->collisions_per_100km_difference;
      const auto& h = p->hard_brakes_per_100km_difference;
      fewer = fewer && c && c->high < 0.0;
      no_more_braking = no_more_braking && h && h->low <= 0.0;
      numbers += "; vs " + p->reference + ": collisions " + std::to_string(p->collisions_variant) + " vs " +
                 std::to_string(p->collisions_reference) + ", delta per 100 km " + fmt_ci(c) +
                 ", hard brakes delta per 100 km " + fmt_ci(h);
    }
    const std::string verdict =
        fewer && no_more_braking
            ? "fused has fewer collisions than baseline and cv (95 % intervals below 0) at no more hard braking"
            : fewer ? "fused has fewer collisions than baseline and cv, but brakes hard more often"
                    : "not shown: fused does not have fewer collisions than both baseline and cv with 95 % confidence";
    out.push_back(sc + ": " + verdict + " (" + std::to_string(cmp.front()->seeds.size()) + " paired seeds" + numbers +
                  ").");
  }
  return out;
}

std::optional<Encounter> pick_encounter(const StudyAggregate& a, const std::vector<RunRecord>& runs,
                                        const std::string& scenario) {
  std::optional<Encounter> first_warning;
  for (const auto& v : a.variants) {
    for (std::uint64_t seed : a.seeds) {
      const RunRecord* r = find_run(runs, scenario, v, seed);
      if (!r) continue;
      for (const auto& e : a.events) {
        if (e.kind != "collision" || e.scenario != scenario || e.variant != v || e.seed != seed) continue;
        Encounter enc{r->metrics.key, r->dir, e.ego, e.other, e.start, true, std::nullopt};
        if (e.lead_time) enc.warning_time = e.start - *e.lead_time;
        return enc;
      }
      if (first_warning) continue;
      const RunTick* best = nullptr;
      for (const auto& t : r->ticks) {
        if (t.warning && (!best || t.t < best->t)) best = &t;
      }
      if (best) first_warning = Encounter{r->metrics.key, r->dir, best->ego, best->other, best->t, false, best->t};
    }
  }
  return first_warning;
}

Figure encounter_figure(const Encounter& e, double before, double after) {
  const TrackSet tracks = read_tracks_csv((fs::path(e.dir) / "tracks.csv").string());
  const auto t_ms = static_cast<std::int64_t>(std::llround(e.time * 1000.0));
  const auto lo = t_ms - static_cast<std::int64_t>(std::llround(before * 1000.0));
  const auto hi = t_ms + static_cast<std::int64_t>(std::llround(after * 1000.0));
  // -1: no warning (track times are >= 0).
  const std::int64_t warn_ms = e.warning_time ? std::llround(*e.warning_time * 1000.0) : -1;

  LineChart chart;
  chart.title = "Encounter: " + e.run.scenario + ", " + e.run.variant + ", seed " + std::to_string(e.run.seed);
  chart.subtitle = "ego " + e.ego + " and " + e.other + ": " + (e.collision ? "collision" : "first warning") +
                   " at t = " + fmt(e.time, 1) + " s" +
                   (e.warning_time && e.collision ? ", warned from t = " + fmt(*e.warning_time, 1) + " s"
                    : e.collision                 ? ", no warning"
                                                  : "");
  chart.x_label = "x (m)";
  chart.y_label = "y (m)";
  chart.equal_aspect = true;
  const struct {
    const std::string& id;
    const char* name;
    const char* color;
  } who[] = {{e.ego, "ego", "#1f77b4"}, {e.other, "other", "#ff7f0e"}};
  bool any = false;
  for (const auto& w : who) {
    const Track* tr = find_track(tracks, w.id, t_ms);
    if (!tr) continue;
    LineSeries path;
    path.name = std::string(w.name) + " path";
    path.color = w.color;
    path.width = 1.0;
    path.dash = "4 3";
    path.opacity = 0.8;
    for (const auto& p : tr->points) {
      if (p.t_ms < lo || p.t_ms > hi) continue;
      path.points.emplace_back(p.x, p.y);
      const double frac = static_cast<double>(p.t_ms - lo) / static_cast<double>(std::max<std::int64_t>(hi - lo, 1));
      const bool at_warning = warn_ms >= 0 && p.t_ms == warn_ms;
      const bool at_event = p.t_ms == t_ms;
      LineSeries box;
      box.points = footprint(p.x, p.y, p.heading.value_or(0.0), p.length.value_or(4.5), p.width.value_or(1.8));
      if (at_warning) {
        box.name = box.legend_group = "first warning, t = " + fmt(*e.warning_time, 1) + " s";
        box.color = "#d62728";
        box.width = 2.5;
      } else {
        // The legend shows the group's key: one entry per vehicle.
        box.name = box.legend_group = std::string(w.name) + ", every 0.5 s";
        box.color = w.color;
        box.width = at_event ? 2.5 : 1.2;
        box.opacity = 0.25 + 0.75 * frac;  // later footprints darker
      }
      chart.series.push_back(std::move(box));
      any = true;
    }
    if (path.points.size() > 1) chart.series.push_back(std::move(path));
  }
  if (!any) {
    throw InputError((fs::path(e.dir) / "tracks.csv").string() + ": no track points of " + e.ego + " or " + e.other +
                     " near t = " + fmt(e.time, 1) + " s");
  }
  Figure f;
  f.file = "figures/encounter_" + safe_file_part(e.run.scenario) + ".svg";
  f.title = "Encounter in " + e.run.scenario;
  f.caption = "Footprints of the ego (blue) and the other vehicle (orange) every 0.5 s from " + fmt(before, 0) +
              " s before to " + fmt(after, 0) + " s after the " + (e.collision ? "collision" : "first warning") +
              " (later = darker; the " + (e.collision ? "collision" : "warning") +
              " instant drawn thicker), red: both at the first warning. Run folder (replayable): runs/" + run_label(e.run) + ".";
  f.svg = render_line_chart(chart);
  return f;
}

std::string closed_loop_markdown(const StudyAggregate& a, const std::vector<Figure>& figures,
                                 const std::string& provenance) {
  std::string s = "# trajfuse closed-loop study\n\n";
  s += "- " + provenance + "\n";
  s += "- scenarios: " + std::to_string(a.scenarios.size()) + ", variants:";
  for (const auto& v : a.variants) s += " " + v;
  s += ", seeds: " + std::to_string(a.seeds.size()) + "\n";
  if (!a.failed_runs.empty()) {
    s += "- missing runs (failed or not finished, left out of every number): " + std::to_string(a.failed_runs.size()) + "\n";
  }
  s += "\n## Verdict\n\n";
  for (const auto& v : closed_loop_verdicts(a)) s += "- " + v + "\n";
  s += "\n";
  for (const auto& t : closed_loop_tables(a)) s += render_markdown_table(t);
  s += "## Encounters\n\n";
  if (figures.empty()) s += "No warning and no collision in any run: no encounter to show.\n\n";
  for (const auto& f : figures) s += "![" + f.title + "](" + f.file + ")\n\n" + f.caption + "\n\n";
  return s;
}

std::string closed_loop_html(const StudyAggregate& a, const std::vector<Figure>& figures,
                             const std::string& provenance) {
  // Self-contained like report.html: inline CSS and SVG only.
  std::string s = "<h1>trajfuse closed-loop study</h1>\n<ul>\n";
  s += "<li>" + xml_escape(provenance) + "</li>\n";
  std::string vs;
  for (const auto& v : a.variants) vs += " " + v;
  s += "<li>scenarios: " + std::to_string(a.scenarios.size()) + ", variants:" + xml_escape(vs) +
       ", seeds: " + std::to_string(a.seeds.size()) + "</li>\n";
  if (!a.failed_runs.empty()) {
    s += "<li>missing runs (failed or not finished, left out of every number): " +
         std::to_string(a.failed_runs.size()) + "</li>\n";
  }
  s += "</ul>\n<h2>Verdict</h2>\n<ul>\n";
  for (const auto& v : closed_loop_verdicts(a)) s += "<li>" + xml_escape(v) + "</li>\n";
  s += "</ul>\n";
  for (const auto& t : closed_loop_tables(a)) s += html_table(t);
  s += "<h2>Encounters</h2>\n";
  if (figures.empty()) s += "<p>No warning and no collision in any run: no encounter to show.</p>\n";
  for (const auto& f : figures) {
    s += "<figure>\n" + inline_svg(f.svg) + "<figcaption>" + xml_escape(f.caption) + "</figcaption>\n</figure>\n";
  }
  return html_page("trajfuse closed-loop study", kReportCss, s);
}

std::vector<std::string> write_closed_loop_report(const std::string& dir, const StudyAggregate& a,
                                                  const std::vector<RunRecord>& runs, const std::string& provenance) {
  const fs::path root(dir);
  std::vector<Figure> figures;
  for (const auto& sc : a.scenarios) {
    if (const auto enc = pick_encounter(a, runs, sc)) figures.push_back(encounter_figure(*enc, kSecondsBefore, kSecondsAfter));
  }
  std::vector<std::string> written = {"closed_loop.json", "events.csv", "closed_loop.md", "closed_loop.html"};
  write_text_file_atomic((root / "closed_loop.json").string(), dump_json(closed_loop_json(a)) + "\n");
  write_text_file_atomic((root / "events.csv").string(), events_csv(a.events));
  if (!figures.empty()) fs::create_directories(root / "figures");
  for (const auto& f : figures) {
    write_text_file_atomic((root / f.file).string(), f.svg);
    written.push_back(f.file);
  }
  write_text_file_atomic((root / "closed_loop.md").string(), closed_loop_markdown(a, figures, provenance));
  write_text_file_atomic((root / "closed_loop.html").string(), closed_loop_html(a, figures, provenance));
  return written;
}

}  // namespace trajfuse::sim
