#pragma once
// What a closed-loop study writes besides closed_loop.json: events.csv, the
// report section (closed_loop.md, self-contained closed_loop.html) with the
// comparison tables, and one encounter figure per scenario
// (figures/encounter_<scenario>.svg: ego and other footprints over time
// around the first collision, else the first warning, warning marked).
#include <optional>
#include <string>
#include <vector>

#include "eval/html_page.hpp"  // html_table, which the stress report also uses
#include "eval/report.hpp"
#include "studies/closed_loop_study_runs.hpp"
#include "studies/closed_loop_study_stats.hpp"

namespace trajfuse::sim {

inline constexpr const char* kEventsCsvHeader = "scenario,seed,variant,kind,ego,other,start,end,caught,lead_time";

// events.csv text: the header, then one line per event, numbers with 17 significant digits.
std::string events_csv(const std::vector<StudyEvent>& events);

// Outcome, warning and paired-comparison tables.
std::vector<TextTable> closed_loop_tables(const StudyAggregate& a);

// One sentence per scenario: whether fused had fewer collisions than baseline
// and cv at no more hard braking, with the numbers (or what is missing).
std::vector<std::string> closed_loop_verdicts(const StudyAggregate& a);

// The encounter the figure shows.
struct Encounter {
  RunKey run;
  std::string dir;       // the run folder (tracks.csv)
  std::string ego, other;
  double time = 0.0;     // collision time, or the first warning's tick
  bool collision = false;
  std::optional<double> warning_time;  // first tick of the warning run in force then
};

// The scenario's encounter: the first collision involving an ego over the
// variants in the order asked and ascending seeds; else the first warning. nullopt: none.
std::optional<Encounter> pick_encounter(const StudyAggregate& a, const std::vector<RunRecord>& runs,
                                        const std::string& scenario);

// The figure of an encounter from its run's tracks.csv: footprints every
// 0.5 s from `before` seconds ahead of it to `after` seconds past it.
Figure encounter_figure(const Encounter& e, double before, double after);

std::string closed_loop_markdown(const StudyAggregate& a, const std::vector<Figure>& figures,
                                 const std::string& provenance);
std::string closed_loop_html(const StudyAggregate& a, const std::vector<Figure>& figures,
                             const std::string& provenance);

// Writes closed_loop.json, events.csv, closed_loop.md, closed_loop.html and
// figures/ into `dir`, each atomically. The caller writes manifest.json last.
// Returns the relative paths written.
std::vector<std::string> write_closed_loop_report(const std::string& dir, const StudyAggregate& a,
                                                  const std::vector<RunRecord>& runs, const std::string& provenance);

}  // namespace trajfuse::sim
