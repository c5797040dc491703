#include "internal/svg_writer.h"

#include <humsynth/report/xml_escape.h>

#include <charconv>
#include <cmath>

namespace humsynth::report::internal {

std::string Px(double value) {
  if (!std::isfinite(value)) return "0";  // never reached by the plots, which skip non-finite data
  char buffer[64];
  const auto result =
      std::to_chars(buffer, buffer + sizeof buffer, value, std::chars_format::fixed, 2);
  std::string_view text(buffer, result.ptr - buffer);
  while (text.back() == '0') text.remove_suffix(1);
  if (text.back() == '.') text.remove_suffix(1);
  if (text == "-0") return "0";
  return std::string(text);
}

std::string Short(double value) {
  char buffer[64];
  const auto result =
      std::to_chars(buffer, buffer + sizeof buffer, value, std::chars_format::general, 4);
  return std::string(buffer, result.ptr);
}

double TextWidth(std::string_view text, double font_size) {
  int glyphs = 0;
  for (const char c : text) {
    if ((static_cast<unsigned char>(c) & 0xC0) != 0x80) ++glyphs;
  }
  return 0.6 * font_size * glyphs;
}

SvgWriter::SvgWriter(double width, double height, double font_size, std::string_view title) {
  const std::string w = Px(width), h = Px(height);
  const std::string view_box = "0 0 " + w + " " + h;
  StartTag("svg", {{"xmlns", "http://www.w3.org/2000/svg"},
                   {"width", w},
                   {"height", h},
                   {"viewBox", view_box},
                   {"role", "img"},
                   {"font-family", "sans-serif"},
                   {"font-size", Px(font_size)}});
  text_ += ">\n";
  WithText("title", {}, title);
  // Opaque, so the plot reads the same on a page with a dark background.
  Empty("rect", {{"class", "background"}, {"width", w}, {"height", h}, {"fill", "white"}});
}

void SvgWriter::StartTag(std::string_view tag, Attributes attributes) {
  text_ += '<';
  text_ += tag;
  for (const auto& [name, value] : attributes) {
    text_ += ' ';
    text_ += name;
    text_ += "=\"";
    text_ += EscapeXml(value);
    text_ += '"';
  }
}

void SvgWriter::Open(std::string_view tag, Attributes attributes) {
  StartTag(tag, attributes);
  text_ += ">\n";
}

void SvgWriter::Close(std::string_view tag) {
  text_ += "</";
  text_ += tag;
  text_ += ">\n";
}

void SvgWriter::Empty(std::string_view tag, Attributes attributes) {
  StartTag(tag, attributes);
  text_ += "/>\n";
}

void SvgWriter::WithText(std::string_view tag, Attributes attributes, std::string_view text) {
  StartTag(tag, attributes);
  text_ += '>';
  text_ += EscapeXml(text);
  Close(tag);
}

void SvgWriter::WithTooltip(std::string_view tag, Attributes attributes, std::string_view tooltip) {
  StartTag(tag, attributes);
  text_ += "><title>";
  text_ += EscapeXml(tooltip);
  text_ += "</title>";
  Close(tag);
}

std::string SvgWriter::Finish() && {
  text_ += "</svg>\n";
  return std::move(text_);
}

}  // namespace humsynth::report::internal
