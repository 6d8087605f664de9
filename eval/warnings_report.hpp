#pragma once
// The collision-warning section of the evaluate report (docs/evaluation.md
// "Collision warnings"): one table, one lead-time figure, or one line saying
// that no sample carries an ego future.
#include <optional>
#include <string>
#include <vector>

#include "eval/report.hpp"

namespace trajfuse {

// One row a variant: tick precision, recall, F1, false warnings per hour,
// events caught, median lead time. Empty when nothing was scored.
std::vector<TextTable> warning_tables(const Evaluation& ev);
// The sentence shown instead of the table when no sample has an ego future,
// or a summary of what was scored.
std::string warning_summary_line(const Evaluation& ev);
// figures/warning_lead_times.svg: lead-time histogram per variant; none
// without caught events.
std::optional<Figure> warning_lead_time_figure(const Evaluation& ev);

}  // namespace trajfuse
