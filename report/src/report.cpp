#include "explora/report/report.h"

#include <filesystem>
#include <fstream>
#include <stdexcept>

#include "explora/report/html_report.h"
#include "explora/report/pdf_report.h"
#include "explora/report/report_json.h"

namespace explora::report {

namespace {

void write_text(const std::filesystem::path& path, const std::string& text) {
  std::ofstream out(path, std::ios::binary);
  out << text;
  out.close();
  if (!out) throw std::runtime_error(path.string() + ": cannot write");
}

}  // namespace

Report build_report(const ReportOptions& options) {
  Report r;
  r.title = options.title;
  r.data = load_dataset(options.databases, options.load);
  r.groups = aggregate(r.data);
  r.comparisons = compare_strategies(r.data, r.groups, options.comparison);
  r.ranking = rank_strategies(r.groups, r.comparisons);
  if (!options.baseline.empty()) {
    r.baseline_data = load_dataset({options.baseline}, options.load);
    r.baseline_groups = aggregate(*r.baseline_data);
    r.baseline = compare_with_baseline(r.groups, r.baseline_groups);
  }
  r.figures = make_figures(r.data, r.groups);
  r.pictures = choose_representatives(r.data, r.groups);
  return r;
}

ReportFiles write_report(Report& report, const std::string& dir, const PictureOptions& pictures) {
  namespace fs = std::filesystem;
  ReportFiles files;
  fs::create_directories(fs::path(dir) / "charts");
  for (const Figure& f : report.figures) {
    const std::string name = "charts/" + f.id + ".svg";
    write_chart_svg(f.chart, (fs::path(dir) / name).string(), kChartWidth, kChartHeight);
    files.assets.push_back(name);
  }
  report.video = draw_pictures(report.pictures, dir, pictures);
  for (const Picture& p : report.pictures)
    for (const std::string* f : {&p.thumbnail, &p.viewer})
      if (!f->empty()) files.assets.push_back(*f);
  if (!report.video.path.empty()) files.assets.push_back(report.video.path);
  report.pdf_pages = write_pdf_report(report, (fs::path(dir) / files.pdf).string(), dir);
  write_text(fs::path(dir) / files.html, html_report(report));
  write_text(fs::path(dir) / files.json, report_to_json(report).dump(2) + "\n");
  return files;
}

}  // namespace explora::report
