#include <gtest/gtest.h>
#include <humsynth/report/base64.h>
#include <humsynth/report/html_page.h>
#include <humsynth/report/line_plot.h>
#include <tinyxml2.h>

#include <stdexcept>
#include <string>

#include "report/xml_test_support.h"

namespace humsynth::report {
namespace {

HtmlPage ExamplePage() {
  LinePlot plot;
  plot.series = {{"knee", {0, 1, 2}, {0.0, 0.5, 0.2}, ""}};
  HtmlPage page("walk <trial 1> & \"2\"");
  page.AddHeading("Skeleton")
      .AddParagraph("Centres in m; a < b & c > d.")
      .AddTable({"joint", "type"}, {{"knee_l", "T"}, {"hip <r>", "S"}})
      .AddSvg(LinePlotSvg(plot), "Knee angle")
      .AddPng(kPixelPng, "the avatar at t = 0 s", "Avatar");
  return page;
}

TEST(HtmlPage, IsOneWellFormedDocumentHoldingItsPictures) {
  const HtmlPage page = ExamplePage();
  tinyxml2::XMLDocument doc;
  ASSERT_TRUE(ParsesAsXml(page.Render(), doc));
  const tinyxml2::XMLElement* html = doc.FirstChildElement("html");
  ASSERT_NE(html, nullptr);
  EXPECT_EQ(std::string(html->FirstChildElement("head")->FirstChildElement("title")->GetText()),
            "walk <trial 1> & \"2\"");
  EXPECT_EQ(Elements(doc, "h1").size(), 1u);
  EXPECT_EQ(Elements(doc, "svg").size(), 1u);
  EXPECT_EQ(Elements(doc, "path", "series").size(), 1u);
  ASSERT_EQ(Elements(doc, "img").size(), 1u);
  EXPECT_EQ(std::string(Elements(doc, "img")[0]->Attribute("src")),
            "data:image/png;base64," + Base64Encode(kPixelPng));
  EXPECT_EQ(std::string(Elements(doc, "img")[0]->Attribute("alt")), "the avatar at t = 0 s");
  EXPECT_EQ(Elements(doc, "figcaption").size(), 2u);
  EXPECT_EQ(Elements(doc, "td").size(), 4u);
  EXPECT_EQ(std::string(Elements(doc, "td")[2]->GetText()), "hip <r>");
  EXPECT_EQ(std::string(Elements(doc, "p")[0]->GetText()), "Centres in m; a < b & c > d.");
}

TEST(HtmlPage, RefersToNothingOutsideItself) {
  const std::string html = ExamplePage().Render();
  tinyxml2::XMLDocument doc;
  ASSERT_TRUE(ParsesAsXml(html, doc));
  bool has_policy = false;
  for (const auto* meta : Elements(doc, "meta")) {
    const char* equiv = meta->Attribute("http-equiv");
    if (equiv && std::string(equiv) == "Content-Security-Policy") {
      has_policy = std::string(meta->Attribute("content")).find("default-src 'none'") == 0;
    }
  }
  EXPECT_TRUE(has_policy);
  // The only address in the page is the SVG namespace's name, which nothing fetches.
  const std::string svg_namespace = "http://www.w3.org/2000/svg";
  for (std::size_t at = html.find("http"); at != std::string::npos;
       at = html.find("http", at + 1)) {
    if (html.compare(at, 10, "http-equiv") == 0) continue;
    EXPECT_EQ(html.compare(at, svg_namespace.size(), svg_namespace), 0) << html.substr(at, 60);
  }
  for (const char* outside : {"<script", "<link", "url(", "@import", "src=\"http", "href="}) {
    EXPECT_EQ(html.find(outside), std::string::npos) << outside;
  }
}

TEST(HtmlPage, RefusesWhatWouldBreakThePage) {
  HtmlPage page("t");
  EXPECT_THROW(page.AddHeading("h", 1), std::invalid_argument);
  EXPECT_THROW(page.AddTable({"a", "b"}, {{"1", "2"}, {"3"}}), std::invalid_argument);
  EXPECT_THROW(page.AddSvg("<?xml version=\"1.0\"?><svg></svg>"), std::invalid_argument);
  EXPECT_THROW(page.AddSvg("<div>not a plot</div>"), std::invalid_argument);
  EXPECT_THROW(page.AddPng("plot.png", "a path, not the bytes"), std::invalid_argument);
  // Nothing refused was added.
  tinyxml2::XMLDocument doc;
  ASSERT_TRUE(ParsesAsXml(page.Render(), doc));
  EXPECT_TRUE(Elements(doc, "table").empty());
  EXPECT_TRUE(Elements(doc, "figure").empty());
}

TEST(HtmlPage, LinksTableCellsToFilesBesideThePageOnly) {
  HtmlPage page("batch");
  page.AddTable({"name", "status"}, {{"walk & run", "ok"}, {"bad", "failed"}},
                {"walk/report.html?x=1&y=2", ""}, 0);
  tinyxml2::XMLDocument doc;
  ASSERT_TRUE(ParsesAsXml(page.Render(), doc));
  const auto links = Elements(doc, "a");
  ASSERT_EQ(links.size(), 1u);  // an empty link leaves the cell plain text
  EXPECT_STREQ(links[0]->Attribute("href"), "walk/report.html?x=1&y=2");
  EXPECT_STREQ(links[0]->GetText(), "walk & run");
  for (const char* bad : {"javascript:alert(1)", "https://example.com/x", "/etc/passwd"}) {
    SCOPED_TRACE(bad);
    EXPECT_THROW(page.AddTable({"name"}, {{"x"}}, {bad}, 0), std::invalid_argument);
  }
  EXPECT_THROW(page.AddTable({"name"}, {{"x"}}, {}, 0), std::invalid_argument);
  EXPECT_THROW(page.AddTable({"name"}, {{"x"}}, {"x.html"}, 1), std::invalid_argument);
  EXPECT_EQ(Elements(doc, "table").size(), 1u);
}

}  // namespace
}  // namespace humsynth::report
