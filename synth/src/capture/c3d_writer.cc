// C3D writer: a header block, a parameter section (POINT, ANALOG and TRIAL groups) and the frames,
// in the byte order of the chosen processor. Positions are metres in memory and converted to the
// file's unit here. The reader (c3d_reader.cc) reads back everything written.

#include <humsynth/synth/base/atomic_file.h>
#include <humsynth/synth/base/input_error.h>
#include <humsynth/synth/capture/c3d.h>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <limits>
#include <stdexcept>
#include <string>
#include <utility>
#include <vector>

namespace humsynth::synth {
namespace {

constexpr std::size_t kBlock = 512;
constexpr std::size_t kMaxStringsPerParameter = 255;  // a dimension is one byte

class Encoder {
 public:
  explicit Encoder(C3dProcessor processor) : processor_(processor) {}

  void U8(std::string& out, unsigned v) const { out.push_back(static_cast<char>(v & 0xffu)); }

  void U16(std::string& out, std::uint16_t v) const {
    const char lo = static_cast<char>(v & 0xffu), hi = static_cast<char>(v >> 8);
    if (processor_ == C3dProcessor::kMips) {
      out.push_back(hi);
      out.push_back(lo);
    } else {
      out.push_back(lo);
      out.push_back(hi);
    }
  }

  void I16(std::string& out, std::int16_t v) const {
    std::uint16_t u;
    std::memcpy(&u, &v, 2);
    U16(out, u);
  }

  void F32(std::string& out, float v) const {
    if (processor_ == C3dProcessor::kDec) v *= 4.0f;  // DEC F floats hold 4x the value
    std::uint32_t u;
    std::memcpy(&u, &v, 4);
    const unsigned char b[4] = {static_cast<unsigned char>(u), static_cast<unsigned char>(u >> 8),
                                static_cast<unsigned char>(u >> 16),
                                static_cast<unsigned char>(u >> 24)};
    switch (processor_) {
      case C3dProcessor::kIntel:
        out.append({static_cast<char>(b[0]), static_cast<char>(b[1]), static_cast<char>(b[2]),
                    static_cast<char>(b[3])});
        break;
      case C3dProcessor::kDec:  // little-endian IEEE with the 16-bit halves swapped
        out.append({static_cast<char>(b[2]), static_cast<char>(b[3]), static_cast<char>(b[0]),
                    static_cast<char>(b[1])});
        break;
      case C3dProcessor::kMips:
        out.append({static_cast<char>(b[3]), static_cast<char>(b[2]), static_cast<char>(b[1]),
                    static_cast<char>(b[0])});
        break;
    }
  }

  unsigned ProcessorByte() const {
    switch (processor_) {
      case C3dProcessor::kIntel:
        return 84;
      case C3dProcessor::kDec:
        return 85;
      case C3dProcessor::kMips:
        return 86;
    }
    return 84;
  }

 private:
  C3dProcessor processor_;
};

/// Builds the parameter records; the offset-to-next fields are patched when the next record
/// starts (and the last one is left 0, which marks the end of the section).
class ParameterWriter {
 public:
  explicit ParameterWriter(const Encoder& e) : e_(e) {}

  void Group(int id, const std::string& name, const std::string& description) {
    Begin(-id, name);
    Description(description);
  }

  void Int16s(int group, const std::string& name, const std::vector<std::uint16_t>& values,
              bool scalar) {
    Begin(group, name);
    e_.U8(out_, 2);
    Dims(scalar ? std::vector<std::size_t>{} : std::vector<std::size_t>{values.size()});
    for (std::uint16_t v : values) e_.U16(out_, v);
    Description("");
  }

  void Float(int group, const std::string& name, float value) {
    Begin(group, name);
    e_.U8(out_, 4);
    Dims({});
    e_.F32(out_, value);
    Description("");
  }

  void Text(int group, const std::string& name, const std::string& value) {
    Begin(group, name);
    e_.U8(out_, static_cast<unsigned>(-1));
    Dims({value.size()});
    out_ += value;
    Description("");
  }

  /// A char array of `strings`, each padded with spaces to the longest (at least 1).
  void Texts(int group, const std::string& name, const std::vector<std::string>& strings) {
    std::size_t width = 1;
    for (const std::string& s : strings) width = std::max(width, s.size());
    Begin(group, name);
    e_.U8(out_, static_cast<unsigned>(-1));
    Dims({width, strings.size()});
    for (const std::string& s : strings) out_ += s + std::string(width - s.size(), ' ');
    Description("");
  }

