#pragma once

// The SVG text of the plots, element by element. Everything written goes through EscapeXml here,
// so the plot code passes plain strings and cannot forget.

#include <initializer_list>
#include <string>
#include <string_view>
#include <utility>

namespace humsynth::report::internal {

/// A coordinate or length in px to 0.01 px (finer than a screen resolves), trailing zeros dropped,
/// '.' whatever the locale.
std::string Px(double value);

/// `value` to 4 significant digits, for the tooltips that give a bar's or a line's exact number.
std::string Short(double value);

/// About how wide `text` is at `font_size` px. There are no font metrics without a font, and the
/// plots name only the generic sans-serif; an average glyph of one is about 0.6 em wide. UTF-8
/// continuation bytes do not count as glyphs.
double TextWidth(std::string_view text, double font_size);

using Attributes = std::initializer_list<std::pair<std::string_view, std::string_view>>;

class SvgWriter {
 public:
  /// Opens the root element (sized in px, with a matching viewBox, sans-serif at `font_size`)
  /// and gives it `title` as its accessible name.
  SvgWriter(double width, double height, double font_size, std::string_view title);

  void Open(std::string_view tag, Attributes attributes);
  void Close(std::string_view tag);
  /// `<tag …/>`
  void Empty(std::string_view tag, Attributes attributes);
  /// `<tag …>text</tag>`
  void WithText(std::string_view tag, Attributes attributes, std::string_view text);
  /// `<tag …><title>tooltip</title></tag>`: the text a browser shows on hover.
  void WithTooltip(std::string_view tag, Attributes attributes, std::string_view tooltip);

  /// Closes the root and returns the document (no XML declaration, so it can be inlined in HTML
  /// as it is).
  std::string Finish() &&;

 private:
  void StartTag(std::string_view tag, Attributes attributes);
  std::string text_;
};

}  // namespace humsynth::report::internal
