#include "explora/report/pdf_report.h"

#include <cairo-pdf.h>
#include <fmt/format.h>

#include <algorithm>
#include <filesystem>
#include <sstream>
#include <stdexcept>

#include "explora/report/format.h"
#include "explora/report/tables.h"

namespace explora::report {

namespace {

constexpr double kPageWidth = 842, kPageHeight = 595;  // pt, A4 landscape
constexpr double kMargin = 36;
constexpr const char* kPdfFont = "DejaVu Sans";

class PdfWriter {
 public:
  PdfWriter(const std::string& path, std::string document_title) : path_(path), document_title_(std::move(document_title)) {
    surface_ = cairo_pdf_surface_create(path.c_str(), kPageWidth, kPageHeight);
    cr_ = cairo_create(surface_);
    cairo_pdf_surface_set_metadata(surface_, CAIRO_PDF_METADATA_TITLE, document_title_.c_str());
    cairo_pdf_surface_set_metadata(surface_, CAIRO_PDF_METADATA_CREATOR, "explora report");
  }
  ~PdfWriter() {
    if (cr_) cairo_destroy(cr_);
    if (surface_) cairo_surface_destroy(surface_);
  }
  PdfWriter(const PdfWriter&) = delete;
  PdfWriter& operator=(const PdfWriter&) = delete;

  cairo_t* cr() { return cr_; }
  double y() const { return y_; }
  void move(double dy) { y_ += dy; }
  double width() const { return kPageWidth - 2 * kMargin; }
  bool fits(double h) const { return y_ + h <= kPageHeight - kMargin - 14; }

  void page(const std::string& title) {
    if (!titles_.empty()) cairo_show_page(cr_);
    titles_.push_back(title);
    current_ = title;
    font(16, true);
    ink(0x111111);
    cairo_move_to(cr_, kMargin, kMargin + 14);
    cairo_show_text(cr_, title.c_str());
    font(8, false);
    ink(0x666666);
    const std::string footer = fmt::format("{} - page {}", document_title_, titles_.size());
    cairo_move_to(cr_, kMargin, kPageHeight - kMargin / 2);
    cairo_show_text(cr_, footer.c_str());
    y_ = kMargin + 36;
  }
  void ensure(double h) {
    if (!fits(h)) page(continued(current_));
  }

  // wrapped text; a line that does not fit starts a continued page
  void paragraph(const std::string& text, double size = 10, bool bold = false, double indent = 0, unsigned colour = 0x111111) {
    font(size, bold);
    const double line_h = size * 1.35, max_w = width() - indent;
    std::istringstream words(text);
    std::string word, line;
    auto flush = [&] {
      ensure(line_h);
      font(size, bold);
      ink(colour);
      cairo_move_to(cr_, kMargin + indent, y_ + size);
      cairo_show_text(cr_, line.c_str());
      y_ += line_h;
      line.clear();
    };
    while (words >> word) {
      const std::string candidate = line.empty() ? word : line + " " + word;
      if (!line.empty() && advance(candidate) > max_w) flush();
      line = line.empty() ? word : line + " " + word;
    }
    if (!line.empty()) flush();
    y_ += size * 0.4;
  }

  void table(const Table& t) {
    if (t.rows.empty()) {
      paragraph("None.", 10);
      return;
    }
    // column widths from the widest cell at 8 pt, scaled down (to 5 pt) to fit the page
    double size = 8;
    font(size, false);
    std::vector<double> w(t.header.size(), 0);
    for (std::size_t c = 0; c < t.header.size(); ++c) {
      font(size, true);
      w[c] = advance(t.header[c]);
      font(size, false);
      for (const auto& row : t.rows) w[c] = std::max(w[c], advance(row[c]));
    }
    const double pad = 6;
    double total = 0;
    for (double x : w) total += x + pad;
    const double scale = std::min(1.0, width() / total);
    size = std::max(5.0, size * scale);
    for (double& x : w) x = x * scale + pad * scale;
    const double row_h = size * 1.6;
    auto header = [&] {
      ensure(2 * row_h);
      ink(0xe8ebf0);
      double tw = 0;
      for (double x : w) tw += x;
      cairo_rectangle(cr_, kMargin, y_, tw, row_h);
      cairo_fill(cr_);
      cells(t.header, w, size, true, t.numeric, 0x111111);
      y_ += row_h;
    };
    header();
    for (std::size_t r = 0; r < t.rows.size(); ++r) {
      if (!fits(row_h)) {
        page(continued(current_));
        header();
      }
      const bool flag = r < t.flagged.size() && t.flagged[r];
      if (flag) {
        ink(0xfff1c2);
        double tw = 0;
        for (double x : w) tw += x;
        cairo_rectangle(cr_, kMargin, y_, tw, row_h);
        cairo_fill(cr_);
      }
      cells(t.rows[r], w, size, flag, t.numeric, 0x111111);
      ink(0xdddddd);
      cairo_set_line_width(cr_, 0.3);
      double tw = 0;
      for (double x : w) tw += x;
      cairo_move_to(cr_, kMargin, y_ + row_h);
      cairo_line_to(cr_, kMargin + tw, y_ + row_h);
      cairo_stroke(cr_);
      y_ += row_h;
    }
    y_ += 8;
  }

