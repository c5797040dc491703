#include <humsynth/synth/base/atomic_file.h>
#include <humsynth/synth/base/input_error.h>
#include <unistd.h>

#include <cerrno>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <stdexcept>

namespace humsynth::synth {

void WriteFileAtomically(const std::string& path, std::string_view contents) {
  // The temporary name carries the process id so parallel writers never share one.
  const std::string temporary = path + ".tmp." + std::to_string(::getpid());
  auto fail = [&](const std::string& what) {
    std::error_code ignored;
    std::filesystem::remove(temporary, ignored);
    throw std::runtime_error(path + ": " + what + ": " + std::strerror(errno));
  };
  std::FILE* file = std::fopen(temporary.c_str(), "wb");
  if (!file) fail("cannot create a temporary file");
  const bool written = std::fwrite(contents.data(), 1, contents.size(), file) == contents.size();
  const bool flushed = std::fflush(file) == 0 && ::fsync(::fileno(file)) == 0;
  const bool closed = std::fclose(file) == 0;
  if (!written || !flushed || !closed) fail("cannot write");
  if (std::rename(temporary.c_str(), path.c_str()) != 0) fail("cannot rename into place");
}

std::string ReadFileBytes(const std::string& path) {
  std::FILE* file = std::fopen(path.c_str(), "rb");
  if (!file) throw InputError(path + ": cannot open: " + std::strerror(errno));
  // One sized read: a character-by-character stream copy ran at a tenth of the disk's speed.
  std::string bytes;
  char buffer[1 << 16];
  std::size_t n = 0;
  if (std::fseek(file, 0, SEEK_END) == 0) {
    const long size = std::ftell(file);
    if (size > 0) bytes.reserve(static_cast<std::size_t>(size));
    std::rewind(file);
  }
  while ((n = std::fread(buffer, 1, sizeof buffer, file)) > 0) bytes.append(buffer, n);
  const bool failed = std::ferror(file) != 0;
  std::fclose(file);
  if (failed) throw InputError(path + ": read failed");
  return bytes;
}

}  // namespace humsynth::synth
