#include <gtest/gtest.h>
#include <humsynth/report/xml_escape.h>
#include <tinyxml2.h>

#include <string>

#include "report/xml_test_support.h"

namespace humsynth::report {
namespace {

TEST(EscapeXml, ReplacesEveryMarkupCharacter) {
  EXPECT_EQ(EscapeXml(R"(<&>"')"), "&lt;&amp;&gt;&quot;&#39;");
  EXPECT_EQ(EscapeXml("plain text"), "plain text");
  EXPECT_EQ(EscapeXml(""), "");
}

TEST(EscapeXml, KeepsUtf8AndWhitespace) {
  EXPECT_EQ(EscapeXml("Δθ in °\tand\r\n"), "Δθ in °\tand\r\n");
}

TEST(EscapeXml, ReplacesCharactersXmlCannotCarry) {
  EXPECT_EQ(EscapeXml(std::string("a\x01"
                                  "b\x1f"
                                  "c\x7f",
                                  6)),
            "a\xEF\xBF\xBD"
            "b\xEF\xBF\xBD"
            "c\xEF\xBF\xBD");
  EXPECT_EQ(EscapeXml(std::string("a\0b", 3)),
            "a\xEF\xBF\xBD"
            "b");
}

TEST(EscapeXml, ParserReadsBackTheOriginalInTextAndAttributes) {
  const std::string original = R"(knee <l> & "ankle" 'r' a<b>c&amp;)";
  const std::string xml = "<t a=\"" + EscapeXml(original) + "\">" + EscapeXml(original) + "</t>";
  tinyxml2::XMLDocument doc;
  ASSERT_TRUE(ParsesAsXml(xml, doc));
  EXPECT_EQ(doc.RootElement()->Attribute("a"), original);
  EXPECT_EQ(doc.RootElement()->GetText(), original);
}

}  // namespace
}  // namespace humsynth::report
