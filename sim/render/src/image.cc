#include <humsynth/sim/image.h>
#include <humsynth/synth/base/atomic_file.h>
#include <lodepng.h>

#include <algorithm>
#include <stdexcept>
#include <string>
#include <string_view>

namespace humsynth::sim {
namespace {

void CheckShape(const Image& image, const std::string& what) {
  if (image.width <= 0 || image.height <= 0)
    throw std::invalid_argument(what + ": size " + std::to_string(image.width) + "x" +
                                std::to_string(image.height) + " is not positive");
  const std::size_t expected = std::size_t(image.width) * image.height * 3;
  if (image.rgb.size() != expected)
    throw std::invalid_argument(what + ": expected " + std::to_string(expected) +
                                " RGB bytes for " + std::to_string(image.width) + "x" +
                                std::to_string(image.height) + ", got " +
                                std::to_string(image.rgb.size()));
}

}  // namespace

std::vector<std::uint8_t> EncodePng(const Image& image) {
  CheckShape(image, "EncodePng");
  std::vector<unsigned char> png;
  const unsigned status =
      lodepng::encode(png, image.rgb, unsigned(image.width), unsigned(image.height), LCT_RGB, 8);
  if (status != 0)
    throw std::runtime_error(std::string("EncodePng: lodepng: ") + lodepng_error_text(status));
  return png;
}

Image HorizontalStrip(const std::vector<Image>& frames) {
  if (frames.empty()) throw std::invalid_argument("HorizontalStrip: no pictures");
  Image strip;
  strip.height = frames.front().height;
  for (std::size_t k = 0; k < frames.size(); ++k) {
    CheckShape(frames[k], "HorizontalStrip: picture " + std::to_string(k));
    if (frames[k].height != strip.height)
      throw std::invalid_argument("HorizontalStrip: picture " + std::to_string(k) + " is " +
                                  std::to_string(frames[k].height) + " high, expected " +
                                  std::to_string(strip.height) + " like picture 0");
    strip.width += frames[k].width;
  }
  strip.rgb.resize(std::size_t(strip.width) * strip.height * 3);
  // Row by row: each picture's row lands at its column offset in the strip's row.
  for (int y = 0; y < strip.height; ++y) {
    std::uint8_t* out = &strip.rgb[std::size_t(y) * strip.width * 3];
    for (const Image& frame : frames) {
      const std::size_t row_bytes = std::size_t(frame.width) * 3;
      std::copy_n(&frame.rgb[y * row_bytes], row_bytes, out);
      out += row_bytes;
    }
  }
  return strip;
}

void WritePng(const std::string& path, const Image& image) {
  const std::vector<std::uint8_t> png = EncodePng(image);
  synth::WriteFileAtomically(
      path, std::string_view(reinterpret_cast<const char*>(png.data()), png.size()));
}

}  // namespace humsynth::sim
