// What the tests of every exported FMI function share (test_fmi_every_function.cpp,
// test_fmi_bad_arguments.cpp): an instance of the small scenario brought to each phase, the
// value references a call uses, and per FMI version a table that calls every function of its
// header's list with arguments of the right shape.
#pragma once

#include "fmi/fmi_support.hpp"

#include <functional>
#include <memory>
#include <set>
#include <string>
#include <utility>
#include <vector>

namespace fmi_test {

enum class Phase { instantiated, initialization, stepping, terminated };
inline constexpr Phase kPhases[] = {Phase::instantiated, Phase::initialization, Phase::stepping, Phase::terminated};

const char* phase_name(Phase p);

// A fresh instance of the small scenario brought to phase p.
std::unique_ptr<Instance> at(Fmu& f, Phase p);

// The value references a call uses: a real input, a real output, an integer output, a string
// parameter, and one no variable has.
struct Refs {
  std::uint32_t T, sigma, bonds, scenario, unknown = 999999;
  explicit Refs(const Fmu& f)
      : T(vr_of(f, "T")), sigma(vr_of(f, "sigma_xx")), bonds(vr_of(f, "bonds")), scenario(vr_of(f, "scenario")) {}
};

// One FMI function called with arguments of the right shape (values that may or may not be
// valid in the instance's state). Returns its status; -1 for the functions without one.
using Call = std::function<int(void* c, const Refs& r)>;
using Table = std::vector<std::pair<std::string, Call>>;

// Every function of the version's list, each called once (the instance pointer given).
Table fmi2_table(const fmi_master::Fmi2Api& a);
Table fmi3_table(const fmi_master::Fmi3Api& a);

// The names of the version's function list (the header's X macro), to check a table is whole.
std::set<std::string> fmi2_names();
std::set<std::string> fmi3_names();

// Whether the instance's log grew by an Error (or worse) record since `before` records.
bool logged_error_since(const Instance& in, std::size_t before);

}  // namespace fmi_test
