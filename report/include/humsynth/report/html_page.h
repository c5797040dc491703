#pragma once

/// One self-contained HTML page (report.html, the batch index): headings, text, tables, SVG plots
/// inline and PNG pictures as data: URIs, so the single file is the whole report.

#include <cstddef>
#include <string>
#include <string_view>
#include <vector>

namespace humsynth::report {

/// A page built in reading order. All text is escaped here (callers pass plain UTF-8). The page
/// refers to no other file, font, script or address, and its Content-Security-Policy forbids the
/// browser to fetch any, so it reads the same from disk, a mail attachment or a CI artifact, and a
/// stray reference shows up as a console error (which the browser test checks for) rather than as
/// a report that works only on its author's machine. The markup is also well-formed XML, so tests
/// can parse it.
class HtmlPage {
 public:
  /// `title` is the browser tab's and the page's first heading.
  explicit HtmlPage(std::string title);

  /// A section heading; level 2 (section) to 4. Throws std::invalid_argument for other levels.
  HtmlPage& AddHeading(std::string_view text, int level = 2);
  HtmlPage& AddParagraph(std::string_view text);
  /// A table with a header row; every row has as many cells as the header, else
  /// std::invalid_argument naming the row.
  HtmlPage& AddTable(const std::vector<std::string>& header,
                     const std::vector<std::vector<std::string>>& rows);
  /// As AddTable, with the cell in column `link_column` of row r a link to `links[r]` (empty: plain
  /// text): how the batch index points at each capture's report.html. Links are relative
  /// addresses of files beside the page ("walk/report.html"), never a scheme or an absolute path,
  /// so a copied batch folder still works; throws std::invalid_argument for a link with ':' or a
  /// leading '/', a column outside the header, or links and rows that differ in number.
  HtmlPage& AddTable(const std::vector<std::string>& header,
                     const std::vector<std::vector<std::string>>& rows,
                     const std::vector<std::string>& links, std::size_t link_column);
  /// An SVG document (LinePlotSvg, BarChartSvg) inlined as a figure, with an optional caption.
  /// Throws std::invalid_argument unless `svg` is one `<svg …>…</svg>` element without XML
  /// declaration.
  HtmlPage& AddSvg(std::string_view svg, std::string_view caption = {});
  /// A PNG picture (the file's bytes) embedded as a data: URI, with alternative text and an
  /// optional caption. Throws std::invalid_argument unless the bytes start with PNG's signature.
  HtmlPage& AddPng(std::string_view png, std::string_view alt, std::string_view caption = {});

  /// The whole page, UTF-8.
  std::string Render() const;

 private:
  std::string title_;
  std::string body_;
};

}  // namespace humsynth::report
