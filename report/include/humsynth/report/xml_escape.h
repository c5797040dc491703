#pragma once

/// Text for XML and HTML documents (SVG plots, report.html).

#include <string>
#include <string_view>

namespace humsynth::report {

/// `text` (UTF-8) made safe as XML or HTML character data and as a quoted attribute value: & < > "
/// and ' become references. C0 control characters other than tab, newline and carriage return
/// cannot appear in XML 1.0 at all, not even as references, and HTML rejects DEL as well, so each
/// of those becomes U+FFFD.
std::string EscapeXml(std::string_view text);

}  // namespace humsynth::report
