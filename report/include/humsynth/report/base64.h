#pragma once

/// Base64 for embedding binary data (PNG pictures) in a text page.

#include <string>
#include <string_view>

namespace humsynth::report {

/// `bytes` in the base64 alphabet of RFC 4648 §4 ('+' and '/'), padded with '=', with no line
/// breaks: the form a `data:` URI takes.
std::string Base64Encode(std::string_view bytes);

}  // namespace humsynth::report
