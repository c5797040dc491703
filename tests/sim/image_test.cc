// PNG encoding and strips: pure CPU code, so these run everywhere, sanitizers included.

#include <gmock/gmock.h>
#include <gtest/gtest.h>
#include <humsynth/sim/image.h>
#include <lodepng.h>

#include <stdexcept>

namespace humsynth::sim {
namespace {

using ::testing::HasSubstr;

// A picture whose every byte depends on its place and on `seed`, so a swapped row, column or
// channel shows.
Image Gradient(int width, int height, int seed) {
  Image image{width, height, std::vector<std::uint8_t>(std::size_t(width) * height * 3)};
  for (std::size_t i = 0; i < image.rgb.size(); ++i)
    image.rgb[i] = static_cast<std::uint8_t>((i * 7 + seed * 31) % 251);
  return image;
}

TEST(EncodePng, DecodesToTheSameSizeAndBytes) {
  const Image image = Gradient(37, 21, 1);  // odd sizes catch row padding mistakes
  const std::vector<std::uint8_t> png = EncodePng(image);
  ASSERT_GT(png.size(), 8u);
  EXPECT_EQ(png[1], 'P');
  std::vector<unsigned char> decoded;
  unsigned width = 0, height = 0;
  ASSERT_EQ(lodepng::decode(decoded, width, height, png, LCT_RGB, 8), 0u);
  EXPECT_EQ(width, 37u);
  EXPECT_EQ(height, 21u);
  EXPECT_EQ(decoded, image.rgb);
}

TEST(EncodePng, RejectsAWrongByteCount) {
  Image image = Gradient(4, 3, 0);
  image.rgb.pop_back();
  try {
    EncodePng(image);
    FAIL() << "no exception";
  } catch (const std::invalid_argument& e) {
    EXPECT_THAT(e.what(), HasSubstr("expected 36 RGB bytes for 4x3, got 35"));
  }
  EXPECT_THROW(EncodePng(Image{}), std::invalid_argument);
}

TEST(HorizontalStrip, PutsThePicturesSideBySide) {
  const std::vector<Image> frames = {Gradient(5, 4, 1), Gradient(3, 4, 2), Gradient(5, 4, 3)};
  const Image strip = HorizontalStrip(frames);
  ASSERT_EQ(strip.width, 5 + 3 + 5);
  ASSERT_EQ(strip.height, 4);
  ASSERT_EQ(strip.rgb.size(), std::size_t(13) * 4 * 3);
  int x0 = 0;
  for (const Image& frame : frames) {
    for (int y = 0; y < frame.height; ++y)
      for (int x = 0; x < frame.width; ++x)
        for (int c = 0; c < 3; ++c)
          ASSERT_EQ(strip.pixel(x0 + x, y)[c], frame.pixel(x, y)[c])
              << "x " << x0 + x << " y " << y << " channel " << c;
    x0 += frame.width;
  }
}

TEST(HorizontalStrip, RejectsMixedHeightsAndNoPictures) {
  EXPECT_THROW(HorizontalStrip({}), std::invalid_argument);
  try {
    HorizontalStrip({Gradient(2, 4, 0), Gradient(2, 5, 0)});
    FAIL() << "no exception";
  } catch (const std::invalid_argument& e) {
    EXPECT_THAT(e.what(), HasSubstr("picture 1 is 5 high, expected 4"));
  }
}

}  // namespace
}  // namespace humsynth::sim
