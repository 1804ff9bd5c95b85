#pragma once
// Writes a fuzz input to a per-process scratch file, for readers that need a path.
#include <unistd.h>

#include <cstdint>
#include <cstdio>
#include <string>

inline const std::string& fuzz_scratch_path() {
  static const std::string path = "/tmp/edwards_fuzz_" + std::to_string(getpid()) + ".h5";
  return path;
}

inline void fuzz_write_file(const std::string& path, const std::uint8_t* data, std::size_t size) {
  std::FILE* f = std::fopen(path.c_str(), "wb");
  if (!f) __builtin_trap();
  if (size) std::fwrite(data, 1, size, f);
  std::fclose(f);
}