  void image(const std::string& png, double x, double y, double w, double h) {
    cairo_surface_t* img = cairo_image_surface_create_from_png(png.c_str());
    if (cairo_surface_status(img) == CAIRO_STATUS_SUCCESS) {
      const double iw = cairo_image_surface_get_width(img), ih = cairo_image_surface_get_height(img);
      const double s = std::min(w / iw, h / ih);
      cairo_save(cr_);
      cairo_translate(cr_, x, y);
      cairo_scale(cr_, s, s);
      cairo_set_source_surface(cr_, img, 0, 0);
      cairo_paint(cr_);
      cairo_restore(cr_);
    }
    cairo_surface_destroy(img);
  }

  std::vector<std::string> finish() {
    cairo_destroy(cr_);
    cr_ = nullptr;
    cairo_surface_finish(surface_);
    const cairo_status_t status = cairo_surface_status(surface_);
    cairo_surface_destroy(surface_);
    surface_ = nullptr;
    if (status != CAIRO_STATUS_SUCCESS) throw std::runtime_error(path_ + ": cannot write PDF: " + cairo_status_to_string(status));
    return titles_;
  }

 private:
  static std::string continued(const std::string& title) {
    const std::string suffix = " (continued)";
    return title.size() > suffix.size() && title.ends_with(suffix) ? title : title + suffix;
  }
  void font(double size, bool bold) {
    cairo_select_font_face(cr_, kPdfFont, CAIRO_FONT_SLANT_NORMAL, bold ? CAIRO_FONT_WEIGHT_BOLD : CAIRO_FONT_WEIGHT_NORMAL);
    cairo_set_font_size(cr_, size);
  }
  void ink(unsigned c) { cairo_set_source_rgb(cr_, ((c >> 16) & 0xff) / 255.0, ((c >> 8) & 0xff) / 255.0, (c & 0xff) / 255.0); }
  double advance(const std::string& s) {
    cairo_text_extents_t e;
    cairo_text_extents(cr_, s.c_str(), &e);
    return e.x_advance;
  }
  void cells(const std::vector<std::string>& row, const std::vector<double>& w, double size, bool bold,
             const std::vector<bool>& numeric, unsigned colour) {
    font(size, bold);
    ink(colour);
    double x = kMargin;
    for (std::size_t c = 0; c < row.size() && c < w.size(); ++c) {
      const double pad = 3 * (w[c] > 0 ? 1 : 0);
      const double tx = c < numeric.size() && numeric[c] ? x + w[c] - pad - advance(row[c]) : x + pad;
      cairo_move_to(cr_, tx, y_ + size * 1.15);
      cairo_show_text(cr_, row[c].c_str());
      x += w[c];
    }
  }