  std::string Finish() {
    out_.resize((out_.size() + kBlock - 1) / kBlock * kBlock, '\0');
    return std::move(out_);
  }

 private:
  void Begin(int id, const std::string& name) {
    if (next_at_ != std::string::npos) {
      const std::size_t offset = out_.size() - next_at_;
      if (offset > 32767) throw InputError("C3D parameter " + name + " is too large");
      std::string word;
      e_.U16(word, static_cast<std::uint16_t>(offset));
      out_.replace(next_at_, 2, word);
    }
    e_.U8(out_, static_cast<unsigned>(name.size()));
    e_.U8(out_, static_cast<unsigned>(id));
    out_ += name;
    next_at_ = out_.size();
    e_.U16(out_, 0);
  }

  void Dims(const std::vector<std::size_t>& dims) {
    e_.U8(out_, static_cast<unsigned>(dims.size()));
    for (std::size_t d : dims) e_.U8(out_, static_cast<unsigned>(d));
  }

  void Description(const std::string& text) {
    e_.U8(out_, static_cast<unsigned>(text.size()));
    out_ += text;
  }

  const Encoder& e_;
  // The 4-byte parameter section header is written by the caller; records start at byte 4.
  std::string out_ = std::string(4, '\0');
  std::size_t next_at_ = std::string::npos;
};

double MetresPerUnit(const std::string& units) {
  if (units == "mm") return 0.001;
  if (units == "cm") return 0.01;
  if (units == "m") return 1.0;
  throw std::invalid_argument("MetresPerUnit: '" + units + "' is no LengthUnitName");
}

/// What the file will hold, checked to fit the format.
struct C3dLayout {
  double metres_per_unit = 1.0;  ///< of the file's unit
  std::size_t points = 0;
  std::size_t frames = 0;
  /// The scale the file will hold (float32); quantising with it makes int16 x scale the nearest
  /// representable value of what the reader reconstructs.
  double scale = 0.0;
  std::uint32_t first = 1;  ///< the first frame's number
  std::uint32_t last = 0;   ///< the last frame's number, first − 1 if there are none
};

C3dLayout CheckedLayout(const MarkerCapture& capture, const C3dWriteOptions& options) {
  C3dLayout layout;
  layout.metres_per_unit = MetresPerUnit(std::string(LengthUnitName(options.units)));
  const std::size_t points = layout.points = capture.labels.size();
  if (points == 0 && !capture.positions.empty()) {
    throw InputError("C3D: positions without labels");
  }
  if (points > 65535) {
    throw InputError("C3D holds at most 65535 points, got " + std::to_string(points));
  }
  if (points > 0 && capture.positions.size() % points != 0) {
    throw InputError("C3D: " + std::to_string(capture.positions.size()) +
                     " positions is not a whole number of frames of " + std::to_string(points) +
                     " points");
  }
  const std::size_t frames = layout.frames = points == 0 ? 0 : capture.positions.size() / points;
  if (frames > std::numeric_limits<std::uint32_t>::max() - 65536u) {
    throw InputError("C3D: too many frames (" + std::to_string(frames) + ")");
  }
  if (!(std::isfinite(capture.rate_hz) && capture.rate_hz > 0.0 &&
        capture.rate_hz <= std::numeric_limits<float>::max())) {
    throw InputError("C3D: the frame rate must be positive and finite, got " +
                     std::to_string(capture.rate_hz));
  }
  for (const std::string& label : capture.labels) {
    if (label.size() > 255) {
      throw InputError("C3D labels are at most 255 characters: '" + label + "'");
    }
  }
  const double scale = layout.scale = static_cast<float>(options.int16_scale);
  if (!options.float_storage && !(std::isfinite(scale) && scale > 0.0)) {
    throw InputError("C3D int16 scale must be positive and finite, got " +
                     std::to_string(options.int16_scale));
  }
  layout.first = capture.first_frame >= 1 && capture.first_frame <= 65535
                     ? static_cast<std::uint32_t>(capture.first_frame)
                     : 1u;
  layout.last = layout.first + static_cast<std::uint32_t>(frames) - 1u;
  return layout;
}

/// POINT:LABELS and DESCRIPTIONS (continued in LABELS2, ... past 255 labels), and the
/// non-marker points listed by type, as Vicon Plug-in Gait does (POINT:ANGLES, ...).
void WritePointNames(int group, const MarkerCapture& capture, std::size_t points,
                     ParameterWriter& w) {
  for (std::size_t begin = 0, k = 1; begin < points || k == 1;
       begin += kMaxStringsPerParameter, ++k) {
    const std::size_t end = std::min(points, begin + kMaxStringsPerParameter);
    const std::vector<std::string> chunk(capture.labels.begin() + begin,
                                         capture.labels.begin() + end);
    const std::string suffix = k == 1 ? "" : std::to_string(k);
    w.Texts(group, "LABELS" + suffix, chunk);
    w.Texts(group, "DESCRIPTIONS" + suffix, std::vector<std::string>(chunk.size(), ""));
  }
  const std::pair<PointType, const char*> kTypeLists[] = {
      {PointType::kAngle, "ANGLES"},   {PointType::kForce, "FORCES"},
      {PointType::kMoment, "MOMENTS"}, {PointType::kPower, "POWERS"},
      {PointType::kScalar, "SCALARS"}, {PointType::kReaction, "REACTIONS"}};
  for (const auto& [type, list] : kTypeLists) {
    std::vector<std::string> members;
    for (std::size_t i = 0; i < points && i < capture.types.size(); ++i) {
      if (capture.types[i] == type) members.push_back(capture.labels[i]);
    }
    for (std::size_t begin = 0, k = 1; begin < members.size();
         begin += kMaxStringsPerParameter, ++k) {
      const std::size_t end = std::min(members.size(), begin + kMaxStringsPerParameter);
      w.Texts(group, list + (k == 1 ? std::string() : std::to_string(k)),
              std::vector<std::string>(members.begin() + begin, members.begin() + end));
    }
  }
}

/// The parameter section (POINT, ANALOG and TRIAL groups) for data starting at `data_block`.
std::string ParameterSection(const Encoder& e, const MarkerCapture& capture,
                             const C3dWriteOptions& options, const C3dLayout& layout,
                             std::size_t data_block) {
  ParameterWriter w(e);
  constexpr int kPoint = 1, kAnalog = 2, kTrial = 3;
  w.Group(kPoint, "POINT", "3-D point parameters");
  w.Int16s(kPoint, "USED", {static_cast<std::uint16_t>(layout.points)}, true);
  if (layout.frames <= 65535) {
    w.Int16s(kPoint, "FRAMES", {static_cast<std::uint16_t>(layout.frames)}, true);
  } else {
    w.Float(kPoint, "FRAMES", static_cast<float>(layout.frames));  // as real tools do past 65535
  }
  w.Float(kPoint, "SCALE", options.float_storage ? -1.0f : static_cast<float>(layout.scale));
  w.Float(kPoint, "RATE", static_cast<float>(capture.rate_hz));
  w.Int16s(kPoint, "DATA_START", {static_cast<std::uint16_t>(data_block)}, true);
  w.Text(kPoint, "UNITS", std::string(LengthUnitName(options.units)));
  WritePointNames(kPoint, capture, layout.points, w);
  w.Group(kAnalog, "ANALOG", "analog data parameters");
  w.Int16s(kAnalog, "USED", {0}, true);
  w.Float(kAnalog, "RATE", static_cast<float>(capture.rate_hz));
  w.Group(kTrial, "TRIAL", "trial parameters");
  // 32-bit frame numbers as two 16-bit words, low then high.
  const std::uint32_t first = layout.first, last = layout.last;
  w.Int16s(kTrial, "ACTUAL_START_FIELD",
           {static_cast<std::uint16_t>(first & 0xffffu), static_cast<std::uint16_t>(first >> 16)},
           false);
  w.Int16s(kTrial, "ACTUAL_END_FIELD",
           {static_cast<std::uint16_t>(last & 0xffffu), static_cast<std::uint16_t>(last >> 16)},
           false);
  return w.Finish();
}

/// The header block.
void AppendHeader(const Encoder& e, const MarkerCapture& capture, const C3dWriteOptions& options,
                  const C3dLayout& layout, std::size_t data_block, std::string& out) {
  out.push_back(2);  // the parameter section starts at block 2
  out.push_back(0x50);
  e.U16(out, static_cast<std::uint16_t>(layout.points));
  e.U16(out, 0);  // analog samples per 3D frame
  e.U16(out, static_cast<std::uint16_t>(layout.first));
  e.U16(out, static_cast<std::uint16_t>(std::min<std::uint32_t>(layout.last, 65535u)));
  e.U16(out, 0);  // maximum interpolation gap: nothing was interpolated
  e.F32(out, options.float_storage ? -1.0f : static_cast<float>(layout.scale));
  e.U16(out, static_cast<std::uint16_t>(data_block));
  e.U16(out, 0);  // analog samples per frame per channel
  e.F32(out, static_cast<float>(capture.rate_hz));
  out.resize(kBlock, '\0');
}

/// The frames: per point x, y, z in the file's unit and a residual word (−1 for missing).
void AppendFrames(const Encoder& e, const MarkerCapture& capture, const C3dWriteOptions& options,
                  const C3dLayout& layout, std::string& out) {
  const double units_per_metre = 1.0 / layout.metres_per_unit;
  const double scale = layout.scale;
  for (std::size_t f = 0; f < layout.frames; ++f) {
    for (std::size_t i = 0; i < layout.points; ++i) {
      const Eigen::Vector3d& p = capture.positions[f * layout.points + i];
      const bool missing = !p.allFinite();
      if (options.float_storage) {
        for (int k = 0; k < 3; ++k) {
          const double v = missing ? 0.0 : p[k] * units_per_metre;
          if (std::abs(v) > std::numeric_limits<float>::max() / 4) {
            throw InputError("C3D frame " + std::to_string(f) + ", point '" + capture.labels[i] +
                             "': " + std::to_string(v) + " " +
                             std::string(LengthUnitName(options.units)) + " does not fit a float");
          }
          e.F32(out, static_cast<float>(v));
        }
        e.F32(out, missing ? -1.0f : 0.0f);
      } else {
        for (int k = 0; k < 3; ++k) {
          const double q = missing ? 0.0 : std::round(p[k] * units_per_metre / scale);
          if (q < -32768.0 || q > 32767.0) {
            throw InputError("C3D frame " + std::to_string(f) + ", point '" + capture.labels[i] +
                             "': " + std::to_string(p[k] * units_per_metre) + " " +
                             std::string(LengthUnitName(options.units)) +
                             " overflows int16 storage at scale " + std::to_string(scale) +
                             " (at most " + std::to_string(32767 * scale) + ")");
          }
          e.I16(out, static_cast<std::int16_t>(q));
        }
        e.I16(out, missing ? std::int16_t{-1} : std::int16_t{0});
      }
    }
  }
  out.resize((out.size() + kBlock - 1) / kBlock * kBlock, '\0');
}

}  // namespace

std::string EncodeC3d(const MarkerCapture& capture, const C3dWriteOptions& options) {
  const C3dLayout layout = CheckedLayout(capture, options);
  const Encoder e(options.processor);
  // The section's size decides where the data starts, which the section itself records.
  std::string section = ParameterSection(e, capture, options, layout, 2);
  const std::size_t param_blocks = section.size() / kBlock;
  if (param_blocks > 255) throw InputError("C3D parameter section too large");
  const std::size_t data_block = 2 + param_blocks;
  if (data_block > 65535) throw InputError("C3D parameter section too large");
  section = ParameterSection(e, capture, options, layout, data_block);
  section[0] = 1;
  section[1] = 0x50;
  section[2] = static_cast<char>(param_blocks);
  section[3] = static_cast<char>(e.ProcessorByte());

  std::string out;
  const std::size_t frame_bytes = layout.points * (options.float_storage ? 16 : 8);
  out.reserve(kBlock + section.size() + layout.frames * frame_bytes + kBlock);
  AppendHeader(e, capture, options, layout, data_block, out);
  out += section;
  AppendFrames(e, capture, options, layout, out);
  return out;
}

void WriteC3d(const std::string& path, const MarkerCapture& capture,
              const C3dWriteOptions& options) {
  WriteFileAtomically(path, EncodeC3d(capture, options));
}

}  // namespace humsynth::synth
