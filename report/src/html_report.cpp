#include "explora/report/html_report.h"

#include <fmt/format.h>

#include <algorithm>
#include <map>

#include "explora/report/format.h"
#include "explora/report/tables.h"

namespace explora::report {

namespace {

constexpr const char* kStyle = R"css(
body { font-family: "DejaVu Sans", Helvetica, Arial, sans-serif; margin: 2em auto; max-width: 1200px; color: #111; }
h1 { font-size: 1.7em; } h2 { border-bottom: 1px solid #ccc; padding-bottom: 0.2em; margin-top: 2em; }
table { border-collapse: collapse; font-size: 0.82em; margin: 0.5em 0 1em; }
th, td { border: 1px solid #ccc; padding: 0.2em 0.45em; }
th { background: #f0f2f5; } td.num { text-align: right; font-variant-numeric: tabular-nums; }
tr.flag td { background: #fff1c2; font-weight: bold; }
p.note { color: #444; font-size: 0.9em; max-width: 60em; }
figure { margin: 1em 0 2em; } figcaption { color: #444; font-size: 0.9em; max-width: 60em; }
figure img { max-width: 100%; height: auto; border: 1px solid #eee; }
.thumbs { display: flex; flex-wrap: wrap; gap: 1em; } .thumbs figure { width: 400px; margin: 0; }
li.clear { font-weight: bold; } nav ul { columns: 2; }
)css";

std::string table_html(const Table& t) {
  std::string out = fmt::format("<h2 id=\"{}\">{}</h2>\n", html_escape(t.id), html_escape(t.title));
  if (!t.note.empty()) out += fmt::format("<p class=\"note\">{}</p>\n", html_escape(t.note));
  if (t.rows.empty()) return out + "<p>None.</p>\n";
  out += "<table>\n<thead><tr>";
  for (const std::string& h : t.header) out += "<th>" + html_escape(h) + "</th>";
  out += "</tr></thead>\n<tbody>\n";
  for (std::size_t r = 0; r < t.rows.size(); ++r) {
    const bool flag = r < t.flagged.size() && t.flagged[r];
    out += flag ? "<tr class=\"flag\">" : "<tr>";
    for (std::size_t c = 0; c < t.rows[r].size(); ++c)
      out += fmt::format("<td{}>{}</td>", c < t.numeric.size() && t.numeric[c] ? " class=\"num\"" : "", html_escape(t.rows[r][c]));
    out += "</tr>\n";
  }
  return out + "</tbody>\n</table>\n";
}

}  // namespace

std::string html_report(const Report& r) {
  std::string out;
  out += "<!DOCTYPE html>\n<html lang=\"en\">\n<head>\n<meta charset=\"utf-8\">\n";
  out += fmt::format("<title>{}</title>\n<style>{}</style>\n</head>\n<body>\n", html_escape(r.title), kStyle);
  out += fmt::format("<h1>{}</h1>\n", html_escape(r.title));
  int failed = 0;
  for (const TrialRow& t : r.data.trials) failed += t.status == "failed";
  out += fmt::format("<p>{} trials ({} failed) in {} groups, read from:</p>\n<ul>\n", r.data.trials.size(), failed, r.groups.size());
  for (const std::string& s : r.data.sources) out += "<li><code>" + html_escape(s) + "</code></li>\n";
  out += "</ul>\n";
  if (const std::string builds = describe_code_versions(r.data); !builds.empty())
    out += fmt::format("<p{}>{}</p>\n", r.data.code_versions.size() > 1 ? " class=\"note\"" : "", html_escape(builds));
  if (r.data.running_skipped || r.data.duplicates_skipped)
    out += fmt::format("<p class=\"note\">Left out: {} trials still running, {} trial ids already read from an earlier database.</p>\n",
                       r.data.running_skipped, r.data.duplicates_skipped);
  if (r.baseline_data)
    out += fmt::format("<p><strong>Baseline:</strong> {} value{} changed beyond the baseline's 95% interval (see <a href=\"#baseline\">changes</a>).</p>\n",
                       r.baseline.changed_count(), r.baseline.changed_count() == 1 ? "" : "s");

  out += "<nav><h2>Contents</h2><ul>\n<li><a href=\"#findings\">Findings</a></li>\n<li><a href=\"#ranking\">Ranking</a></li>\n"
         "<li><a href=\"#exploration\">Aggregates: exploration</a></li>\n<li><a href=\"#mapping\">Aggregates: mapping</a></li>\n"
         "<li><a href=\"#consistency\">Aggregates: consistency and data association</a></li>\n"
         "<li><a href=\"#charts\">Charts</a></li>\n<li><a href=\"#pictures\">Pictures</a></li>\n";
  if (r.baseline_data) out += "<li><a href=\"#baseline\">Changes against the baseline</a></li>\n";
  out += "<li><a href=\"#tests\">Pairwise tests</a></li>\n<li><a href=\"#failed\">Failed trials</a></li>\n"
         "<li><a href=\"#method\">Method</a></li>\n</ul></nav>\n";

  out += "<h2 id=\"findings\">Findings</h2>\n";
  const auto found = findings(r);
  if (found.empty()) out += "<p>No comparison: each strategy needs at least two finished trials in the same scenario, SLAM back end and team size.</p>\n";
  std::map<std::string, std::vector<const Finding*>> by_section;
  std::vector<std::string> order;
  for (const Finding& f : found) {
    if (!by_section.count(f.section)) order.push_back(f.section);
    by_section[f.section].push_back(&f);
  }
  for (const std::string& section : order) {
    out += fmt::format("<h3>{}</h3>\n<ul>\n", html_escape(section));
    for (const Finding* f : by_section[section])
      out += fmt::format("<li{}>{}.</li>\n", f->clear ? " class=\"clear\"" : "", html_escape(f->sentence));
    out += "</ul>\n";
  }

  out += table_html(ranking_table(r));
  out += table_html(exploration_table(r));
  out += table_html(mapping_table(r));
  out += table_html(consistency_table(r));

  out += "<h2 id=\"charts\">Charts</h2>\n";
  std::string section;
  for (const Figure& f : r.figures) {
    if (f.section != section) out += fmt::format("<h3>{}</h3>\n", html_escape(section = f.section));
    out += fmt::format("<figure id=\"{0}\"><img src=\"charts/{0}.svg\" width=\"{1:.0f}\" height=\"{2:.0f}\" alt=\"{3}\">\n"
                       "<figcaption>{4}</figcaption></figure>\n",
                       html_escape(f.id), kChartWidth, kChartHeight, html_escape(chart_title(f.chart)), html_escape(f.caption));
  }

  const bool viewers = std::any_of(r.pictures.begin(), r.pictures.end(), [](const Picture& p) { return !p.viewer.empty(); });
  out += fmt::format("<h2 id=\"pictures\">Pictures</h2>\n<p class=\"note\">Final estimated map of a representative trial per "
                     "strategy (the finished trial closest to its group's median exploration time).{}</p>\n<div class=\"thumbs\">\n",
                     viewers ? " Each links to its viewer page, which replays the trial step by step in the browser, offline." : "");
  const MetricInfo& time = metric_info("exploration_time_s");
  for (const Picture& p : r.pictures) {
    const std::string caption = fmt::format("{}: trial {}, {}", p.key.label(), p.trial_id, format_value(p.exploration_time_s, time));
    // the viewer page replays the trial step by step (it holds JavaScript; this page does not)
    const std::string replay =
        p.viewer.empty() ? "" : fmt::format(" <a class=\"viewer\" href=\"{}\">Replay in the viewer</a>", html_escape(p.viewer));
    if (!p.thumbnail.empty()) {
      const std::string img = fmt::format("<img src=\"{}\" width=\"400\" height=\"250\" alt=\"final map of trial {}\">",
                                          html_escape(p.thumbnail), html_escape(p.trial_id));
      out += fmt::format("<figure>{}<figcaption>{}.{}</figcaption></figure>\n",
                         p.viewer.empty() ? img : fmt::format("<a href=\"{}\">{}</a>", html_escape(p.viewer), img),
                         html_escape(caption), replay);
    } else {
      out += fmt::format("<figure><figcaption>{} ({}).{}</figcaption></figure>\n", html_escape(caption),
                         html_escape(p.note.empty() ? "no thumbnail" : p.note), replay);
    }
  }
  out += "</div>\n";
  if (!r.video.path.empty())
    out += fmt::format("<h3>Video of trial {0}</h3>\n<video src=\"{1}\" controls width=\"640\" height=\"360\">"
                       "<a href=\"{1}\">video of trial {0}</a></video>\n",
                       html_escape(r.video.trial_id), html_escape(r.video.path));
  else if (!r.video.note.empty())
    out += fmt::format("<p class=\"note\">{}</p>\n", html_escape(r.video.note));

  if (r.baseline_data) {
    Table b = baseline_table(r);
    b.note += " Baseline: " + [&] {
      std::string s;
      for (const std::string& x : r.baseline_data->sources) s += (s.empty() ? "" : ", ") + x;
      return s;
    }() + ".";
    out += table_html(b);
    for (const GroupKey& k : r.baseline.only_current) out += "<p class=\"note\">New group: " + html_escape(k.label()) + "</p>\n";
    for (const GroupKey& k : r.baseline.only_baseline)
      out += "<p class=\"note\">Only in the baseline: " + html_escape(k.label()) + "</p>\n";
  }
  out += table_html(tests_table(r));
  out += table_html(failed_table(r));
  out += "<h2 id=\"method\">Method</h2>\n";
  for (const std::string& p : method_notes(r)) out += "<p class=\"note\">" + html_escape(p) + "</p>\n";
  out += "</body>\n</html>\n";
  return out;
}

}  // namespace explora::report