  std::string path_, document_title_, current_;
  cairo_surface_t* surface_ = nullptr;
  cairo_t* cr_ = nullptr;
  std::vector<std::string> titles_;
  double y_ = 0;
};

}  // namespace

std::vector<std::string> write_pdf_report(const Report& r, const std::string& path, const std::string& dir) {
  PdfWriter pdf(path, r.title);
  pdf.page(r.title);
  int failed = 0;
  for (const TrialRow& t : r.data.trials) failed += t.status == "failed";
  std::string sources;
  for (const std::string& s : r.data.sources) sources += (sources.empty() ? "" : ", ") + s;
  pdf.paragraph(fmt::format("{} trials ({} failed) in {} groups, read from {}.", r.data.trials.size(), failed, r.groups.size(), sources));
  if (const std::string builds = describe_code_versions(r.data); !builds.empty()) pdf.paragraph(builds, 9);
  if (r.data.running_skipped || r.data.duplicates_skipped)
    pdf.paragraph(fmt::format("Left out: {} trials still running, {} trial ids already read from an earlier database.",
                              r.data.running_skipped, r.data.duplicates_skipped), 9);
  if (r.baseline_data)
    pdf.paragraph(fmt::format("Baseline: {} value(s) changed beyond the baseline's 95% interval.", r.baseline.changed_count()), 10, true);
  pdf.move(6);
  pdf.paragraph("Findings", 13, true);
  const auto found = findings(r);
  if (found.empty())
    pdf.paragraph("No comparison: each strategy needs at least two finished trials in the same scenario, SLAM back end and team size.");
  std::string section;
  for (const Finding& f : found) {
    if (f.section != section) pdf.paragraph(section = f.section, 10.5, true);
    pdf.paragraph(f.sentence + ".", 9.5, f.clear, 12);
  }

  for (const Table& t : {ranking_table(r), exploration_table(r), mapping_table(r), consistency_table(r)}) {
    pdf.page(t.title);
    if (!t.note.empty()) pdf.paragraph(t.note, 8.5, false, 0, 0x444444);
    pdf.table(t);
  }

  for (const Figure& f : r.figures) {
    pdf.page(chart_title(f.chart));
    const double avail_h = kPageHeight - pdf.y() - kMargin - 50;
    const double s = std::min(pdf.width() / kChartWidth, avail_h / kChartHeight);
    cairo_t* cr = pdf.cr();
    cairo_save(cr);
    cairo_translate(cr, kMargin + (pdf.width() - kChartWidth * s) / 2, pdf.y());
    cairo_scale(cr, s, s);
    draw_chart(cr, f.chart, kChartWidth, kChartHeight);
    cairo_restore(cr);
    pdf.move(kChartHeight * s + 8);
    pdf.paragraph(f.caption, 9, false, 0, 0x444444);
  }

  if (!r.pictures.empty()) {
    pdf.page("Pictures");
    pdf.paragraph("Final estimated map of a representative trial per strategy (the finished trial closest to its group's "
                  "median exploration time).", 9, false, 0, 0x444444);
    const double cell_w = pdf.width() / 3, img_w = cell_w - 12, img_h = img_w * 0.625;
    const MetricInfo& time = metric_info("exploration_time_s");
    for (std::size_t i = 0; i < r.pictures.size(); ++i) {
      const Picture& p = r.pictures[i];
      if (i % 3 == 0 && i > 0) pdf.move(img_h + 34);
      if (i % 3 == 0) pdf.ensure(img_h + 34);
      const double x = 36 + cell_w * static_cast<double>(i % 3), y = pdf.y();
      if (!p.thumbnail.empty()) pdf.image((std::filesystem::path(dir) / p.thumbnail).string(), x, y, img_w, img_h);
      cairo_t* cr = pdf.cr();
      cairo_select_font_face(cr, kPdfFont, CAIRO_FONT_SLANT_NORMAL, CAIRO_FONT_WEIGHT_NORMAL);
      cairo_set_font_size(cr, 7.5);
      cairo_set_source_rgb(cr, 0.2, 0.2, 0.2);
      const std::string l1 = p.key.label();
      const std::string l2 = p.thumbnail.empty() ? "(no picture)"
                                                 : fmt::format("trial {}, {}", p.trial_id, format_value(p.exploration_time_s, time));
      cairo_move_to(cr, x, y + img_h + 10);
      cairo_show_text(cr, l1.c_str());
      cairo_move_to(cr, x, y + img_h + 20);
      cairo_show_text(cr, l2.c_str());
    }
    pdf.move(img_h + 34);
    if (!r.video.path.empty())
      pdf.paragraph(fmt::format("A video of trial {} is in the HTML report ({}).", r.video.trial_id, r.video.path), 9);
  }

  if (r.baseline_data) {
    const Table t = baseline_table(r);
    pdf.page(t.title);
    pdf.paragraph(t.note, 8.5, false, 0, 0x444444);
    for (const BaselineChange& c : r.baseline.changes)
      if (c.changed) pdf.paragraph(c.sentence + ".", 9, true, 12);
    pdf.table(t);
  }
  for (const Table& t : {tests_table(r), failed_table(r)}) {
    pdf.page(t.title);
    if (!t.note.empty()) pdf.paragraph(t.note, 8.5, false, 0, 0x444444);
    pdf.table(t);
  }
  pdf.page("Method");
  for (const std::string& p : method_notes(r)) pdf.paragraph(p, 9.5);
  return pdf.finish();
}

}  // namespace explora::report
