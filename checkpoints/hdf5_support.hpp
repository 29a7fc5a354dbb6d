// HDF5 C API helpers shared by the sample file and checkpoint writers and readers: owned
// identifiers, quiet error handling, the file and memory types of the stored numbers, scalar
// attributes. Include only from .cpp files of dem_checkpoints (hdf5 is a private dependency).
#pragma once

#include "thermodem/checkpoints/hdf5_lock.hpp"

#include <hdf5.h>

#include <cstddef>
#include <cstdint>
#include <cstring>
#include <mutex>
#include <string>
#include <vector>

namespace dem::hdf5 {

inline constexpr const char* kCheckpointFormat = "thermodem-checkpoint";

// Owns an HDF5 identifier and closes it with the matching H5?close.
class Hid {
 public:
  using Closer = herr_t (*)(hid_t);
  Hid() = default;
  Hid(hid_t id, Closer closer) : id_(id), closer_(closer) {}
  Hid(const Hid&) = delete;
  Hid& operator=(const Hid&) = delete;
  Hid(Hid&& o) noexcept : id_(o.id_), closer_(o.closer_) { o.id_ = -1; }
  Hid& operator=(Hid&& o) noexcept {
    if (this != &o) {
      close();
      id_ = o.id_;
      closer_ = o.closer_;
      o.id_ = -1;
    }
    return *this;
  }
  ~Hid() { close(); }
  hid_t get() const { return id_; }
  bool valid() const { return id_ >= 0; }
  herr_t close() {
    herr_t r = 0;
    if (id_ >= 0) r = closer_(id_);
    id_ = -1;
    return r;
  }

 private:
  hid_t id_ = -1;
  Closer closer_ = nullptr;
};

// The scope of one use of HDF5 (every entry point of this library opens one before its first
// HDF5 identifier): holds the library's lock (hdf5_lock.hpp) and silences HDF5's automatic
// error printing for its lifetime (errors are reported by us).
class Hdf5Use {
 public:
  Hdf5Use() : lock_(hdf5_library_mutex()) {
    // No shutdown of the library at exit: after a write that failed part-way (a full disk)
    // HDF5 1.10 keeps that file half-closed, and its exit handler crashes on it (SIGSEGV in
    // H5F__close_cb, found by tests/faults). Every file is closed by its writer or reader; the
    // process's memory goes back at exit anyway. Effective only before HDF5's first call (a
    // host process that used HDF5 before loading the FMU keeps its own choice).
    static const bool no_atexit = H5dont_atexit() >= 0;
    (void)no_atexit;
    if (H5Eget_auto2(H5E_DEFAULT, &func_, &data_) < 0) {
      func_ = nullptr;
      data_ = nullptr;
    }
    H5Eset_auto2(H5E_DEFAULT, nullptr, nullptr);
  }
  ~Hdf5Use() { H5Eset_auto2(H5E_DEFAULT, func_, data_); }
  Hdf5Use(const Hdf5Use&) = delete;
  Hdf5Use& operator=(const Hdf5Use&) = delete;

