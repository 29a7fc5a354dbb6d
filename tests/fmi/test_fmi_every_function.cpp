// Every exported FMI 2 and FMI 3 function, called through the raw function tables of the
// dlopen'ed FMUs (fmi_function_tables.hpp): in every state of an instance (instantiated,
// initialization mode, step mode, terminated), and with a null, a freed and a foreign instance
// pointer. Each call must answer with a status (never crash): OK, Warning or Discard, or Error
// with its reason in the instance's log; never Fatal; and terminate and free must still work
// afterwards. The tables are checked against the headers' function lists, so that a function
// added to the FMU without a call there fails the test. Bad arguments: test_fmi_bad_arguments.cpp.
#include "fmi/fmi_function_tables.hpp"

#include <cstring>
#include <set>

using namespace fmi_test;
using fmi_master::kError;
using fmi_master::kFatal;
using fmi_master::kOK;

namespace {

void every_function(const fs::path& file, int version) {
  auto fmu = Fmu::open(file);
  const Refs refs(*fmu);
  const Table table = version == 2 ? fmi2_table(fmu->fmi2()) : fmi3_table(fmu->fmi3());
  std::set<std::string> named;
  for (const auto& [name, call] : table) named.insert(name);
  CHECK(named == (version == 2 ? fmi2_names() : fmi3_names()));  // every exported function is called

  // A call that may change the instance's state gets a fresh instance brought to the phase;
  // the others (queries, and the refusals of what the FMU does not support) share one per phase.
  const auto may_change_state = [](const std::string& name) {
    for (const char* prefix : {"Set", "Enter", "Exit", "Terminate", "Reset", "DoStep", "DeSerialize", "Deserialize",
                               "Update", "Evaluate", "Activate", "Completed", "NewDiscrete", "Cancel"})
      if (name.compare(4, std::strlen(prefix), prefix) == 0) return true;
    return false;
  };
  std::size_t ok = 0, refused = 0;
  for (const Phase phase : kPhases) {
    auto shared = at(*fmu, phase);
    for (const auto& [name, call] : table) {
      INFO("FMI " << version << ", " << name << " in " << phase_name(phase));
      std::unique_ptr<Instance> fresh = may_change_state(name) ? at(*fmu, phase) : nullptr;
      Instance& in = fresh ? *fresh : *shared;
      const std::size_t before = in.log().size();
      const int status = call(in.handle(), refs);
      CHECK(status != kFatal);
      if (status >= kError) {
        CHECK(logged_error_since(in, before));  // an error always says why
        ++refused;
      } else if (status >= 0) {
        ++ok;
      }
      // The instance still answers; terminate and free work (free: the Instance's destructor).
      double x = 0;
      const int got = in.get_real(refs.sigma, x);
      CHECK((got == kOK || got == kError));
      if (fresh) {
        const int term = fresh->terminate();
        CHECK((term == kOK || term == kError));
      }
    }
    const int term = shared->terminate();
    CHECK((term == kOK || term == kError));
  }
  INFO(ok << " calls answered OK or Warning, " << refused << " refused with a logged reason");
  CHECK(ok > 0);
  CHECK(refused > 0);
}

// Every instance function with a null, a freed and a foreign (the master's own) instance pointer:
// fmiError (the reason on stderr: there is no instance whose logger could be called), no crash.
void unknown_instances(const fs::path& file, int version) {
  auto fmu = Fmu::open(file);
  const Refs refs(*fmu);
  const Table table = version == 2 ? fmi2_table(fmu->fmi2()) : fmi3_table(fmu->fmi3());
  void* freed = nullptr;
  {
    auto in = instantiate(*fmu, "freed");
    freed = in->handle();
  }  // freed here (fmiFreeInstance)
  double foreign_object[64] = {};
  void* const pointers[] = {nullptr, freed, foreign_object};
  const std::set<std::string> no_instance = {"fmi2GetTypesPlatform", "fmi2GetVersion", "fmi2Instantiate",
                                             "fmi2FreeInstance", "fmi3GetVersion", "fmi3InstantiateModelExchange",
                                             "fmi3InstantiateCoSimulation", "fmi3InstantiateScheduledExecution",
                                             "fmi3FreeInstance"};
  for (void* p : pointers) {
    for (const auto& [name, call] : table) {
      if (no_instance.count(name)) continue;
      INFO("FMI " << version << ", " << name << " with instance pointer " << p);
      CHECK(call(p, refs) == kError);
    }
    // Freeing an unknown pointer is refused, not a double free.
    if (version == 2)
      fmu->fmi2().fmi2FreeInstance(p);
    else
      fmu->fmi3().fmi3FreeInstance(p);
  }
  // A live instance still works after all that.
  auto in = at(*fmu, Phase::stepping);
  CHECK(in->set_real(refs.T, 720.0) == kOK);
  CHECK(in->do_step(0.0, 1.0) == kOK);
}

}  // namespace

TEST_CASE("FMI 2: every exported function in every state answers a status, errors with a logged reason", "[fmi][slow]") {
  every_function(kFmu2, 2);
}
TEST_CASE("FMI 3: every exported function in every state answers a status, errors with a logged reason", "[fmi][slow]") {
  every_function(kFmu3, 3);
}
TEST_CASE("FMI 2: a null, freed or foreign instance pointer is refused by every function", "[fmi]") {
  unknown_instances(kFmu2, 2);
}
TEST_CASE("FMI 3: a null, freed or foreign instance pointer is refused by every function", "[fmi]") {
  unknown_instances(kFmu3, 3);
}
