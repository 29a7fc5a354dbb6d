// Every exported FMI 2 and FMI 3 function's arguments, through the raw function tables of the
// dlopen'ed FMUs: null arrays, unknown value references, the wrong variable type and wrong-size
// buffers are refused with Error and their reason in the instance's log, never a crash, and the
// instance steps on afterwards as if nothing happened.
#include "fmi/fmi_function_tables.hpp"

#include <functional>
#include <vector>

using namespace fmi_test;
using fmi_master::kError;
using fmi_master::kOK;

namespace {

// Value references and buffers: unknown references, the wrong type, null arrays, wrong sizes.
void bad_arguments(const fs::path& file, int version) {
  auto fmu = Fmu::open(file);
  const Refs r(*fmu);
  auto in = at(*fmu, Phase::stepping);
  void* c = in->handle();
  double d[2] = {};
  std::int32_t i[2] = {};
  const char* s[2] = {};
  struct Case {
    const char* what;
    std::function<int()> call;
  };
  std::vector<Case> cases;
  if (version == 2) {
    const auto& a = fmu->fmi2();
    cases = {
        {"GetReal of an unknown reference", [&] { return int(a.fmi2GetReal(c, &r.unknown, 1, d)); }},
        {"GetReal of an Integer variable", [&] { return int(a.fmi2GetReal(c, &r.bonds, 1, d)); }},
        {"GetInteger of a Real variable", [&] { return int(a.fmi2GetInteger(c, &r.sigma, 1, i)); }},
        {"GetString of a Real variable", [&] { return int(a.fmi2GetString(c, &r.sigma, 1, s)); }},
        {"GetReal with null references", [&] { return int(a.fmi2GetReal(c, nullptr, 1, d)); }},
        {"GetReal into a null array", [&] { return int(a.fmi2GetReal(c, &r.sigma, 1, nullptr)); }},
        {"SetReal from a null array", [&] { return int(a.fmi2SetReal(c, &r.T, 1, nullptr)); }},
        {"SetReal of an output", [&] { return int(a.fmi2SetReal(c, &r.sigma, 1, d)); }},
        {"SetString of a null string", [&] { return int(a.fmi2SetString(c, &r.scenario, 1, s)); }},
        {"SetDebugLogging with a null category", [&] { return int(a.fmi2SetDebugLogging(c, fmi2True, 1, nullptr)); }},
        {"GetFMUstate into a null pointer", [&] { return int(a.fmi2GetFMUstate(c, nullptr)); }},
        {"SerializedFMUstateSize into a null size", [&] {
           fmi2FMUstate st = nullptr;
           REQUIRE(a.fmi2GetFMUstate(c, &st) == fmi2OK);
           const int out = a.fmi2SerializedFMUstateSize(c, st, nullptr);
           a.fmi2FreeFMUstate(c, &st);
           return out;
         }},
        {"SerializeFMUstate into a buffer one byte short", [&] {
           fmi2FMUstate st = nullptr;
           REQUIRE(a.fmi2GetFMUstate(c, &st) == fmi2OK);
           size_t n = 0;
           REQUIRE(a.fmi2SerializedFMUstateSize(c, st, &n) == fmi2OK);
           std::vector<fmi2Byte> b(n - 1);
           const int out = a.fmi2SerializeFMUstate(c, st, b.data(), b.size());
           a.fmi2FreeFMUstate(c, &st);
           return out;
         }},
        {"DeSerializeFMUstate of null bytes", [&] {
           fmi2FMUstate st = nullptr;
           return int(a.fmi2DeSerializeFMUstate(c, nullptr, 64, &st));
         }},
        {"DoStep with a negative step", [&] { return int(a.fmi2DoStep(c, 0.0, -1.0, fmi2True)); }},
        {"DoStep at the wrong time", [&] { return int(a.fmi2DoStep(c, 5.0, 1.0, fmi2True)); }},
        {"GetRealStatus into a null pointer", [&] { return int(a.fmi2GetRealStatus(c, fmi2LastSuccessfulTime, nullptr)); }},
    };
  } else {
    const auto& a = fmu->fmi3();
    cases = {
        {"GetFloat64 of an unknown reference", [&] { return int(a.fmi3GetFloat64(c, &r.unknown, 1, d, 1)); }},
        {"GetFloat64 of an Int32 variable", [&] { return int(a.fmi3GetFloat64(c, &r.bonds, 1, d, 1)); }},
        {"GetInt32 of a Float64 variable", [&] { return int(a.fmi3GetInt32(c, &r.sigma, 1, i, 1)); }},
        {"GetFloat64 with nValues != nValueReferences", [&] { return int(a.fmi3GetFloat64(c, &r.sigma, 1, d, 2)); }},
        {"SetFloat64 with nValues != nValueReferences", [&] { return int(a.fmi3SetFloat64(c, &r.T, 1, d, 0)); }},
        {"GetFloat64 with null references", [&] { return int(a.fmi3GetFloat64(c, nullptr, 1, d, 1)); }},
        {"GetFloat64 into a null array", [&] { return int(a.fmi3GetFloat64(c, &r.sigma, 1, nullptr, 1)); }},
        {"SetString of a null string", [&] { return int(a.fmi3SetString(c, &r.scenario, 1, s, 1)); }},
        {"GetFMUState into a null pointer", [&] { return int(a.fmi3GetFMUState(c, nullptr)); }},
        {"SerializeFMUState into a buffer one byte short", [&] {
           fmi3FMUState st = nullptr;
           REQUIRE(a.fmi3GetFMUState(c, &st) == fmi3OK);
           size_t n = 0;
           REQUIRE(a.fmi3SerializedFMUStateSize(c, st, &n) == fmi3OK);
           std::vector<fmi3Byte> b(n - 1);
           const int out = a.fmi3SerializeFMUState(c, st, b.data(), b.size());
           a.fmi3FreeFMUState(c, &st);
           return out;
         }},
        {"DeserializeFMUState of null bytes", [&] {
           fmi3FMUState st = nullptr;
           return int(a.fmi3DeserializeFMUState(c, nullptr, 64, &st));
         }},
        {"DoStep with a negative step", [&] {
           fmi3Boolean e, t, early;
           fmi3Float64 last;
           return int(a.fmi3DoStep(c, 0.0, -1.0, fmi3True, &e, &t, &early, &last));
         }},
        {"DoStep at the wrong time", [&] {
           fmi3Boolean e, t, early;
           fmi3Float64 last;
           return int(a.fmi3DoStep(c, 5.0, 1.0, fmi3True, &e, &t, &early, &last));
         }},
    };
  }
  for (const Case& k : cases) {
    INFO("FMI " << version << ": " << k.what);
    const std::size_t before = in->log().size();
    CHECK(k.call() == kError);
    CHECK(logged_error_since(*in, before));
  }
  // After every refusal the instance steps on as if nothing happened.
  CHECK(in->set_real(r.T, 720.0) == kOK);
  CHECK(in->do_step(0.0, 1.0) == kOK);
  CHECK(in->terminate() == kOK);
}

}  // namespace

TEST_CASE("FMI 2: unknown references, wrong types, null arrays and short buffers are refused with a reason", "[fmi]") {
  bad_arguments(kFmu2, 2);
}
TEST_CASE("FMI 3: unknown references, wrong types, null arrays and short buffers are refused with a reason", "[fmi]") {
  bad_arguments(kFmu3, 3);
}
