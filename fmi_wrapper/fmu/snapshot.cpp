#include "fmu/snapshot.hpp"

#include "checkpoints/checkpoint_fields.hpp"

#include <cstring>
#include <stdexcept>

namespace thermodem::fmu {

const char* mode_name(Mode m) {
  switch (m) {
    case Mode::instantiated: return "Instantiated";
    case Mode::initialization: return "InitializationMode";
    case Mode::step: return "StepMode";
    case Mode::terminated: return "Terminated";
    case Mode::error: return "Error";
  }
  return "?";
}

namespace {

// ---- serialized state: a small explicit binary layout (little-endian host, x86_64) ----

constexpr char kStateMagic[16] = {'t', 'h', 'e', 'r', 'm', 'o', 'd', 'e', 'm', '-', 'f', 'm', 'u', 's', 't', '\0'};

// The checkpoints' FNV-1a (format version 1 of this state used another offset basis).
std::uint64_t fnv1a(const std::byte* p, std::size_t n) { return dem::checkpoint_fields::fnv1a(p, n); }

class Writer {
 public:
  void raw(const void* p, std::size_t n) {
    const auto* b = static_cast<const std::byte*>(p);
    out.insert(out.end(), b, b + n);
  }
  template <class T>
  void put(T v) {
    raw(&v, sizeof v);
  }
  void str(const std::string& s) {
    put<std::uint64_t>(s.size());
    raw(s.data(), s.size());
  }
  std::vector<std::byte> out;
};

class Reader {
 public:
  Reader(const std::byte* p, std::size_t n) : p_(p), n_(n) {}
  void raw(void* dst, std::size_t n) {
    if (n > n_ - at_) throw std::runtime_error("truncated FMU state (" + std::to_string(n_) + " bytes)");
    std::memcpy(dst, p_ + at_, n);
    at_ += n;
  }
  template <class T>
  T get() {
    T v;
    raw(&v, sizeof v);
    return v;
  }
  std::string str() {
    const auto n = get<std::uint64_t>();
    if (n > n_ - at_) throw std::runtime_error("truncated FMU state: a string runs past the end");
    std::string s(reinterpret_cast<const char*>(p_ + at_), n);
    at_ += n;
    return s;
  }
  const std::byte* here() const { return p_ + at_; }
  void skip(std::size_t n) {
    if (n > n_ - at_) throw std::runtime_error("truncated FMU state: the checkpoint runs past the end");
    at_ += n;
  }
  std::size_t left() const { return n_ - at_; }

