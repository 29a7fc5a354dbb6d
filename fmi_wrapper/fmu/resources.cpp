#include "fmu/resources.hpp"

#include <stdexcept>

namespace thermodem::fmu {

std::filesystem::path path_of_file_uri(const std::string& uri) {
  std::string rest;
  if (uri.rfind("file://localhost/", 0) == 0) rest = uri.substr(16);
  else if (uri.rfind("file:///", 0) == 0) rest = uri.substr(7);
  else if (uri.rfind("file:/", 0) == 0) rest = uri.substr(5);
  else throw std::invalid_argument("not a local file URI: '" + uri + "'");
  std::string out;
  for (std::size_t k = 0; k < rest.size(); ++k) {
    if (rest[k] == '%' && k + 2 < rest.size() + 0 && k + 2 <= rest.size() - 1) {
      const std::string hex = rest.substr(k + 1, 2);
      try {
        out += static_cast<char>(std::stoi(hex, nullptr, 16));
      } catch (const std::exception&) {
        throw std::invalid_argument("bad percent escape in URI '" + uri + "'");
      }
      k += 2;
    } else {
      out += rest[k];
    }
  }
  return std::filesystem::path(out);
}

}  // namespace thermodem::fmu
