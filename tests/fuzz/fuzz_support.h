// What the libFuzzer targets share: the input written to a file of their
// own (for parsers that read paths) and the rule that a parser may refuse
// input only by throwing std::exception (anything else, or a sanitizer
// report, is a finding).
#pragma once

#include <unistd.h>

#include <cstddef>
#include <cstdint>
#include <cstdlib>
#include <fstream>
#include <string>

namespace egotwin::fuzz {

// A folder for this process's input files: $EGOTWIN_FUZZ_TMP, else /dev/shm
// (memory) where it exists, else /tmp.
inline std::string scratchDir() {
  static const std::string dir = [] {
    const char* env = std::getenv("EGOTWIN_FUZZ_TMP");
    std::string base = env && *env ? env : (access("/dev/shm", W_OK) == 0 ? "/dev/shm" : "/tmp");
    return base + "/egotwin-fuzz-" + std::to_string(getpid());
  }();
  static const bool made = [] { return std::system(("mkdir -p '" + dir + "'").c_str()) == 0; }();
  (void)made;
  return dir;
}

// Writes the bytes to scratchDir()/NAME, overwriting, and returns its path.
inline std::string writeInput(const std::string& name, const std::uint8_t* data, std::size_t size) {
  const std::string path = scratchDir() + "/" + name;
  std::ofstream out(path, std::ios::binary | std::ios::trunc);
  out.write(reinterpret_cast<const char*>(data), static_cast<std::streamsize>(size));
  return path;
}

// Links in scratchDir() to the bundled assets, so that an input written
// beside them finds what it names as the bundled files do: robots/X.yaml
// reaches ../models, a scene's meshes/ its meshes.
inline void linkAssets(const std::string& assets) {
  static const bool linked = [&] {
    const std::string d = scratchDir();
    return std::system(("mkdir -p '" + d + "/robots' && ln -sfn '" + assets + "/models' '" + d + "/models' && ln -sfn '" +
                        assets + "/scenes/meshes' '" + d + "/meshes'")
                           .c_str()) == 0;
  }();
  (void)linked;
}

inline std::string asString(const std::uint8_t* data, std::size_t size) {
  return std::string(reinterpret_cast<const char*>(data), size);
}

}  // namespace egotwin::fuzz
