// The resources folder from what a master passes: a file URI (FMI 2 fmuResourceLocation)
// or a path (FMI 3 resourcePath).
#pragma once

#include <filesystem>
#include <string>

namespace thermodem::fmu {

// "file:///a/b%20c/resources", "file://localhost/a", "file:/a" -> "/a/..."; throws
// std::invalid_argument for another scheme or a relative path.
std::filesystem::path path_of_file_uri(const std::string& uri);

}  // namespace thermodem::fmu