 private:
  std::lock_guard<std::recursive_mutex> lock_;
  H5E_auto2_t func_ = nullptr;
  void* data_ = nullptr;
};

// The innermost message on HDF5's error stack (e.g. "truncated file: eof = ..."), then clears it.
inline std::string hdf5_reason() {
  std::string out;
  H5Ewalk2(
      H5E_DEFAULT, H5E_WALK_UPWARD,
      [](unsigned n, const H5E_error2_t* e, void* data) -> herr_t {
        if (n == 0 && e && e->desc) *static_cast<std::string*>(data) = e->desc;
        return 0;
      },
      &out);
  H5Eclear2(H5E_DEFAULT);
  return out.empty() ? std::string() : " (HDF5: " + out + ")";
}

// File (little-endian) and memory types of a column element.
template <class T> struct H5Type;
template <> struct H5Type<double> {
  static hid_t file() { return H5T_IEEE_F64LE; }
  static hid_t mem() { return H5T_NATIVE_DOUBLE; }
  static constexpr const char* name = "float64";
};
template <> struct H5Type<std::uint8_t> {
  static hid_t file() { return H5T_STD_U8LE; }
  static hid_t mem() { return H5T_NATIVE_UINT8; }
  static constexpr const char* name = "uint8";
};
template <> struct H5Type<std::int32_t> {
  static hid_t file() { return H5T_STD_I32LE; }
  static hid_t mem() { return H5T_NATIVE_INT32; }
  static constexpr const char* name = "int32";
};
template <> struct H5Type<std::uint32_t> {
  static hid_t file() { return H5T_STD_U32LE; }
  static hid_t mem() { return H5T_NATIVE_UINT32; }
  static constexpr const char* name = "uint32";
};
template <> struct H5Type<std::uint64_t> {
  static hid_t file() { return H5T_STD_U64LE; }
  static hid_t mem() { return H5T_NATIVE_UINT64; }
  static constexpr const char* name = "uint64";
};

// Checksums are of the little-endian representation, which is the memory one here.
static_assert(__BYTE_ORDER__ == __ORDER_LITTLE_ENDIAN__, "checkpoint checksums assume a little-endian host");

// A fixed-length, null-terminated UTF-8 string type of `width` bytes.
inline Hid string_type(std::size_t width) {
  Hid t(H5Tcopy(H5T_C_S1), H5Tclose);
  if (!t.valid() || H5Tset_size(t.get(), width) < 0 || H5Tset_strpad(t.get(), H5T_STR_NULLTERM) < 0 ||
      H5Tset_cset(t.get(), H5T_CSET_UTF8) < 0)
    return Hid();
  return t;
}

// --- scalar attributes ----------------------------------------------------------------------
// These report through the caller `r`, which adds its file name and context to the message:
// `r.check(ok, what)` throws unless `ok`, naming the step `what` that failed; `r.bad(what)`
// throws. `p` is the attribute's path as shown in messages.

// Writes the attribute `name` of `loc`: one value of `mem_type` at `value`, stored as `file_type`.
template <class Reporter>
void write_scalar_attribute(const Reporter& r, hid_t loc, const std::string& p, const char* name,
                            hid_t file_type, hid_t mem_type, const void* value) {
  Hid space(H5Screate(H5S_SCALAR), H5Sclose);
  r.check(space.valid(), "dataspace for " + p);
  Hid attr(H5Acreate2(loc, name, file_type, space.get(), H5P_DEFAULT, H5P_DEFAULT), H5Aclose);
  r.check(attr.valid(), "creating attribute " + p);
  r.check(H5Awrite(attr.get(), mem_type, value) >= 0, "writing attribute " + p);
}

// Writes `value` as a fixed-length string attribute just wide enough for it and its terminator
// (string_type); a reader sees it end at its first NUL.
template <class Reporter>
void write_string_attribute(const Reporter& r, hid_t loc, const std::string& p, const char* name,
                            const std::string& value) {
  const Hid type = string_type(value.size() + 1);
  r.check(type.valid(), "string type for " + p);
  write_scalar_attribute(r, loc, p, name, type.get(), type.get(), value.c_str());
}

// The dataspace an attribute's one value must have.
enum class OneValue {
  scalar,     // a scalar dataspace ("... must be a scalar")
  any_shape,  // any dataspace of one element ("... must hold a single value")
};

// Opens the attribute `name` of `loc`, which must exist, be of class `cls` (H5T_STRING or
// H5T_INTEGER) and hold one value as `one` says.
template <class Reporter>
Hid open_attribute(const Reporter& r, hid_t loc, const std::string& p, const char* name, H5T_class_t cls,
                   OneValue one) {
  const htri_t has = H5Aexists(loc, name);
  if (has < 0) r.bad("cannot look up attribute " + p);
  if (has == 0) r.bad("missing attribute " + p + " (incomplete file?)");
  Hid attr(H5Aopen(loc, name, H5P_DEFAULT), H5Aclose);
  if (!attr.valid()) r.bad("cannot open attribute " + p);
  Hid type(H5Aget_type(attr.get()), H5Tclose);
  Hid space(H5Aget_space(attr.get()), H5Sclose);
  if (!type.valid() || !space.valid()) r.bad("cannot inspect attribute " + p);
  if (H5Tget_class(type.get()) != cls)
    r.bad("attribute " + p + " has the wrong type (expected " + (cls == H5T_STRING ? "a string" : "an integer") +
          ")");
  if (one == OneValue::scalar && H5Sget_simple_extent_type(space.get()) != H5S_SCALAR)
    r.bad("attribute " + p + " must be a scalar");
  if (one == OneValue::any_shape && H5Sget_simple_extent_npoints(space.get()) != 1)
    r.bad("attribute " + p + " must hold a single value");
  return attr;
}

// The text of the string attribute `name` of `loc` (see open_attribute), of fixed or variable
// length; a fixed-length one ends at its first NUL.
template <class Reporter>
std::string read_string_attribute(const Reporter& r, hid_t loc, const std::string& p, const char* name,
                                  OneValue one) {
  const Hid attr = open_attribute(r, loc, p, name, H5T_STRING, one);
  Hid type(H5Aget_type(attr.get()), H5Tclose);
  if (!type.valid()) r.bad("cannot inspect attribute " + p);
  const htri_t variable = H5Tis_variable_str(type.get());
  if (variable < 0) r.bad("cannot inspect attribute " + p);
  if (variable > 0) {
    char* text = nullptr;
    if (H5Aread(attr.get(), type.get(), &text) < 0) r.bad("cannot read attribute " + p);
    std::string out = text ? text : "";
    H5free_memory(text);
    return out;
  }
  const std::size_t size = H5Tget_size(type.get());
  if (size == 0) r.bad("cannot inspect attribute " + p);
  std::vector<char> buf(size + 1, '\0');
  if (H5Aread(attr.get(), type.get(), buf.data()) < 0) r.bad("cannot read attribute " + p);
  return std::string(buf.data(), strnlen(buf.data(), size));
}

}  // namespace dem::hdf5
