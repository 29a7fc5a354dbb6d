#include "fmu/snapshot.hpp"

#include "thermodem/checkpoints/checkpoint_fields.hpp"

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

// The two directions of the layout: the writer appends, the reader takes and checks. Each has
// the same members, so that one visit_fields() describes the layout for both.
class Writer {
 public:
  static constexpr bool reading = false;
  void raw(const void* p, std::size_t n) {
    const auto* b = static_cast<const std::byte*>(p);
    out.insert(out.end(), b, b + n);
  }
  template <class T>
  void put(T v) {
    raw(&v, sizeof v);
  }
  // A fixed-size value, as its bytes.
  template <class T>
  void value(const T& v) {
    put(v);
  }
  // A string: its length (uint64), then its bytes.
  void text(const std::string& s) {
    put<std::uint64_t>(s.size());
    raw(s.data(), s.size());
  }
  // An enumeration as one byte (a value below `count`).
  template <class E>
  void byte_enum(const E& e, unsigned /*count*/, const char* /*what*/) {
    put<std::uint8_t>(static_cast<std::uint8_t>(e));
  }
  // An enumeration as its name.
  template <class E>
  void named(const E& e, const char* (*name)(E), bool (*/*from_name*/)(const std::string&, E&),
             std::string (*/*choices*/)(), const char* /*what*/) {
    text(name(e));
  }
  // A count held as uint64, stored as an int32 (the FMU's Integer parameter; set_integer keeps it
  // in range).
  void count32(const std::uint64_t& n, const char* /*what*/) { put<std::int32_t>(static_cast<std::int32_t>(n)); }
  void flag(const bool& b) { put<std::uint8_t>(b ? 1 : 0); }
  std::vector<std::byte> out;
};

class Reader {
 public:
  static constexpr bool reading = true;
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
  template <class T>
  void value(T& v) {
    v = get<T>();
  }
  void text(std::string& s) {
    const auto n = get<std::uint64_t>();
    if (n > n_ - at_) throw std::runtime_error("truncated FMU state: a string runs past the end");
    s.assign(reinterpret_cast<const char*>(p_ + at_), n);
    at_ += n;
  }
  template <class E>
  void byte_enum(E& e, unsigned count, const char* what) {
    const auto x = get<std::uint8_t>();
    if (x >= count) throw std::runtime_error("FMU state with an invalid " + std::string(what) + " " + std::to_string(x));
    e = static_cast<E>(x);
  }
  template <class E>
  void named(E& e, const char* (*/*name*/)(E), bool (*from_name)(const std::string&, E&), std::string (*choices)(),
             const char* what) {
    std::string s;
    text(s);
    if (!from_name(s, e))
      throw std::runtime_error("FMU state with an invalid " + std::string(what) + " '" + s + "' (expected " + choices() +
                               ")");
  }
  void count32(std::uint64_t& n, const char* what) {
    const auto x = get<std::int32_t>();
    if (x < 0) throw std::runtime_error("FMU state with " + std::string(what) + " " + std::to_string(x));
    n = static_cast<std::uint64_t>(x);
  }
  void flag(bool& b) { b = get<std::uint8_t>() != 0; }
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

// The snapshot's own fields (everything but the checkpoint), in the state's order, once for the
// writer and the reader. A state holds a lifecycle state below Error (no state is taken there).
template <class V, class S>
void visit_fields(V& v, S& s) {
  v.byte_enum(s.mode, static_cast<unsigned>(Mode::terminated) + 1, "lifecycle state");
  auto& p = s.parameters;
  v.text(p.scenario);
  v.named(p.stepper.boundary, dem::boundary_name, dem::boundary_from_name, dem::boundary_choices, "boundary");
  v.value(p.seed);
  v.value(p.stepper.max_dT_per_iteration_K);
  v.byte_enum(p.stepper.relaxation, dem::kRelaxationCount, "relaxation mode");
  v.value(p.stepper.relax_sigma_tolerance_Pa);
  v.value(p.stepper.relax_eps_tolerance);
  v.count32(p.stepper.relax_max_iterations, "relax_max_iterations");
  v.value(p.threads);
  v.value(s.inputs.T_K);
  for (auto& e : s.inputs.eps) v.value(e);
  v.value(s.inputs.T_inf_K);
  v.value(s.inputs.h_W_per_m2_K);
  for (auto& x : s.inputs.faces.T_inf_K) v.value(x);
  for (auto& x : s.inputs.faces.h_W_per_m2_K) v.value(x);
  v.value(s.start_time_s);
  v.flag(s.stop_defined);
  v.value(s.stop_time_s);
}

}  // namespace

std::vector<std::byte> serialize_snapshot(const Snapshot& s) {
  Writer w;
  w.raw(kStateMagic, sizeof kStateMagic);
  w.put<std::uint32_t>(kStateFormatVersion);
  visit_fields(w, s);
  w.put<std::uint8_t>(s.checkpoint ? 1 : 0);
  if (s.checkpoint) {
    const std::vector<std::byte> c = dem::serialize_checkpoint(*s.checkpoint);
    w.put<std::uint64_t>(c.size());
    w.raw(c.data(), c.size());
  }
  w.put<std::uint64_t>(fnv1a(w.out.data(), w.out.size()));
  return std::move(w.out);
}

bool has_fmu_state_tag(const std::byte* data, std::size_t size) {
  static_assert(sizeof kStateMagic == kFmuStateTagSize);
  return data && size >= sizeof kStateMagic && std::memcmp(data, kStateMagic, sizeof kStateMagic) == 0;
}

Snapshot deserialize_snapshot(const std::byte* data, std::size_t size) {
  if (!data) throw std::runtime_error("no bytes (null pointer)");
  if (!has_fmu_state_tag(data, size))
    throw std::runtime_error("not a thermodem FMU state (" + std::to_string(size) + " bytes, no 'thermodem-fmust' tag)");
  if (size < sizeof kStateMagic + 4 + 8)
    throw std::runtime_error("truncated FMU state (" + std::to_string(size) + " bytes: its tag, then nothing)");
  std::uint64_t stored;
  std::memcpy(&stored, data + size - 8, 8);
  Reader r(data, size - 8);
  char magic[sizeof kStateMagic];
  r.raw(magic, sizeof magic);
  const auto version = r.get<std::uint32_t>();
  if (version != kStateFormatVersion)
    throw std::runtime_error("FMU state format version " + std::to_string(version) + ", this FMU reads version " +
                             std::to_string(kStateFormatVersion));
  if (fnv1a(data, size - 8) != stored) {
    // Cut short (a file copied in part) or other bytes: a walk of the layout over the whole
    // size runs past the end only for the first (or a damaged length).
    bool past_end = false;
    try {
      Reader whole(data, size);
      Snapshot probe;
      whole.skip(sizeof kStateMagic + 4);
      visit_fields(whole, probe);
      if (whole.get<std::uint8_t>()) whole.skip(whole.get<std::uint64_t>());
      whole.skip(8);
    } catch (const std::runtime_error& e) {
      past_end = std::string(e.what()).find("truncated") != std::string::npos;
    }
    throw std::runtime_error(past_end ? "truncated FMU state (" + std::to_string(size) +
                                            " bytes; its fields or checkpoint run past the end): checksum mismatch"
                                      : std::string("damaged FMU state: checksum mismatch"));
  }
  Snapshot s;
  visit_fields(r, s);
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