 private:
  const std::byte* p_;
  std::size_t n_, at_ = 0;
};

}  // namespace

std::vector<std::byte> serialize_snapshot(const Snapshot& s) {
  Writer w;
  w.raw(kStateMagic, sizeof kStateMagic);
  w.put<std::uint32_t>(kStateFormatVersion);
  w.put<std::uint8_t>(static_cast<std::uint8_t>(s.mode));
  const Parameters& p = s.parameters;
  w.str(p.scenario);
  w.str(dem::boundary_name(p.stepper.boundary));
  w.put<std::int32_t>(p.seed);
  w.put<double>(p.stepper.max_dT_per_iteration_K);
  w.put<std::uint8_t>(static_cast<std::uint8_t>(p.stepper.relaxation));
  w.put<double>(p.stepper.relax_sigma_tolerance_Pa);
  w.put<double>(p.stepper.relax_eps_tolerance);
  // an int32, as the FMU's Integer parameter is (set_integer keeps it in range)
  w.put<std::int32_t>(static_cast<std::int32_t>(p.stepper.relax_max_iterations));
  w.put<std::int32_t>(p.threads);
  w.put<double>(s.inputs.T_K);
  for (double e : s.inputs.eps) w.put<double>(e);
  w.put<double>(s.start_time_s);
  w.put<std::uint8_t>(s.stop_defined ? 1 : 0);
  w.put<double>(s.stop_time_s);
  w.put<std::uint8_t>(s.checkpoint ? 1 : 0);
  if (s.checkpoint) {
    const std::vector<std::byte> c = dem::serialize_checkpoint(*s.checkpoint);
    w.put<std::uint64_t>(c.size());
    w.raw(c.data(), c.size());
  }
  w.put<std::uint64_t>(fnv1a(w.out.data(), w.out.size()));
  return std::move(w.out);
}

Snapshot deserialize_snapshot(const std::byte* data, std::size_t size) {
  if (!data) throw std::runtime_error("no bytes (null pointer)");
  if (size < sizeof kStateMagic + 4 + 8 || std::memcmp(data, kStateMagic, sizeof kStateMagic) != 0)
    throw std::runtime_error("not a thermodem FMU state (" + std::to_string(size) + " bytes, no 'thermodem-fmust' tag)");
  std::uint64_t stored;
  std::memcpy(&stored, data + size - 8, 8);
  Reader r(data, size - 8);
  char magic[sizeof kStateMagic];
  r.raw(magic, sizeof magic);
  const auto version = r.get<std::uint32_t>();
  if (version != kStateFormatVersion)
    throw std::runtime_error("FMU state format version " + std::to_string(version) + ", this FMU reads version " +
                             std::to_string(kStateFormatVersion));
  if (fnv1a(data, size - 8) != stored) throw std::runtime_error("damaged FMU state: checksum mismatch");
  Snapshot s;
  const auto mode = r.get<std::uint8_t>();
  if (mode > static_cast<std::uint8_t>(Mode::terminated))
    throw std::runtime_error("FMU state with an invalid lifecycle state " + std::to_string(mode));
  s.mode = static_cast<Mode>(mode);
  Parameters& p = s.parameters;
  p.scenario = r.str();
  const std::string boundary = r.str();
  if (!dem::boundary_from_name(boundary, p.stepper.boundary))
    throw std::runtime_error("FMU state with an invalid boundary '" + boundary + "' (expected " +
                             dem::boundary_choices() + ")");
  p.seed = r.get<std::int32_t>();
  p.stepper.max_dT_per_iteration_K = r.get<double>();
  const auto relaxation = r.get<std::uint8_t>();
  if (relaxation >= dem::kRelaxationCount)
    throw std::runtime_error("FMU state with an invalid relaxation mode " + std::to_string(relaxation));
  p.stepper.relaxation = static_cast<dem::Relaxation>(relaxation);
  p.stepper.relax_sigma_tolerance_Pa = r.get<double>();
  p.stepper.relax_eps_tolerance = r.get<double>();
  const auto relax_max = r.get<std::int32_t>();
  if (relax_max < 0) throw std::runtime_error("FMU state with relax_max_iterations " + std::to_string(relax_max));
  p.stepper.relax_max_iterations = static_cast<std::uint64_t>(relax_max);
  p.threads = r.get<std::int32_t>();
  s.inputs.T_K = r.get<double>();
  for (double& e : s.inputs.eps) e = r.get<double>();
  s.start_time_s = r.get<double>();
  s.stop_defined = r.get<std::uint8_t>() != 0;
  s.stop_time_s = r.get<double>();
  if (r.get<std::uint8_t>()) {
    const auto n = r.get<std::uint64_t>();
    const std::byte* c = r.here();
    r.skip(n);
    try {
      s.checkpoint = dem::deserialize_checkpoint(c, n);
    } catch (const dem::CheckpointError& e) {
      throw std::runtime_error(std::string("FMU state: ") + e.what());
    }
  }
  if (r.left() != 0) throw std::runtime_error("FMU state: " + std::to_string(r.left()) + " unexpected trailing bytes");
  if ((s.mode == Mode::step || s.mode == Mode::terminated) && !s.checkpoint)
    throw std::runtime_error("FMU state in " + std::string(mode_name(s.mode)) + " without a sample");
  return s;
}

}  // namespace thermodem::fmu
