#include "eval/html_page.hpp"

#include "eval/svg.hpp"

namespace trajfuse {

const char* const kReportCss =
    "body{font-family:\"DejaVu Sans\",Arial,Helvetica,sans-serif;margin:2em auto;max-width:1100px;color:#222;padding:0 1em}\n"
    "table{border-collapse:collapse;margin:1em 0 .3em}\n"
    "caption{text-align:left;font-weight:bold;padding:.3em 0}\n"
    "th,td{border:1px solid #ccc;padding:.25em .6em}\n"
    "td{text-align:right;font-variant-numeric:tabular-nums}\n"
    "thead th{background:#f2f2f2}\ntbody th{text-align:left;font-weight:normal}\n"
    ".note{color:#555;font-size:.9em;margin:0 0 1.2em}\n"
    "figure{margin:1.5em 0}\nfigcaption{color:#444;font-size:.9em;max-width:800px}\n"
    "svg{max-width:100%;height:auto}\n";

std::string html_page(const std::string& title, const std::string& css, const std::string& body) {
  return "<!DOCTYPE html>\n<html lang=\"en\">\n<head>\n<meta charset=\"utf-8\">\n<title>" + title +
         "</title>\n<style>\n" + css + "</style>\n</head>\n<body>\n" + body + "</body>\n</html>\n";
}

std::string html_table(const TextTable& t) {
  std::string s = "<table>\n<caption>" + xml_escape(t.title) + "</caption>\n<thead><tr>";
  for (const auto& h : t.header) s += "<th>" + xml_escape(h) + "</th>";
  s += "</tr></thead>\n<tbody>\n";
  for (const auto& row : t.rows) {
    s += "<tr>";
    for (std::size_t c = 0; c < row.size(); ++c) {
      s += (c == 0 ? "<th scope=\"row\">" : "<td>") + xml_escape(row[c]) + (c == 0 ? "</th>" : "</td>");
    }
    s += "</tr>\n";
  }
  s += "</tbody>\n</table>\n";
  if (!t.note.empty()) s += "<p class=\"note\">" + xml_escape(t.note) + "</p>\n";
  return s;
}

std::string inline_svg(const std::string& file_text) {
  const auto start = file_text.find("<svg");
  return start == std::string::npos ? file_text : file_text.substr(start);
}

}  // namespace trajfuse
