// A comparison report of one or many stores: everything computed once (aggregates, comparisons,
// ranking, baseline changes, figures, representative pictures), then written as DIR/index.html
// with its assets, DIR/report.pdf and DIR/report.json (the numbers, for machines and tests).
#pragma once

#include <optional>
#include <string>
#include <vector>

#include "explora/report/aggregate.h"
#include "explora/report/baseline.h"
#include "explora/report/comparison.h"
#include "explora/report/dataset.h"
#include "explora/report/figures.h"
#include "explora/report/pictures.h"
#include "explora/report/ranking.h"

namespace explora::report {

struct ReportOptions {
  std::string title = "explora comparison report";
  std::vector<std::string> databases;  // one or many stores
  std::string baseline;                // an earlier campaign's store; empty: none
  ComparisonOptions comparison;
  PictureOptions pictures;
  LoadOptions load;
};

struct Report {
  std::string title;
  Dataset data;
  std::vector<GroupAggregate> groups;
  std::vector<Comparison> comparisons;
  std::vector<RankingRow> ranking;
  std::optional<Dataset> baseline_data;
  std::vector<GroupAggregate> baseline_groups;
  BaselineComparison baseline;
  std::vector<Figure> figures;
  std::vector<Picture> pictures;
  Video video;
  std::vector<std::string> pdf_pages;  // the title of each PDF page, filled by write_pdf_report
};

/// Reads the stores and computes everything but the pictures. Throws InputError for an
/// unreadable store.
Report build_report(const ReportOptions& options);

/// What write_report wrote, relative to the report directory.
struct ReportFiles {
  std::string html = "index.html", pdf = "report.pdf", json = "report.json";
  std::vector<std::string> assets;  // charts, thumbnails, the video
};

/// Writes DIR/index.html (charts as SVG in DIR/charts/, pictures in DIR/pictures/), DIR/report.pdf
/// and DIR/report.json, creating DIR. Throws std::runtime_error naming a file it cannot write.
ReportFiles write_report(Report& report, const std::string& dir, const PictureOptions& pictures = {});

}  // namespace explora::report
