#pragma once

// Reading the report library's SVG and HTML back with a real XML parser (tinyxml2), so the tests
// check what a browser would be given rather than substrings of it.

#include <gtest/gtest.h>
#include <tinyxml2.h>

#include <cstdlib>
#include <string>
#include <vector>

namespace humsynth::report {

/// A valid 1 × 1 transparent PNG (signature, IHDR, zlib IDAT, IEND, with their CRCs): pages
/// check only the signature, but the pages built in tests should be ones a browser shows whole.
inline const std::string kPixelPng(
    "\x89\x50\x4e\x47\x0d\x0a\x1a\x0a\x00\x00\x00\x0d\x49\x48\x44\x52\x00\x00\x00\x01"
    "\x00\x00\x00\x01\x08\x06\x00\x00\x00\x1f\x15\xc4\x89\x00\x00\x00\x0b\x49\x44\x41\x54"
    "\x78\xda\x63\x60\x00\x02\x00\x00\x05\x00\x01\xe9\xfa\xdc\xd8\x00\x00\x00\x00\x49"
    "\x45\x4e\x44\xae\x42\x60\x82",
    68);

/// Parses `text` into `doc`; on failure the message carries tinyxml2's error (with its line).
inline ::testing::AssertionResult ParsesAsXml(const std::string& text, tinyxml2::XMLDocument& doc) {
  if (doc.Parse(text.c_str(), text.size()) == tinyxml2::XML_SUCCESS) {
    return ::testing::AssertionSuccess();
  }
  return ::testing::AssertionFailure() << "not well-formed XML: " << doc.ErrorStr() << "\n"
                                       << text.substr(0, 2000);
}

inline void CollectElements(const tinyxml2::XMLElement* element, const std::string& tag,
                            const std::string& cls,
                            std::vector<const tinyxml2::XMLElement*>& found) {
  for (; element != nullptr; element = element->NextSiblingElement()) {
    const char* element_class = element->Attribute("class");
    if (tag == element->Name() && (cls.empty() || (element_class && cls == element_class))) {
      found.push_back(element);
    }
    CollectElements(element->FirstChildElement(), tag, cls, found);
  }
}

/// Every `<tag>` in `doc`, in document order, with class attribute `cls` (any when empty).
inline std::vector<const tinyxml2::XMLElement*> Elements(const tinyxml2::XMLDocument& doc,
                                                         const std::string& tag,
                                                         const std::string& cls = "") {
  std::vector<const tinyxml2::XMLElement*> found;
  CollectElements(doc.FirstChildElement(), tag, cls, found);
  return found;
}

/// The numbers written by `<text class="cls">` elements, in order (tick labels).
inline std::vector<double> TextNumbers(const tinyxml2::XMLDocument& doc, const std::string& cls) {
  std::vector<double> numbers;
  for (const tinyxml2::XMLElement* e : Elements(doc, "text", cls)) {
    numbers.push_back(std::strtod(e->GetText(), nullptr));
  }
  return numbers;
}

/// The points of an SVG path written as absolute "M x,y" and "L x,y" commands, grouped by
/// subpath; the one-number commands (h, H, v, V: grid lines, ticks, a "h0" dot) add no point.
inline std::vector<std::vector<std::pair<double, double>>> Subpaths(const std::string& d) {
  std::vector<std::vector<std::pair<double, double>>> subpaths;
  const char* p = d.c_str();
  while (*p != '\0') {
    const char command = *p++;
    if (command == 'M' || command == 'L') {
      char* end = nullptr;
      const double x = std::strtod(p, &end);
      const double y = std::strtod(end + 1, &end);  // skips the comma
      p = end;
      if (command == 'M') subpaths.emplace_back();
      subpaths.back().emplace_back(x, y);
    } else if (command == 'h' || command == 'H' || command == 'v' || command == 'V') {
      char* end = nullptr;
      std::strtod(p, &end);
      p = end;
    } else {
      ADD_FAILURE() << "unexpected path command '" << command << "' in " << d;
      break;
    }
  }
  return subpaths;
}

}  // namespace humsynth::report
