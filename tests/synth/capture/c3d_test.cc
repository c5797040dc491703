// C3D reader and writer: writer -> reader round trips over every processor x storage x unit,
// damaged files that must fail with an InputError naming the place, and the real captures in
// ../shared/mocap with the facts their README gives.

#include <gmock/gmock.h>
#include <gtest/gtest.h>
#include <humsynth/synth/base/atomic_file.h>
#include <humsynth/synth/capture/c3d.h>
#include <humsynth/synth/base/input_error.h>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <filesystem>
#include <limits>
#include <random>
#include <set>
#include <string>
#include <tuple>
#include <vector>

#include "support/test_support.h"

namespace humsynth::synth {
namespace {

using ::testing::HasSubstr;

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

bool AllNaN(const Eigen::Vector3d& p) {
  return std::isnan(p.x()) && std::isnan(p.y()) && std::isnan(p.z());
}

// ---------------------------------------------------------------------------------------------
// Helpers

/// A capture of `points` markers over `frames` frames inside a 3 m cube, with about 5 % of the
/// samples missing and, when there are enough points, a `Subject:` prefix and a duplicate label.
MarkerCapture SyntheticCapture(int frames, int points, std::uint64_t seed = testing::kSeed) {
  MarkerCapture c;
  c.format = "C3D";
  c.rate_hz = 123.5;  // exactly representable in float32
  c.first_frame = 7;
  c.units = "mm";
  std::mt19937_64 rng(seed);
  std::uniform_real_distribution<double> coord(-1.5, 1.5);
  std::uniform_real_distribution<double> u(0.0, 1.0);
  for (int i = 0; i < points; ++i) {
    c.labels.push_back(i == 0 ? "Subject:LASI" : "M" + std::to_string(i));
  }
  if (points >= 3) c.labels[2] = c.labels[1];  // duplicates are kept
  c.types.assign(points, PointType::kMarker);
  c.positions.resize(static_cast<std::size_t>(frames) * points);
  for (auto& p : c.positions) {
    p = u(rng) < 0.05 ? Eigen::Vector3d(kNaN, kNaN, kNaN)
                      : Eigen::Vector3d(coord(rng), coord(rng), coord(rng));
  }
  return c;
}

std::string ProcessorName(C3dProcessor p) {
  switch (p) {
    case C3dProcessor::kIntel:
      return "Intel";
    case C3dProcessor::kDec:
      return "Dec";
    case C3dProcessor::kMips:
      return "Mips";
  }
  return "?";
}

/// Little/big-endian 16-bit access to test bytes (the writer's byte order for `p`).
std::uint16_t GetU16(const std::string& b, std::size_t at, C3dProcessor p = C3dProcessor::kIntel) {
  const auto lo = static_cast<unsigned char>(b[at]), hi = static_cast<unsigned char>(b[at + 1]);
  return p == C3dProcessor::kMips ? static_cast<std::uint16_t>(lo << 8 | hi)
                                  : static_cast<std::uint16_t>(hi << 8 | lo);
}

void PutU16(std::string& b, std::size_t at, std::uint16_t v) {  // Intel order
  b[at] = static_cast<char>(v & 0xff);
  b[at + 1] = static_cast<char>(v >> 8);
}

void PutF32(std::string& b, std::size_t at, float v) {  // Intel order
  std::memcpy(&b[at], &v, 4);
}

float GetF32(const std::string& b, std::size_t at) {  // Intel order
  float v;
  std::memcpy(&v, &b[at], 4);
  return v;
}

/// Offset of the data of the first parameter record named `name` (found by its length byte,
/// a positive group id and the name), in bytes written by EncodeC3d. Fails the test if absent.
std::size_t ParameterData(const std::string& b, const std::string& name) {
  for (std::size_t at = b.find(name); at != std::string::npos; at = b.find(name, at + 1)) {
    if (at < 2 || static_cast<unsigned char>(b[at - 2]) != name.size()) continue;
    if (static_cast<signed char>(b[at - 1]) <= 0) continue;  // a group, not a parameter
    const std::size_t type_at = at + name.size() + 2;
    const std::size_t ndims = static_cast<unsigned char>(b[type_at + 1]);
    return type_at + 2 + ndims;
  }
  ADD_FAILURE() << "no parameter " << name;
  return 0;
}

/// Offset of the record (its name-length byte) of the first parameter named `name`.
std::size_t ParameterRecord(const std::string& b, const std::string& name) {
  const std::size_t data = ParameterData(b, name);
  const std::size_t at = b.rfind(name, data);
  return at - 2;
}

/// The Intel-float capture every malformed-input test damages: 4 points, 16 frames, so the data
/// is exactly two 512-byte blocks (16 frames x 4 points x 16 bytes) with no padding.
std::string SmallFile() { return EncodeC3d(SyntheticCapture(16, 4), C3dWriteOptions{}); }

constexpr const char* kPath = "/tmp/damaged.c3d";

/// Runs ParseC3d on `bytes` and returns the InputError message (empty if none was thrown).
std::string ParseError(const std::string& bytes) {
  try {
    ParseC3d(bytes, kPath);
  } catch (const InputError& e) {
    return e.what();
  }
  return "";
}

/// Rebuilds the data section of an Intel file written by EncodeC3d with `analog` extra words
/// after the points of every frame, holding `fill` (float or int16 as the storage says).
std::string InsertAnalog(const std::string& b, int frames, int points, bool float_storage,
                         int analog, double fill) {
  const std::size_t data_at = (GetU16(b, 16) - 1) * 512u;
  const std::size_t word = float_storage ? 4 : 2;
  const std::size_t point_bytes = points * 4 * word;
  std::string out = b.substr(0, data_at);
  for (int f = 0; f < frames; ++f) {
    out += b.substr(data_at + f * point_bytes, point_bytes);
    for (int k = 0; k < analog; ++k) {
      std::string w(word, '\0');
      if (float_storage) {
        PutF32(w, 0, static_cast<float>(fill));
      } else {
        PutU16(w, 0, static_cast<std::uint16_t>(static_cast<std::int16_t>(fill)));
      }
      out += w;
    }
  }
  out.resize((out.size() + 511) / 512 * 512, '\0');
  return out;
}

/// Within `tol` metres, or both missing.
::testing::AssertionResult SameSample(const Eigen::Vector3d& actual,
                                      const Eigen::Vector3d& expected, double tol) {
  if (expected.hasNaN() || actual.hasNaN()) {
    if (expected.hasNaN() && AllNaN(actual)) return ::testing::AssertionSuccess();
    return ::testing::AssertionFailure() << "missing mismatch: actual " << actual.transpose()
                                         << " expected " << expected.transpose();
  }
  return testing::MatrixNear(actual, expected, tol);
}

double MissingFraction(const MarkerCapture& c) {
  std::size_t missing = 0;
  for (const auto& p : c.positions) missing += p.hasNaN();
  return c.positions.empty() ? 0.0 : static_cast<double>(missing) / c.positions.size();
}

// ---------------------------------------------------------------------------------------------
// Writer -> reader round trips

using RoundTripParam = std::tuple<C3dProcessor, bool, std::string>;

class C3dRoundTrip : public ::testing::TestWithParam<RoundTripParam> {};

TEST_P(C3dRoundTrip, KeepsCoordinatesLabelsMissingSamplesAndHeader) {
  const auto& [processor, float_storage, units] = GetParam();
  const MarkerCapture in = SyntheticCapture(37, 9);
  C3dWriteOptions options;
  options.processor = processor;
  options.float_storage = float_storage;
  options.units = ParseLengthUnit(units, "units");
  // 0.1 mm a step in every unit, so the 3 m cube fits int16 (32767 x 0.1 mm = 3.28 m).
  const double metres_per_unit = units == "mm" ? 1e-3 : units == "cm" ? 1e-2 : 1.0;
  options.int16_scale = 1e-4 / metres_per_unit;
  const std::string bytes = EncodeC3d(in, options);
  ASSERT_EQ(bytes.size() % 512, 0u);

  const MarkerCapture out = ParseC3d(bytes, "roundtrip.c3d");
  EXPECT_EQ(out.path, "roundtrip.c3d");
  EXPECT_EQ(out.format, "C3D");
  EXPECT_EQ(out.units, units);
  EXPECT_EQ(out.rate_hz, in.rate_hz);
  EXPECT_EQ(out.first_frame, in.first_frame);
  EXPECT_EQ(out.up_axis, 'z');
  EXPECT_EQ(out.labels, in.labels);
  EXPECT_EQ(out.types, in.types);
  ASSERT_EQ(out.FrameCount(), in.FrameCount());
  ASSERT_EQ(out.PointCount(), in.PointCount());

  // Tolerances from the storage:
  // float: the writer rounds v = x / metres_per_unit (file units, exact to 2 ulp of double) to
  //   the nearest float32, an error of at most 2^-24 |v| (unit round-off); DEC's x4 and /4 are
  //   exact powers of two; the reader's conversion back to metres adds 1 ulp of double. So
  //   |x' - x| <= 2^-24 |x| + 4 * 2^-53 |x|.
  // int16: the writer stores q = round(v / s) with s the float32 scale the file holds, so
  //   |q s - v| <= s / 2 in file units, i.e. s / 2 * metres_per_unit in metres, plus a few ulp
  //   of the 1.5 m coordinates from the double products (< 1e-15 m).
  const double scale = static_cast<float>(options.int16_scale);
  for (int f = 0; f < in.FrameCount(); ++f) {
    for (int i = 0; i < in.PointCount(); ++i) {
      const Eigen::Vector3d& x = in.position(f, i);
      const double tol = float_storage ? (std::ldexp(1.0, -24) + 4 * std::ldexp(1.0, -53)) *
                                             x.cwiseAbs().maxCoeff() * std::sqrt(3.0)
                                       : scale / 2 * metres_per_unit * std::sqrt(3.0) + 1e-15;
      ASSERT_TRUE(SameSample(out.position(f, i), x, tol)) << "frame " << f << " point " << i;
    }
  }
}

INSTANTIATE_TEST_SUITE_P(AllProcessorsStoragesUnits, C3dRoundTrip,
                         ::testing::Combine(::testing::Values(C3dProcessor::kIntel,
                                                              C3dProcessor::kDec,
                                                              C3dProcessor::kMips),
                                            ::testing::Bool(), ::testing::Values("mm", "cm", "m")),
                         [](const ::testing::TestParamInfo<RoundTripParam>& info) {
                           return ProcessorName(std::get<0>(info.param)) +
                                  (std::get<1>(info.param) ? "Float" : "Int16") + "_" +
                                  std::get<2>(info.param);
                         });

TEST(C3dWriter, FillsTheHeaderAndParameterSection) {
  for (C3dProcessor processor : {C3dProcessor::kIntel, C3dProcessor::kDec, C3dProcessor::kMips}) {
    SCOPED_TRACE(ProcessorName(processor));
    C3dWriteOptions options;
    options.processor = processor;
    options.float_storage = false;
    options.int16_scale = 0.25;  // exact in float32 and DEC
    const MarkerCapture in = SyntheticCapture(20, 5);
    const std::string b = EncodeC3d(in, options);
    EXPECT_EQ(b[0], 2);                                  // parameters at block 2
    EXPECT_EQ(static_cast<unsigned char>(b[1]), 0x50u);  // the C3D key
    EXPECT_EQ(GetU16(b, 2, processor), 5);               // points
    EXPECT_EQ(GetU16(b, 4, processor), 0);               // analog samples per frame
    EXPECT_EQ(GetU16(b, 6, processor), 7);               // first frame
    EXPECT_EQ(GetU16(b, 8, processor), 26);              // last frame = 7 + 20 - 1
    const std::size_t data_block = GetU16(b, 16, processor);
    EXPECT_EQ(data_block, 2u + static_cast<unsigned char>(b[512 + 2]));
    EXPECT_EQ(static_cast<unsigned char>(b[512 + 3]), processor == C3dProcessor::kIntel ? 84u
                                                      : processor == C3dProcessor::kDec ? 85u
                                                                                        : 86u);
    EXPECT_EQ(b.size(), (data_block - 1) * 512 + 1024u);  // 20 x 5 x 8 = 800 bytes: 2 blocks
    // Each missing sample: residual word -1 and zero coordinates.
    const std::size_t data_at = (data_block - 1) * 512;
    for (int f = 0; f < in.FrameCount(); ++f) {
      for (int i = 0; i < in.PointCount(); ++i) {
        if (in.Visible(f, i)) continue;
        const std::size_t at = data_at + (f * 5 + i) * 8;
        EXPECT_EQ(GetU16(b, at, processor), 0);
        EXPECT_EQ(GetU16(b, at + 2, processor), 0);
        EXPECT_EQ(GetU16(b, at + 4, processor), 0);
        EXPECT_EQ(GetU16(b, at + 6, processor), 0xffff);
      }
    }
  }
  // Intel float: the header scale is negative and the rate is the capture's.
  const std::string b = EncodeC3d(SyntheticCapture(3, 2));
  EXPECT_LT(GetF32(b, 12), 0.0f);
  EXPECT_EQ(GetF32(b, 20), 123.5f);
}

TEST(C3dWriter, RejectsValuesThatOverflowInt16) {
  MarkerCapture c = SyntheticCapture(4, 2);
  C3dWriteOptions options;
  options.float_storage = false;
  options.int16_scale = 0.1;  // mm: at most 3276.7 mm
  c.position(2, 1) = Eigen::Vector3d(0.1, 3.3, 0.0);
  EXPECT_THROW(EncodeC3d(c, options), InputError);
  c.position(2, 1) = Eigen::Vector3d(0.1, 3.2, 0.0);
  EXPECT_NO_THROW(EncodeC3d(c, options));
  c.position(2, 1) = Eigen::Vector3d(-3.3, 0.0, 0.0);
  EXPECT_THROW(EncodeC3d(c, options), InputError);
}

TEST(C3dWriter, RejectsBadOptionsAndCaptures) {
  const MarkerCapture c = SyntheticCapture(4, 2);
  C3dWriteOptions options;
  // Units are a LengthUnit: a word outside mm, cm and m is refused where it is read.
  EXPECT_THROW(ParseLengthUnit("in", "units"), InputError);
  options = {};
  options.float_storage = false;
  options.int16_scale = 0.0;
  EXPECT_THROW(EncodeC3d(c, options), InputError);
  MarkerCapture bad = c;
  bad.rate_hz = 0.0;
  EXPECT_THROW(EncodeC3d(bad), InputError);
  bad = c;
  bad.positions.pop_back();
  EXPECT_THROW(EncodeC3d(bad), InputError);
}

TEST(C3dWriter, WritesMoreThan65535Frames) {
  for (bool float_storage : {true, false}) {
    SCOPED_TRACE(float_storage ? "float" : "int16");
    MarkerCapture in = SyntheticCapture(70000, 1);
    in.first_frame = 1;
    C3dWriteOptions options;
    options.float_storage = float_storage;
    const std::string b = EncodeC3d(in, options);
    EXPECT_EQ(GetU16(b, 8), 65535);  // the header's last frame saturates
    const MarkerCapture out = ParseC3d(b, "long.c3d");
    ASSERT_EQ(out.FrameCount(), 70000);
    EXPECT_TRUE(SameSample(out.position(69999, 0), in.position(69999, 0), 1e-4));
    // The header's 65535 disagrees with POINT:FRAMES (a float) and TRIAL: said in the notes.
    EXPECT_THAT(out.notes, ::testing::Contains(HasSubstr("read 70000")));
  }
}

TEST(C3dWriter, WritesFrameCountsAbove32767AsUnsigned) {
  MarkerCapture in = SyntheticCapture(40000, 1);
  const std::string b = EncodeC3d(in);
  EXPECT_LT(static_cast<std::int16_t>(GetU16(b, ParameterData(b, "FRAMES"))), 0);
  const MarkerCapture out = ParseC3d(b, "long.c3d");
  EXPECT_EQ(out.FrameCount(), 40000);
  EXPECT_TRUE(out.notes.empty() ||
              std::none_of(out.notes.begin(), out.notes.end(), [](const std::string& n) {
                return n.find("FRAMES") != std::string::npos;
              }));
}

TEST(C3dWriter, WritesMoreThan255PointsInLabels2) {
  const MarkerCapture in = SyntheticCapture(3, 300);
  const std::string b = EncodeC3d(in);
  EXPECT_NE(b.find("LABELS2"), std::string::npos);
  const MarkerCapture out = ParseC3d(b, "many.c3d");
  EXPECT_EQ(out.labels, in.labels);
}

TEST(C3dWriter, PointTypesRoundTripThroughTypeLists) {
  MarkerCapture in = SyntheticCapture(5, 8);
  const PointType kinds[] = {PointType::kAngle, PointType::kForce,  PointType::kMoment,
                             PointType::kPower, PointType::kScalar, PointType::kReaction};
  for (int k = 0; k < 6; ++k) {
    in.labels[2 + k] = "Out" + std::to_string(k);
    in.types[2 + k] = kinds[k];
  }
  const MarkerCapture out = ParseC3d(EncodeC3d(in), "types.c3d");
  EXPECT_EQ(out.types, in.types);
  EXPECT_EQ(out.MarkerIndex("LASI"), 0);   // Subject: prefix stripped by MarkerLabel
  EXPECT_EQ(out.MarkerIndex("Out0"), -1);  // an angle, not a marker
}

TEST(C3dWriter, WriteC3dThenReadC3d) {
  const auto dir = std::filesystem::temp_directory_path() /
                   ("humsynth_c3d_test_" + std::to_string(std::random_device{}()));
  std::filesystem::create_directories(dir);
  const std::string path = (dir / "capture.c3d").string();
  const MarkerCapture in = SyntheticCapture(10, 3);
  WriteC3d(path, in);
  const MarkerCapture out = ReadC3d(path);
  EXPECT_EQ(out.path, path);
  EXPECT_EQ(out.labels, in.labels);
  EXPECT_EQ(ReadFileBytes(path), EncodeC3d(in));
  std::filesystem::remove_all(dir);
  EXPECT_THROW(ReadC3d(path), InputError);
}

// ---------------------------------------------------------------------------------------------
// Reader features on damaged-on-purpose writer output

TEST(C3dReader, LabelsLoseNulPaddingAndSurroundingSpaces) {
  MarkerCapture in = SyntheticCapture(2, 3);
  in.labels = {std::string(" Bob:RASI\0\0", 11), "  LASI  ", std::string("\0T10 ", 5)};
  const MarkerCapture out = ParseC3d(EncodeC3d(in), "labels.c3d");
  EXPECT_THAT(out.labels, ::testing::ElementsAre("Bob:RASI", "LASI", "T10"));
}

TEST(C3dReader, NanCoordinatesAndExactZeroAreMissing) {
  MarkerCapture in = SyntheticCapture(16, 4);
  in.position(3, 1) = Eigen::Vector3d(0.5, 0.5, 0.5);
  in.position(4, 2) = Eigen::Vector3d(0.5, 0.5, 0.5);
  std::string b = EncodeC3d(in);
  const std::size_t data_at = (GetU16(b, 16) - 1) * 512u;
  // Frame 3, point 1: NaN x with residual 0. Frame 4, point 2: exact (0,0,0) with residual 0.
  PutF32(b, data_at + (3 * 4 + 1) * 16, std::numeric_limits<float>::quiet_NaN());
  for (int k = 0; k < 3; ++k) PutF32(b, data_at + (4 * 4 + 2) * 16 + 4 * k, 0.0f);
  EXPECT_EQ(GetF32(b, data_at + (4 * 4 + 2) * 16 + 12), 0.0f);
  const MarkerCapture out = ParseC3d(b, "nan.c3d");
  EXPECT_TRUE(AllNaN(out.position(3, 1)));
  EXPECT_TRUE(AllNaN(out.position(4, 2)));
  EXPECT_TRUE(out.Visible(3, 0));
}

TEST(C3dReader, ZeroDataStartFallsBackToHeaderWord9) {
  std::string b = SmallFile();
  PutU16(b, ParameterData(b, "DATA_START"), 0);
  const MarkerCapture out = ParseC3d(b, "ds0.c3d");
  EXPECT_EQ(out.FrameCount(), 16);
  EXPECT_THAT(out.notes, ::testing::Contains(HasSubstr("DATA_START is 0")));
  EXPECT_TRUE(SameSample(out.position(15, 3), SyntheticCapture(16, 4).position(15, 3), 1e-6));
}

TEST(C3dReader, PicksTheFrameCountTheDataHolds) {
  const MarkerCapture in = SyntheticCapture(16, 4);
  {
    std::string b = SmallFile();  // data exactly 16 frames long
    PutU16(b, ParameterData(b, "FRAMES"), 17);
    const MarkerCapture out = ParseC3d(b, "frames.c3d");
    EXPECT_EQ(out.FrameCount(), 16);
    EXPECT_THAT(out.notes, ::testing::Contains(HasSubstr("POINT:FRAMES says 17")));
  }
  {
    std::string b = SmallFile();
    PutU16(b, ParameterData(b, "FRAMES"), 12);  // the header and TRIAL still say 16
    const MarkerCapture out = ParseC3d(b, "frames.c3d");
    EXPECT_EQ(out.FrameCount(), 16);
    EXPECT_THAT(out.notes, ::testing::Contains(HasSubstr("read 16")));
  }
  {
    std::string b = SmallFile();
    PutU16(b, 8, 7 + 15 + 1);  // the header claims 17 frames, POINT:FRAMES and TRIAL 16
    EXPECT_EQ(ParseC3d(b, "frames.c3d").FrameCount(), 16);
  }
}

TEST(C3dReader, FloatPointFramesParameterIsRead) {
  // Past 65535 frames the writer stores POINT:FRAMES as a float, as some tools do.
  MarkerCapture in = SyntheticCapture(66000, 1);
  std::string b = EncodeC3d(in);
  const std::size_t at = ParameterData(b, "FRAMES");
  EXPECT_EQ(static_cast<signed char>(b[at - 2]), 4);  // type byte: float
  EXPECT_EQ(GetF32(b, at), 66000.0f);
  // Without TRIAL's fields the float POINT:FRAMES alone gives the count.
  const std::size_t trial = ParameterData(b, "ACTUAL_END_FIELD");
  PutU16(b, trial, 0);
  PutU16(b, trial + 2, 0);
  EXPECT_EQ(ParseC3d(b, "long.c3d").FrameCount(), 66000);
}

TEST(C3dReader, SkipsInterleavedAnalogSamples) {
  for (bool float_storage : {true, false}) {
    SCOPED_TRACE(float_storage ? "float" : "int16");
    const MarkerCapture in = SyntheticCapture(16, 4);
    C3dWriteOptions options;
    options.float_storage = float_storage;
    const std::string plain = EncodeC3d(in, options);
    const MarkerCapture expected = ParseC3d(plain, "plain.c3d");
    // 2 channels x 3 samples a frame, filled with values that would look like coordinates.
    std::string b = InsertAnalog(plain, 16, 4, float_storage, 6, 1234);
    PutU16(b, 4, 6);   // header word 3: analog samples per 3D frame
    PutU16(b, 18, 3);  // header word 10: samples per channel per frame
    // ANALOG:USED = 2 channels: the second USED, in the ANALOG group.
    const std::size_t analog_group = b.find("ANALOG");
    const std::size_t used = analog_group + ParameterData(b.substr(analog_group), "USED");
    PutU16(b, used, 2);
    const MarkerCapture out = ParseC3d(b, "analog.c3d");
    ASSERT_EQ(out.FrameCount(), 16);
    EXPECT_TRUE(std::none_of(out.notes.begin(), out.notes.end(), [](const std::string& n) {
      return n.find("analog") != std::string::npos;
    })) << ::testing::PrintToString(out.notes);
    for (std::size_t k = 0; k < out.positions.size(); ++k) {
      ASSERT_TRUE(SameSample(out.positions[k], expected.positions[k], 0.0)) << k;
    }
    // The header alone (no ANALOG group agreeing) still decides the layout, with a note.
    PutU16(b, used, 0);
    const MarkerCapture header_only = ParseC3d(b, "analog.c3d");
    EXPECT_THAT(header_only.notes, ::testing::Contains(HasSubstr("header word 3 says 6")));
    EXPECT_TRUE(SameSample(header_only.position(15, 3), expected.position(15, 3), 0.0));
    // Analog words declared in the header with no ANALOG group at all (renamed away here).
    b[analog_group + 5] = 'X';
    const MarkerCapture no_group = ParseC3d(b, "analog.c3d");
    EXPECT_THAT(no_group.notes, ::testing::Contains(HasSubstr("there is no ANALOG group")));
    EXPECT_TRUE(SameSample(no_group.position(15, 3), expected.position(15, 3), 0.0));
  }
}

TEST(C3dReader, TakesTheFirstUsedLabelsWhenLabelsHasMoreSlots) {
  std::string b = SmallFile();
  PutU16(b, 2, 3);
  PutU16(b, ParameterData(b, "USED"), 3);
  const MarkerCapture out = ParseC3d(b, "slots.c3d");
  EXPECT_THAT(out.labels, ::testing::ElementsAre("Subject:LASI", "M1", "M1"));
}

TEST(C3dReader, AcceptsUpperCaseUnitsAndKeepsTheDeclaredUnit) {
  C3dWriteOptions options;
  options.units = LengthUnit::kCentimetre;
  const MarkerCapture in = SyntheticCapture(4, 2);
  std::string b = EncodeC3d(in, options);
  const std::size_t at = ParameterData(b, "UNITS");
  b[at] = 'C';
  b[at + 1] = 'M';
  const MarkerCapture out = ParseC3d(b, "units.c3d");
  EXPECT_EQ(out.units, "cm");
  EXPECT_TRUE(SameSample(out.position(1, 1), in.position(1, 1), 1e-7));
}

// ---------------------------------------------------------------------------------------------
// Malformed input: an InputError naming the file and the place, never a crash or a huge
// allocation.

TEST(C3dMalformed, TooShortForAHeader) {
  const std::string e = ParseError(SmallFile().substr(0, 300));
  EXPECT_THAT(e, HasSubstr(kPath));
  EXPECT_THAT(e, HasSubstr("byte 0: the 512-byte header"));
  EXPECT_THAT(ParseError(""), HasSubstr("byte 0"));
}

TEST(C3dMalformed, WrongMagic) {
  std::string b = SmallFile();
  b[1] = 0x51;
  EXPECT_THAT(ParseError(b), HasSubstr("byte 1: not a C3D file"));
}

TEST(C3dMalformed, ParameterBlockPointerPastTheEnd) {
  std::string b = SmallFile();
  b[0] = static_cast<char>(200);
  EXPECT_THAT(ParseError(b), HasSubstr("byte 101888: the parameter section header"));
  b[0] = 1;
  EXPECT_THAT(ParseError(b), HasSubstr("byte 0: the parameter section starts at block 1"));
  b[0] = 0;
  EXPECT_THAT(ParseError(b), HasSubstr("byte 0"));
}

TEST(C3dMalformed, ParameterBlockCountPastTheEnd) {
  std::string b = SmallFile();
  b[512 + 2] = static_cast<char>(250);
  EXPECT_THAT(ParseError(b), HasSubstr("the parameter section (250 blocks"));
  b[512 + 2] = 0;
  EXPECT_THAT(ParseError(b), HasSubstr("byte 514: the parameter section is 0 blocks long"));
}

TEST(C3dMalformed, UnknownProcessor) {
  std::string b = SmallFile();
  b[512 + 3] = 99;
  EXPECT_THAT(ParseError(b), HasSubstr("byte 515: unknown processor type 99"));
}

TEST(C3dMalformed, TruncatedInTheParameterSection) {
  const std::string e = ParseError(SmallFile().substr(0, 700));
  EXPECT_THAT(e, HasSubstr(kPath));
  EXPECT_THAT(e, HasSubstr("parameter section"));
}

TEST(C3dMalformed, TruncatedInTheData) {
  const std::string b = SmallFile();
  const std::size_t data_at = (GetU16(b, 16) - 1) * 512u;
  // 10.5 frames of 64 bytes left: frame 11 is past the end.
  const std::string e = ParseError(b.substr(0, data_at + 10 * 64 + 32));
  EXPECT_THAT(e, HasSubstr("byte " + std::to_string(data_at + 640) + ": frame 11 of 16"));
  EXPECT_THAT(e, HasSubstr("holds only 672 bytes of data"));
}

TEST(C3dMalformed, OffsetThatPointsBackwards) {
  std::string b = SmallFile();
  // The first record (the POINT group) at byte 516: name "POINT", then its offset to next.
  ASSERT_EQ(b.substr(518, 5), "POINT");
  PutU16(b, 523, static_cast<std::uint16_t>(-7));
  EXPECT_THAT(ParseError(b), HasSubstr("byte 523: record POINT has offset to next -7"));
  PutU16(b, 523, 1);
  EXPECT_THAT(ParseError(b), HasSubstr("offset to next 1"));
}

TEST(C3dMalformed, AbsurdPointCount) {
  std::string b = SmallFile();
  PutU16(b, 2, 30000);
  PutU16(b, ParameterData(b, "USED"), 30000);
  const std::string e = ParseError(b);
  EXPECT_THAT(e, HasSubstr("POINT:USED is 30000"));
  EXPECT_THAT(e, HasSubstr("holds only 1024 bytes of data"));
}

TEST(C3dMalformed, AbsurdFrameCount) {
  std::string b = SmallFile();
  PutU16(b, 8, 65535);
  PutU16(b, ParameterData(b, "FRAMES"), 65000);
  PutU16(b, ParameterData(b, "ACTUAL_END_FIELD") + 2, 5000);  // high word: 327 million frames
  const std::string e = ParseError(b);
  EXPECT_THAT(e, HasSubstr("frame 17 of 65000 is past the end of the file"));
  EXPECT_THAT(e, HasSubstr("POINT:FRAMES says 65000"));
}

TEST(C3dMalformed, DimensionsLargerThanTheSection) {
  std::string b = SmallFile();
  const std::size_t data = ParameterData(b, "LABELS");
  b[data - 2] = static_cast<char>(255);  // dims 255 x 255 chars
  b[data - 1] = static_cast<char>(255);
  const std::string e = ParseError(b);
  EXPECT_THAT(e, HasSubstr("parameter LABELS declares 65025 elements"));
  EXPECT_THAT(e, HasSubstr("byte " + std::to_string(data - 3)));
}

TEST(C3dMalformed, UnknownElementType) {
  std::string b = SmallFile();
  const std::size_t data = ParameterData(b, "RATE");
  b[data - 2] = 3;  // scalar: type byte, then ndims 0
  EXPECT_THAT(ParseError(b), HasSubstr("parameter RATE has element type 3"));
}

TEST(C3dMalformed, NonFiniteHeaderFloats) {
  std::string b = SmallFile();
  PutF32(b, 20, std::numeric_limits<float>::quiet_NaN());
  EXPECT_THAT(ParseError(b), HasSubstr("byte 20: header frame rate is nan"));
  b = SmallFile();
  PutF32(b, 12, std::numeric_limits<float>::infinity());
  EXPECT_THAT(ParseError(b), HasSubstr("byte 12: header scale factor is inf"));
}

TEST(C3dMalformed, ZeroOrNegativeRate) {
  std::string b = SmallFile();
  PutF32(b, 20, 0.0f);
  PutF32(b, ParameterData(b, "RATE"), 0.0f);
  EXPECT_THAT(ParseError(b), HasSubstr("byte 20: frame rate is 0 Hz"));
  PutF32(b, 20, -50.0f);
  PutF32(b, ParameterData(b, "RATE"), -50.0f);
  EXPECT_THAT(ParseError(b), HasSubstr("frame rate is -50 Hz"));
  // A bad POINT:RATE alone falls back to the header's rate, with a note.
  b = SmallFile();
  PutF32(b, ParameterData(b, "RATE"), -1.0f);
  const MarkerCapture out = ParseC3d(b, "rate.c3d");
  EXPECT_EQ(out.rate_hz, 123.5);
  EXPECT_THAT(out.notes, ::testing::Contains(HasSubstr("POINT:RATE is -1")));
}

TEST(C3dMalformed, NonFiniteOrZeroScale) {
  std::string b = SmallFile();
  PutF32(b, ParameterData(b, "SCALE"), std::numeric_limits<float>::quiet_NaN());
  EXPECT_THAT(ParseError(b), HasSubstr("parameter POINT:SCALE"));
  PutF32(b, ParameterData(b, "SCALE"), 0.0f);
  EXPECT_THAT(ParseError(b), HasSubstr("scale factor is 0"));
}

TEST(C3dMalformed, UnknownUnits) {
  std::string b = SmallFile();
  const std::size_t at = ParameterData(b, "UNITS");
  b[at] = 'i';
  b[at + 1] = 'n';
  const std::string e = ParseError(b);
  EXPECT_THAT(
      e, HasSubstr("parameter POINT:UNITS (byte " + std::to_string(ParameterRecord(b, "UNITS"))));
  EXPECT_THAT(e, HasSubstr("unknown length unit 'in'"));
}

TEST(C3dMalformed, DataStartOutsideTheFile) {
  std::string b = SmallFile();
  PutU16(b, 16, 1);
  PutU16(b, ParameterData(b, "DATA_START"), 1);
  EXPECT_THAT(ParseError(b), HasSubstr("byte 16: the data section starts at block 1"));
  PutU16(b, 16, 900);
  PutU16(b, ParameterData(b, "DATA_START"), 900);
  EXPECT_THAT(ParseError(b), HasSubstr("byte 16: the data section starts at byte 460288"));
}

// Every prefix of a valid file and thousands of random byte corruptions either parse or throw
// InputError: no crash, no hang, no other exception (ASan and UBSan watch the reads).
TEST(C3dMalformed, TruncationsAndRandomCorruptionNeverCrash) {
  for (C3dProcessor processor : {C3dProcessor::kIntel, C3dProcessor::kDec, C3dProcessor::kMips}) {
    for (bool float_storage : {true, false}) {
      C3dWriteOptions options;
      options.processor = processor;
      options.float_storage = float_storage;
      const std::string good = EncodeC3d(SyntheticCapture(16, 4), options);
      for (std::size_t n = 0; n < good.size(); n += 13) {
        try {
          ParseC3d(good.substr(0, n), kPath);
        } catch (const InputError&) {
        }
      }
      std::mt19937_64 rng(testing::kSeed);
      std::uniform_int_distribution<std::size_t> where(0, 1100);  // header and parameters
      std::uniform_int_distribution<int> byte(0, 255);
      for (int trial = 0; trial < 3000; ++trial) {
        std::string b = good;
        for (int k = 0; k < 1 + trial % 4; ++k) b[where(rng)] = static_cast<char>(byte(rng));
        try {
          const MarkerCapture c = ParseC3d(b, kPath);
          EXPECT_LE(c.positions.size() * 8, b.size());  // bounded by the file's size
        } catch (const InputError& e) {
          EXPECT_THAT(e.what(), HasSubstr(kPath));
        }
      }
    }
  }
}

// ---------------------------------------------------------------------------------------------
// Real captures (../shared/mocap)

std::string Mocap(const std::string& relative) {
  return (testing::SharedDir() / "mocap" / relative).string();
}

/// Every visible marker within a 20 m lab volume (|coordinate| < 10 m), in metres: a unit
/// mistake (mm read as m) would put them kilometres away, a missing scale at millimetres.
::testing::AssertionResult PlausibleMarkers(const MarkerCapture& c) {
  double largest = 0.0;
  std::size_t visible = 0;
  for (int f = 0; f < c.FrameCount(); ++f) {
    for (int i = 0; i < c.PointCount(); ++i) {
      if (c.types[i] != PointType::kMarker || !c.Visible(f, i)) continue;
      largest = std::max(largest, c.position(f, i).cwiseAbs().maxCoeff());
      ++visible;
    }
  }
  if (visible == 0) return ::testing::AssertionFailure() << "no visible marker";
  if (largest >= 10.0 || largest < 0.2) {
    return ::testing::AssertionFailure() << "largest |coordinate| " << largest << " m";
  }
  return ::testing::AssertionSuccess();
}

struct Expected {
  const char* file;
  int frames;
  double rate_hz;
  int points;
};

TEST(C3dSharedCaptures, FramesRateAndLabelCounts) {
  HUMSYNTH_REQUIRE_SHARED_MOCAP();
  const Expected kFiles[] = {
      {"pig_walk_pycgm/Movement_trial.c3d", 323, 120, 239},
      {"pig_walk_pycgm/Static_trial.c3d", 498, 120, 179},
      {"qualisys_gait/Qualisys.c3d", 340, 200, 55},
      {"func_hip_knee_qtm/right_hip.c3d", 1690, 100, 73},
      {"func_hip_knee_qtm/right_knee.c3d", 922, 100, 73},
      {"func_hip_knee_qtm/anat_pose_ECH.c3d", 875, 100, 73},
      {"shoulder_arm_vicon/Vicon.c3d", 580, 100, 51},
      {"cmu_01_01_jumps/01_01.c3d", 2751, 120, 42},  // 41 CMU markers + RBAC-1
      {"cmu_85_02_jumptwist/85_02.c3d", 810, 120, 41},
      {"hdm05_mm_walk_floor/HDM_mm_01-02_03_120.c3d", 3990, 120, 44},  // 41 + 3 unlabelled
      {"phoenix_dance_c3d/Dance.c3d", 499, 65.0533447265625, 40},
      {"optitrack_mocap36/mocap36.c3d", 1380, 100, 36},
      {"vicon_ws_dec_int_pig/PlugInC3D.c3d", 281, 60, 86},
      {"mips_int_mac/MACsample.c3d", 180, 60, 33},
      {"bts_gait_gappy/BTS.c3d", 675, 100, 22},
  };
  for (const Expected& x : kFiles) {
    SCOPED_TRACE(x.file);
    const MarkerCapture c = ReadC3d(Mocap(x.file));
    EXPECT_EQ(c.format, "C3D");
    EXPECT_EQ(c.FrameCount(), x.frames);
    EXPECT_EQ(c.rate_hz, x.rate_hz);
    EXPECT_EQ(c.PointCount(), x.points);
    EXPECT_EQ(c.types.size(), c.labels.size());
    EXPECT_EQ(c.units, "mm");
    EXPECT_EQ(c.up_axis, 'z');  // X_SCREEN/Y_SCREEN are not trusted
    EXPECT_TRUE(PlausibleMarkers(c));
  }
}

TEST(C3dSharedCaptures, Sample01SixEncodingsDecodeAlike) {
  HUMSYNTH_REQUIRE_SHARED_MOCAP();
  const MarkerCapture ref = ReadC3d(Mocap("c3dorg_sample01_gait/Eb015pi.c3d"));
  ASSERT_EQ(ref.FrameCount(), 450);
  EXPECT_EQ(ref.rate_hz, 50.0);
  ASSERT_EQ(ref.PointCount(), 26);  // POINT:USED 26 of POINT:LABELS' 48 slots
  EXPECT_EQ(ref.labels.front(), "RFT1");
  EXPECT_EQ(ref.labels.back(), "pv4");
  EXPECT_TRUE(PlausibleMarkers(ref));
  // int16 quantisation: POINT:SCALE is 0.08333 mm a step, so an int16 file is within s/2 of the
  // float file's value in mm (s/2 * 1e-3 m); the float files hold at most 2^-24 relative error
  // on top (< 2.5 m * 6e-8 = 1.5e-7 mm), covered by the 1e-9 m slack.
  const double tol = std::sqrt(3.0) * (0.0833333358 / 2 * 1e-3) + 1e-9;
  for (const char* name : {"pr", "vi", "vr", "si", "sr"}) {
    SCOPED_TRACE(name);
    const MarkerCapture c =
        ReadC3d(Mocap(std::string("c3dorg_sample01_gait/Eb015") + name + ".c3d"));
    EXPECT_EQ(c.labels, ref.labels);
    EXPECT_EQ(c.rate_hz, 50.0);
    ASSERT_EQ(c.FrameCount(), 450);
    for (std::size_t k = 0; k < c.positions.size(); ++k) {
      ASSERT_TRUE(SameSample(c.positions[k], ref.positions[k], tol)) << "sample " << k;
    }
  }
}

TEST(C3dSharedCaptures, PlugInGaitOutputsAreNotMarkers) {
  HUMSYNTH_REQUIRE_SHARED_MOCAP();
  const char* kPigMarkers[] = {"LFHD", "RFHD", "LBHD", "RBHD", "C7",   "T10",  "CLAV", "STRN",
                               "RBAK", "LSHO", "LUPA", "LELB", "LFRM", "LWRA", "LWRB", "LFIN",
                               "RSHO", "RUPA", "RELB", "RFRM", "RWRA", "RWRB", "RFIN", "LASI",
                               "RASI", "LPSI", "RPSI", "LTHI", "LKNE", "LTIB", "LANK", "LHEE",
                               "LTOE", "RTHI", "RKNE", "RTIB", "RANK", "RHEE", "RTOE"};
  for (const char* file :
       {"pig_walk_pycgm/Movement_trial.c3d", "pig_walk_pycgm/Static_trial.c3d"}) {
    SCOPED_TRACE(file);
    const MarkerCapture c = ReadC3d(Mocap(file));
    for (const char* m : kPigMarkers) EXPECT_GE(c.MarkerIndex(m), 0) << m;
    EXPECT_EQ(c.types[c.MarkerIndex("LKNE")], PointType::kMarker);
    const auto count = [&](PointType t) { return std::count(c.types.begin(), c.types.end(), t); };
    EXPECT_EQ(count(PointType::kAngle), 26);
    const int angle = static_cast<int>(std::find(c.labels.begin(), c.labels.end(), "LKneeAngles") -
                                       c.labels.begin());
    ASSERT_LT(angle, c.PointCount());
    EXPECT_EQ(c.types[angle], PointType::kAngle);
    EXPECT_EQ(c.MarkerIndex("LKneeAngles"), -1);
  }
  const MarkerCapture movement = ReadC3d(Mocap("pig_walk_pycgm/Movement_trial.c3d"));
  EXPECT_EQ(movement.first_frame, 695);
  const auto count = [&](PointType t) {
    return std::count(movement.types.begin(), movement.types.end(), t);
  };
  EXPECT_EQ(count(PointType::kForce), 20);
  EXPECT_EQ(count(PointType::kMoment), 18);
  EXPECT_EQ(count(PointType::kPower), 16);
}

TEST(C3dSharedCaptures, ViconDecInt16PlugInGait) {
  HUMSYNTH_REQUIRE_SHARED_MOCAP();
  const MarkerCapture c = ReadC3d(Mocap("vicon_ws_dec_int_pig/PlugInC3D.c3d"));
  // The README says 16 markers + 70 outputs. The file's 86 points are 18 marker names (RCLA and
  // LCLA included), 36 segment points (PELO..RTOL) and 32 outputs listed in POINT:ANGLES (10),
  // FORCES (8), MOMENTS (8) and POWERS (6): those 32 are what the reader can tell apart.
  const auto count = [&](PointType t) { return std::count(c.types.begin(), c.types.end(), t); };
  EXPECT_EQ(count(PointType::kAngle), 10);
  EXPECT_EQ(count(PointType::kForce), 8);
  EXPECT_EQ(count(PointType::kMoment), 8);
  EXPECT_EQ(count(PointType::kPower), 6);
  EXPECT_EQ(count(PointType::kMarker), 54);
  EXPECT_NEAR(MissingFraction(c), 0.432, 0.002);  // README: 43 %; the file: 43.2 %
}

TEST(C3dSharedCaptures, MissingFractionsMatchTheReadme) {
  HUMSYNTH_REQUIRE_SHARED_MOCAP();
  // README percentages, +-0.2 percentage points.
  EXPECT_NEAR(MissingFraction(ReadC3d(Mocap("shoulder_arm_vicon/Vicon.c3d"))), 0.010, 0.002);
  EXPECT_NEAR(MissingFraction(ReadC3d(Mocap("cmu_01_01_jumps/01_01.c3d"))), 0.024, 0.002);
  EXPECT_NEAR(MissingFraction(ReadC3d(Mocap("optitrack_mocap36/mocap36.c3d"))), 0.166, 0.002);
  EXPECT_NEAR(MissingFraction(ReadC3d(Mocap("bts_gait_gappy/BTS.c3d"))), 0.516, 0.002);
}

TEST(C3dSharedCaptures, CmuSpuriousMarkerIsAlmostEmpty) {
  HUMSYNTH_REQUIRE_SHARED_MOCAP();
  const MarkerCapture c = ReadC3d(Mocap("cmu_01_01_jumps/01_01.c3d"));
  EXPECT_EQ(c.first_frame, 40);
  const int i = c.MarkerIndex("RBAC-1");
  ASSERT_GE(i, 0);
  int visible = 0;
  for (int f = 0; f < c.FrameCount(); ++f) visible += c.Visible(f, i);
  EXPECT_NEAR(1.0 - static_cast<double>(visible) / c.FrameCount(), 0.997, 0.002);
  EXPECT_GE(c.MarkerIndex("RBAC"), 0);
}

TEST(C3dSharedCaptures, SubjectPrefixesAreKept) {
  HUMSYNTH_REQUIRE_SHARED_MOCAP();
  const MarkerCapture cmu = ReadC3d(Mocap("cmu_85_02_jumptwist/85_02.c3d"));
  for (const std::string& l : cmu.labels) EXPECT_EQ(l.rfind("Male:", 0), 0u) << l;
  EXPECT_GE(cmu.MarkerIndex("LFWT"), 0);

  const MarkerCapture hdm = ReadC3d(Mocap("hdm05_mm_walk_floor/HDM_mm_01-02_03_120.c3d"));
  int meinard = 0;
  for (const std::string& l : hdm.labels) meinard += l.rfind("meinard:", 0) == 0;
  EXPECT_EQ(meinard, 41);
  EXPECT_THAT(hdm.labels, ::testing::IsSupersetOf({"*0", "*1", "*2"}));  // the 3 unlabelled

  const MarkerCapture vicon = ReadC3d(Mocap("shoulder_arm_vicon/Vicon.c3d"));
  int daphnee = 0, boite = 0;
  for (const std::string& l : vicon.labels) {
    daphnee += l.rfind("Daphnee:", 0) == 0;
    boite += l.rfind("boite:", 0) == 0;
  }
  EXPECT_GT(daphnee, 0);
  EXPECT_GT(boite, 0);
  EXPECT_EQ(daphnee + boite, 51);
}

TEST(C3dSharedCaptures, PhoenixDanceQuirks) {
  HUMSYNTH_REQUIRE_SHARED_MOCAP();
  const MarkerCapture c = ReadC3d(Mocap("phoenix_dance_c3d/Dance.c3d"));
  // Rate 65.0533 Hz (a float32), POINT:FRAMES 500 vs the header's 499: the data holds exactly
  // 499 frames of 40 points and 8 analog words (the README says there is no ANALOG group; there
  // is one, ANALOG:USED 8, past the 3 parameter blocks the file declares).
  EXPECT_NEAR(c.rate_hz, 65.0533, 1e-4);
  EXPECT_EQ(c.FrameCount(), 499);
  EXPECT_THAT(c.notes, ::testing::Contains(HasSubstr("POINT:FRAMES says 500: read 499")));
  EXPECT_THAT(c.notes, ::testing::Contains(HasSubstr("POINT:DATA_START is 0")));
  EXPECT_THAT(c.notes, ::testing::Contains(HasSubstr("X_SCREEN +Y")));
  EXPECT_EQ(c.up_axis, 'z');
  EXPECT_EQ(MissingFraction(c), 0.0);
}

// The README says whole frames are missing "at start and end" (16.6 %). The file's 229 empty
// frames (16.59 %) are one run at the end, frames 1151..1379; every marker is visible in
// frames 0..1150. The count matches the README, the place does not: this tests the file.
TEST(C3dSharedCaptures, OptitrackWholeFramesMissingAtTheEnd) {
  HUMSYNTH_REQUIRE_SHARED_MOCAP();
  const MarkerCapture c = ReadC3d(Mocap("optitrack_mocap36/mocap36.c3d"));
  ASSERT_EQ(c.FrameCount(), 1380);
  std::vector<int> visible(c.FrameCount(), 0);
  for (int f = 0; f < c.FrameCount(); ++f) {
    for (int i = 0; i < c.PointCount(); ++i) visible[f] += c.Visible(f, i);
  }
  for (int f = 0; f < c.FrameCount(); ++f) {
    ASSERT_EQ(visible[f], f <= 1150 ? c.PointCount() : 0) << "frame " << f;
  }
}

TEST(C3dSharedCaptures, MipsInt16MacSample) {
  HUMSYNTH_REQUIRE_SHARED_MOCAP();
  const MarkerCapture c = ReadC3d(Mocap("mips_int_mac/MACsample.c3d"));
  EXPECT_EQ(c.units, "mm");                                            // stored "mm\0\0"
  EXPECT_EQ(std::count(c.labels.begin(), c.labels.end(), "RTHI"), 3);  // duplicates kept
  int never = 0;
  for (int i = 0; i < c.PointCount(); ++i) {
    bool seen = false;
    for (int f = 0; f < c.FrameCount(); ++f) seen = seen || c.Visible(f, i);
    never += !seen;
  }
  EXPECT_EQ(never, 8);
  // The header's scale (0.0551) and POINT:SCALE (0.0215) disagree; POINT:SCALE is used and the
  // disagreement is noted.
  EXPECT_THAT(c.notes, ::testing::Contains(HasSubstr("POINT:SCALE")));
}

TEST(C3dSharedCaptures, QualisysAndQtmFirstFrames) {
  HUMSYNTH_REQUIRE_SHARED_MOCAP();
  EXPECT_EQ(ReadC3d(Mocap("qualisys_gait/Qualisys.c3d")).first_frame, 705);
  const MarkerCapture hip = ReadC3d(Mocap("func_hip_knee_qtm/right_hip.c3d"));
  EXPECT_EQ(hip.first_frame, 18);
  EXPECT_GE(hip.MarkerIndex("RAMR1"), 0);  // the upstream typo
}

}  // namespace
}  // namespace humsynth::synth
