#include <gtest/gtest.h>
#include <humsynth/report/base64.h>

#include <random>
#include <string>

namespace humsynth::report {
namespace {

TEST(Base64, MatchesTheTestVectorsOfRfc4648) {
  // RFC 4648, section 10.
  EXPECT_EQ(Base64Encode(""), "");
  EXPECT_EQ(Base64Encode("f"), "Zg==");
  EXPECT_EQ(Base64Encode("fo"), "Zm8=");
  EXPECT_EQ(Base64Encode("foo"), "Zm9v");
  EXPECT_EQ(Base64Encode("foob"), "Zm9vYg==");
  EXPECT_EQ(Base64Encode("fooba"), "Zm9vYmE=");
  EXPECT_EQ(Base64Encode("foobar"), "Zm9vYmFy");
}

TEST(Base64, UsesTheWholeAlphabetAndBytesAbove127) {
  // Bytes with the high bit set catch a sign-extended char; these reach '+', '/' and zero bits.
  EXPECT_EQ(Base64Encode(std::string("\xfb\xff", 2)), "+/8=");
  EXPECT_EQ(Base64Encode(std::string("\xff\xff\xff", 3)), "////");
  EXPECT_EQ(Base64Encode(std::string("\x00", 1)), "AA==");
  EXPECT_EQ(Base64Encode(std::string("\x00\x00\x00", 3)), "AAAA");
  EXPECT_EQ(Base64Encode(std::string("\x89PNG\r\n\x1a\n", 8)), "iVBORw0KGgo=");
}

// An independent decoder, the plainest one: each character's 6 bits in turn.
std::string Decode(const std::string& text) {
  const std::string alphabet = "ABCDEFGHIJKLMNOPQRSTUVWXYZabcdefghijklmnopqrstuvwxyz0123456789+/";
  std::string bytes;
  unsigned bits = 0;
  int count = 0;
  for (const char c : text) {
    if (c == '=') break;
    bits = bits << 6 | static_cast<unsigned>(alphabet.find(c));
    count += 6;
    if (count >= 8) {
      count -= 8;
      bytes += static_cast<char>(bits >> count & 0xff);
    }
  }
  return bytes;
}

TEST(Base64, RandomBytesRoundTripWithPaddedLength) {
  std::mt19937 rng(6);
  std::uniform_int_distribution<int> byte(0, 255);
  for (std::size_t length = 0; length < 64; ++length) {
    std::string bytes;
    for (std::size_t i = 0; i < length; ++i) bytes += static_cast<char>(byte(rng));
    const std::string text = Base64Encode(bytes);
    EXPECT_EQ(text.size(), (length + 2) / 3 * 4);
    EXPECT_EQ(Decode(text), bytes) << "length " << length;
  }
}

}  // namespace
}  // namespace humsynth::report
