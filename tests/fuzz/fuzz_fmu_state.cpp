// Fuzz target: the FMU's fmi2DeSerializeFMUstate (fmi_wrapper/fmu/instance.cpp,
// deserialize_snapshot, and inside it the checkpoint state buffer), into an instance fresh
// from fmi2Instantiate as a master resuming in a new process does; an accepted state is set
// (fmi2SetFMUstate rebuilds the engine), every variable read, the state taken and serialized
// again. Each input goes in twice: as it is, and with its trailing checksum made right (the
// FMU's own, found at start-up from a state it serialized), so that mutations reach the
// parser behind the checksum. The inner checkpoint's checksum is left alone: the
// state_buffer target gets behind that one.
#include "fmu_harness.hpp"

#include "thermodem/checkpoints/checkpoint_fields.hpp"

#include <cstdio>
#include <cstring>
#include <vector>

namespace {

using namespace thermodem::fuzz;

// The offset basis of the FMU's state checksum: FNV-1a 64 with the standard basis, or with
// the one-digit-short basis 1469598103934665603 (whichever the FMU under test uses).
std::uint64_t state_checksum_basis() {
  static const std::uint64_t basis = [] {
    fmi2Component c = instantiate(fmu_resources_uri().c_str());
    fmi2FMUstate s = nullptr;
    size_t n = 0;
    std::vector<fmi2Byte> bytes;
    if (!c || fmi2GetFMUstate(c, &s) != fmi2OK || fmi2SerializedFMUstateSize(c, s, &n) != fmi2OK || n < 8) {
      std::fprintf(stderr, "fuzz_fmu_state: cannot serialize a state of a fresh instance\n");
      std::abort();
    }
    bytes.resize(n);
    if (fmi2SerializeFMUstate(c, s, bytes.data(), n) != fmi2OK) std::abort();
    fmi2FreeFMUstate(c, &s);
    fmi2FreeInstance(c);
    std::uint64_t stored = 0;
    std::memcpy(&stored, bytes.data() + n - 8, 8);
    for (std::uint64_t b : {dem::checkpoint_fields::kFnvOffset, std::uint64_t{1469598103934665603ull}})
      if (dem::checkpoint_fields::fnv1a(bytes.data(), n - 8, b) == stored) return b;
    std::fprintf(stderr, "fuzz_fmu_state: the FMU state's checksum is not FNV-1a 64: update the harness\n");
    std::abort();
  }();
  return basis;
}

void deserialize_and_use(const fmi2Byte* data, std::size_t size) {
  fmi2Component c = instantiate(fmu_resources_uri().c_str());
  if (!c) std::abort();
  fmi2FMUstate s = nullptr;
  if (fmi2DeSerializeFMUstate(c, data, size, &s) == fmi2OK) {
    if (fmi2SetFMUstate(c, s) == fmi2OK) read_every_variable(c);
    fmi2FMUstate again = nullptr;
    size_t n = 0;
    if (fmi2GetFMUstate(c, &again) == fmi2OK && fmi2SerializedFMUstateSize(c, again, &n) == fmi2OK) {
      std::vector<fmi2Byte> bytes(n);
      fmi2SerializeFMUstate(c, again, bytes.data(), n);
    }
    fmi2FreeFMUstate(c, &again);
    fmi2FreeFMUstate(c, &s);
  }
  fmi2FreeInstance(c);
}

}  // namespace

extern "C" int LLVMFuzzerInitialize(int*, char***) {
  state_checksum_basis();
  return 0;
}

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const auto* bytes = reinterpret_cast<const fmi2Byte*>(data);
  deserialize_and_use(bytes, size);
  if (size < 8) return 0;
  std::vector<fmi2Byte> fixed(bytes, bytes + size);
  const std::uint64_t sum = dem::checkpoint_fields::fnv1a(fixed.data(), size - 8, state_checksum_basis());
  std::memcpy(&fixed[size - 8], &sum, sizeof sum);
  if (std::memcmp(fixed.data(), data, size) != 0) deserialize_and_use(fixed.data(), size);
  return 0;
}
