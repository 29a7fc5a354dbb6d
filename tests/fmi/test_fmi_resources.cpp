// An FMU state restored in another process, whose FMU was unzipped to another folder (fmusim
// --initial-fmu-state-file, thermodem cosim --restore-from): the state's scenario names its
// files relative to the resources folder, and finds them in the new one, with no warning.
#include "fmi/fmi_support.hpp"
#include "master/fmu_archive.hpp"
#include "support/cli.hpp"

using namespace fmi_test;
using fmi_master::kOK;

namespace {

// Any warning or error the instance logged, for the failure message; empty when none.
std::string warnings_of(const Instance& in) {
  std::string out;
  for (const auto& r : in.log())
    if (r.status != kOK) out += "[" + std::to_string(r.status) + " " + r.category + "] " + r.message + "\n";
  return out;
}

void restore_in_another_folder(const fs::path& fmu_file) {
  const fs::path dir = dem::testing::scratch_dir("fmi-resources-" + fmu_file.stem().string());
  std::vector<std::uint8_t> bytes;
  Outputs after;
  {  // the first process: unzipped to a, built from the bundled scenario (resources/scenario.yaml
     // loads resources/sample.h5), one step, the state serialized; then folder a is gone
    fmi_master::unzip(fmu_file, dir / "a");
    auto fmu = Fmu::open_folder(dir / "a");
    auto in = fmu->instantiate("a");
    REQUIRE(in->set_integer(vr_of(*fmu, "threads"), 1) == kOK);
    REQUIRE(in->enter_initialization(0.0, 100.0) == kOK);
    REQUIRE(in->exit_initialization() == kOK);
    REQUIRE(in->set_real(vr_of(*fmu, "T"), 722.65) == kOK);
    REQUIRE(in->do_step(0.0, 10.0) == kOK);
    void* s = nullptr;
    REQUIRE(in->get_state(&s) == kOK);
    REQUIRE(in->serialize_state(s, bytes) == kOK);
    REQUIRE(in->free_state(&s) == kOK);
    REQUIRE(in->set_real(vr_of(*fmu, "T"), 722.15) == kOK);
    REQUIRE(in->do_step(10.0, 10.0) == kOK);
    after = read_outputs(*in, 20.0);
    REQUIRE(in->terminate() == kOK);
  }
  fs::remove_all(dir / "a");
  // The second: unzipped to b; the state set right after instantiation, as fmusim does.
  fmi_master::unzip(fmu_file, dir / "b");
  auto fmu = Fmu::open_folder(dir / "b");
  auto in = fmu->instantiate("b");
  REQUIRE(in->set_integer(vr_of(*fmu, "threads"), 1) == kOK);
  void* s = nullptr;
  REQUIRE(in->deserialize_state(bytes, &s) == kOK);
  REQUIRE(in->set_state(s) == kOK);
  REQUIRE(in->free_state(&s) == kOK);
  const std::string restored = warnings_of(*in);
  INFO(restored);
  CHECK(restored.empty());  // was: "the restored state's scenario does not read here (... sample.h5 ...)"
  // It goes on as the first process did, bit for bit.
  REQUIRE(in->set_real(vr_of(*fmu, "T"), 722.15) == kOK);
  REQUIRE(in->do_step(10.0, 10.0) == kOK);
  CHECK(read_outputs(*in, 20.0) == after);
  const std::string stepped = warnings_of(*in);
  INFO(stepped);
  CHECK(stepped.empty());
  // A state taken here names this folder: serialized again and restored, still no warning.
  REQUIRE(in->get_state(&s) == kOK);
  REQUIRE(in->set_state(s) == kOK);
  REQUIRE(in->free_state(&s) == kOK);
  CHECK(warnings_of(*in).empty());
  REQUIRE(in->terminate() == kOK);
}

}  // namespace

TEST_CASE("FMI 2 state restored from another unzip folder finds its resources there, without a warning", "[fmi]") {
  restore_in_another_folder(kFmu2);
}
TEST_CASE("FMI 3 state restored from another unzip folder finds its resources there, without a warning", "[fmi]") {
  restore_in_another_folder(kFmu3);
}
