#pragma once
// The one HTML page shell of trajfuse's reports (evaluation report.html, the
// closed-loop study's closed_loop.html, the run's report.html): a
// self-contained page, inline CSS and SVG only, no scripts, fonts, images
// from elsewhere or links out; and the table and figure pieces they share.
#include <string>

#include "eval/report.hpp"

namespace trajfuse {

// The style of the evaluation and closed-loop reports (tables with captions
// and notes, figures with captions, SVG scaled to the page).
extern const char* const kReportCss;

// <!DOCTYPE html> ... <title>title</title><style>css</style></head><body>
// body</body></html>; `title` as given (callers pass plain text), `css` and
// `body` as HTML.
std::string html_page(const std::string& title, const std::string& css, const std::string& body);

// A table: caption, header, first column as row headers, the note under it.
std::string html_table(const TextTable& t);

// The <svg> element of a figure file, without its XML declaration.
std::string inline_svg(const std::string& file_text);

}  // namespace trajfuse
