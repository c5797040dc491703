#include <humsynth/report/base64.h>
#include <humsynth/report/html_page.h>
#include <humsynth/report/xml_escape.h>

#include <stdexcept>
#include <string>
#include <utility>

namespace humsynth::report {
namespace {

// Plain, readable, printable; the plots scale down with narrow windows.
constexpr std::string_view kStyle =
    "body{font-family:sans-serif;max-width:60rem;margin:2rem auto;padding:0 1rem;color:#202020}"
    "table{border-collapse:collapse;margin:1rem 0}"
    "th,td{border:1px solid #c0c0c0;padding:0.2rem 0.5rem;text-align:left}"
    "th{background:#f0f0f0}"
    "figure{margin:1rem 0}figure svg,figure img{max-width:100%;height:auto}"
    "figcaption{color:#606060;font-size:0.9rem}";

// Everything the page shows is in the page: inline style, inline SVG and data: images only.
constexpr std::string_view kContentSecurityPolicy =
    "default-src 'none'; img-src data:; style-src 'unsafe-inline'";

std::string_view TrimmedWhitespace(std::string_view text) {
  const std::size_t first = text.find_first_not_of(" \t\r\n");
  if (first == std::string_view::npos) return {};
  const std::size_t last = text.find_last_not_of(" \t\r\n");
  return text.substr(first, last - first + 1);
}

std::string Figure(const std::string& content, std::string_view caption) {
  std::string html = "<figure>\n" + content;
  if (!caption.empty()) html += "<figcaption>" + EscapeXml(caption) + "</figcaption>\n";
  return html + "</figure>\n";
}

}  // namespace

HtmlPage::HtmlPage(std::string title) : title_(std::move(title)) {}

HtmlPage& HtmlPage::AddHeading(std::string_view text, int level) {
  if (level < 2 || level > 4) {
    throw std::invalid_argument("HtmlPage::AddHeading: expected level 2 to 4, got " +
                                std::to_string(level));
  }
  const std::string tag = "h" + std::to_string(level);
  body_ += "<" + tag + ">" + EscapeXml(text) + "</" + tag + ">\n";
  return *this;
}

HtmlPage& HtmlPage::AddParagraph(std::string_view text) {
  body_ += "<p>" + EscapeXml(text) + "</p>\n";
  return *this;
}

HtmlPage& HtmlPage::AddTable(const std::vector<std::string>& header,
                             const std::vector<std::vector<std::string>>& rows) {
  return AddTable(header, rows, std::vector<std::string>(rows.size()), 0);
}

HtmlPage& HtmlPage::AddTable(const std::vector<std::string>& header,
                             const std::vector<std::vector<std::string>>& rows,
                             const std::vector<std::string>& links, std::size_t link_column) {
  for (std::size_t r = 0; r < rows.size(); ++r) {
    if (rows[r].size() != header.size()) {
      throw std::invalid_argument("HtmlPage::AddTable: row " + std::to_string(r) + " has " +
                                  std::to_string(rows[r].size()) + " cells, expected " +
                                  std::to_string(header.size()));
    }
  }
  if (links.size() != rows.size()) {
    throw std::invalid_argument("HtmlPage::AddTable: " + std::to_string(links.size()) +
                                " links for " + std::to_string(rows.size()) + " rows");
  }
  if (link_column >= header.size() && !header.empty()) {
    throw std::invalid_argument("HtmlPage::AddTable: link column " + std::to_string(link_column) +
                                " outside the " + std::to_string(header.size()) + " columns");
  }
  for (const std::string& link : links) {
    if (link.find(':') != std::string::npos || (!link.empty() && link[0] == '/')) {
      throw std::invalid_argument("HtmlPage::AddTable: expected a relative link, got \"" + link +
                                  "\"");
    }
  }
  body_ += "<table>\n<thead><tr>";
  for (const std::string& cell : header) body_ += "<th>" + EscapeXml(cell) + "</th>";
  body_ += "</tr></thead>\n<tbody>\n";
  for (std::size_t r = 0; r < rows.size(); ++r) {
    body_ += "<tr>";
    for (std::size_t c = 0; c < rows[r].size(); ++c) {
      const std::string text = EscapeXml(rows[r][c]);
      if (c == link_column && !links[r].empty()) {
        body_ += "<td><a href=\"" + EscapeXml(links[r]) + "\">" + text + "</a></td>";
      } else {
        body_ += "<td>" + text + "</td>";
      }
    }
    body_ += "</tr>\n";
  }
  body_ += "</tbody>\n</table>\n";
  return *this;
}

HtmlPage& HtmlPage::AddSvg(std::string_view svg, std::string_view caption) {
  const std::string_view element = TrimmedWhitespace(svg);
  const bool starts = element.substr(0, 5) == "<svg " || element.substr(0, 5) == "<svg>";
  const bool ends = element.size() >= 6 && element.substr(element.size() - 6) == "</svg>";
  if (!starts || !ends) {
    throw std::invalid_argument(
        "HtmlPage::AddSvg: expected one <svg>...</svg> element without XML declaration, got \"" +
        std::string(element.substr(0, 40)) + "...\"");
  }
  body_ += Figure(std::string(element) + "\n", caption);
  return *this;
}

HtmlPage& HtmlPage::AddPng(std::string_view png, std::string_view alt, std::string_view caption) {
  constexpr std::string_view kSignature("\x89PNG\r\n\x1a\n", 8);
  if (png.substr(0, kSignature.size()) != kSignature) {
    throw std::invalid_argument(
        "HtmlPage::AddPng: expected the bytes of a PNG file (they start with \\x89PNG), got " +
        std::to_string(png.size()) + " bytes that do not");
  }
  body_ += Figure("<img src=\"data:image/png;base64," + Base64Encode(png) + "\" alt=\"" +
                      EscapeXml(alt) + "\"/>\n",
                  caption);
  return *this;
}

std::string HtmlPage::Render() const {
  std::string html = "<!DOCTYPE html>\n<html lang=\"en\">\n<head>\n<meta charset=\"utf-8\"/>\n";
  html += "<meta http-equiv=\"Content-Security-Policy\" content=\"" +
          EscapeXml(kContentSecurityPolicy) + "\"/>\n";
  html += "<meta name=\"viewport\" content=\"width=device-width, initial-scale=1\"/>\n";
  html += "<title>" + EscapeXml(title_) + "</title>\n";
  html += "<style>" + std::string(kStyle) + "</style>\n</head>\n<body>\n";
  html += "<h1>" + EscapeXml(title_) + "</h1>\n";
  html += body_;
  html += "</body>\n</html>\n";
  return html;
}

}  // namespace humsynth::report
