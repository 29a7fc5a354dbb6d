// The files a scenario names besides itself: materials.<phase>.file, sample.load and
// stages[k].schedule.file (scenario_reader.cpp reads them; a new file key goes in both).
// `thermodem sweep` copies them into its output folder so that each run's scenario resolves
// there, on any machine that reaches the folder.
#pragma once

#include <filesystem>
#include <functional>
#include <string>

namespace dem {

// Returns the scenario text with the value of each file key replaced by relocate(key, file),
// `file` resolved against `base_dir` as the reader resolves it; the text unchanged when it
// names no file. Throws ScenarioError naming `origin` for text that is not YAML.
std::string relocate_input_files(
    const std::string& yaml_text, const std::string& origin, const std::filesystem::path& base_dir,
    const std::function<std::string(const std::string& key, const std::filesystem::path& file)>& relocate);

// A sweep's copy of an input file names the file it was copied from in input_origin_file(copy)
// (<copy>.origin): that file's absolute path, on one line. Messages about a copy (the failure
// rule's warning) name the original, the file the user wrote.
std::filesystem::path input_origin_file(const std::filesystem::path& copy);
// The file `file` is a copy of, per its .origin; empty when it has none.
std::filesystem::path input_origin(const std::filesystem::path& file);

}  // namespace dem
