#pragma once

/// RGB pictures in memory, PNG encoding and side-by-side strips (for the report's pictures).

#include <cstddef>
#include <cstdint>
#include <string>
#include <vector>

namespace humsynth::sim {

/// An 8-bit RGB picture, rows top-down (the first row is the top of the picture), 3 bytes a pixel.
struct Image {
  int width = 0;
  int height = 0;
  std::vector<std::uint8_t> rgb;  ///< width * height * 3 bytes

  /// The first of the pixel's three bytes; no bounds check (x in [0, width), y in [0, height)).
  const std::uint8_t* pixel(int x, int y) const { return &rgb[(std::size_t(y) * width + x) * 3]; }
};

/// The picture as a PNG file's bytes (8-bit RGB, lodepng). Throws std::invalid_argument for a
/// non-positive size or an `rgb` whose length is not width·height·3 (both numbers in the message).
std::vector<std::uint8_t> EncodePng(const Image& image);

/// The pictures side by side, left to right, in one picture of width Σ widths: the report's
/// "short animation" as one strip. Throws std::invalid_argument for no pictures, pictures of
/// different heights (naming the first that differs) or a malformed picture.
Image HorizontalStrip(const std::vector<Image>& frames);

/// Writes EncodePng(image) to `path` whole or not at all (a temporary file renamed into place).
/// Throws std::runtime_error naming the path when it cannot be written.
void WritePng(const std::string& path, const Image& image);

}  // namespace humsynth::sim
