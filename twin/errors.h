// Errors by origin: a bad file names the file, the element and what was expected.
#pragma once

#include <stdexcept>
#include <string>

namespace egotwin::twin {

// A robot description, config or mesh file that cannot be used as given.
class ModelError : public std::runtime_error {
 public:
  ModelError(std::string file, std::string element, const std::string& what)
      : std::runtime_error(format(file, element, what)),
        file_(std::move(file)),
        element_(std::move(element)) {}

  const std::string& file() const { return file_; }
  const std::string& element() const { return element_; }

 private:
  static std::string format(const std::string& file, const std::string& element,
                            const std::string& what) {
    std::string s = file.empty() ? std::string() : file + ": ";
    if (!element.empty()) s += element + ": ";
    return s + what;
  }
  std::string file_;
  std::string element_;
};

}  // namespace egotwin::twin
