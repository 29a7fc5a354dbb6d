#include "cli/snapshots.hpp"

#include "cli/atomic_file.hpp"

#include "bonds/bond_loop.hpp"

#include <cstdint>
#include <cstdio>
#include <limits>
#include <map>
#include <sstream>

namespace thermodem {

namespace {

// Raw appended data: each array is a UInt64 byte count followed by its bytes.
class Appended {
 public:
  template <class T>
  std::uint64_t add(const std::vector<T>& v) {
    const std::uint64_t offset = bytes_.size();
    const std::uint64_t n = v.size() * sizeof(T);
    const auto* p = reinterpret_cast<const char*>(&n);
    bytes_.insert(bytes_.end(), p, p + sizeof n);
    const auto* d = reinterpret_cast<const char*>(v.data());
    bytes_.insert(bytes_.end(), d, d + n);
    return offset;
  }
  const std::vector<char>& bytes() const { return bytes_; }

 private:
  std::vector<char> bytes_;
};

std::string file_name(std::uint64_t iteration) {
  char name[64];
  std::snprintf(name, sizeof name, "snapshot_%012llu.vtu", static_cast<unsigned long long>(iteration));
  return name;
}

void array_tag(std::ostream& o, const char* type, const char* name, int components, std::uint64_t offset) {
  o << "        <DataArray type=\"" << type << "\" Name=\"" << name << "\" NumberOfComponents=\"" << components
    << "\" format=\"appended\" offset=\"" << offset << "\"/>\n";
}

}  // namespace

Snapshots::Snapshots(const std::filesystem::path& run_dir, std::size_t every)
    : dir_(run_dir / "snapshots"), pvd_(run_dir / "snapshots.pvd"), every_(every) {
  if (every_ > 0) std::filesystem::create_directories(dir_);
}

void Snapshots::maybe_write(const dem::Engine& engine, bool force) {
  if (!enabled()) return;
  const std::uint64_t it = engine.iteration();
  if (it == last_) return;
  if (force || last_ == std::numeric_limits<std::uint64_t>::max() || it >= last_ + every_) write(engine);
}

void Snapshots::write(const dem::Engine& engine) {
  const dem::ElementStore& el = engine.elements();
  const dem::BondStore& b = engine.bonds();
  const std::size_t n = el.size(), nb = b.size();
  std::vector<double> points(3 * n), displacement(3 * n), velocity(3 * n);
  std::vector<std::int32_t> broken_per_element(n, 0), phase(n);
  for (std::size_t i = 0; i < n; ++i) {
    const dem::Vec3 x = el.position.get(i), v = el.velocity.get(i);
    for (int c = 0; c < 3; ++c) {
      points[3 * i + c] = x[c];
      velocity[3 * i + c] = v[c];
    }
    displacement[3 * i] = x.x() - el.reference_position.x[i];  // since bonding
    displacement[3 * i + 1] = x.y() - el.reference_position.y[i];
    displacement[3 * i + 2] = x.z() - el.reference_position.z[i];
    phase[i] = el.phase[i];
  }
  std::vector<std::int64_t> connectivity(2 * nb), offsets(nb);
  std::vector<std::uint8_t> cell_types(nb, 3);  // VTK_LINE
  std::vector<std::uint8_t> broken(nb), type(nb);
  std::vector<double> axial(nb);
  for (std::size_t k = 0; k < nb; ++k) {
    connectivity[2 * k] = b.i[k];
    connectivity[2 * k + 1] = b.j[k];
    offsets[k] = static_cast<std::int64_t>(2 * (k + 1));
    broken[k] = b.broken[k];
    type[k] = b.type[k];
    if (b.broken[k]) {
      ++broken_per_element[b.i[k]];
      ++broken_per_element[b.j[k]];
    }
  }
  // The force on j along i -> j: positive when the bond pulls j back (tension). Bond forces are
  // not stored; each is evaluated again, with the bits of the last force evaluation.
  const double dT = engine.evaluated_temperature_offset();
  const auto bonds = static_cast<std::ptrdiff_t>(nb);
#pragma omp parallel for schedule(static) num_threads(engine.threads())
  for (std::ptrdiff_t k = 0; k < bonds; ++k) {
    const dem::Vec3 d = el.position.get(b.j[k]) - el.position.get(b.i[k]);
    axial[k] = -dem::bond_result(el, b, static_cast<std::size_t>(k), dT).force_j.dot(d) / d.norm();
  }

  Appended data;
  std::ostringstream head;
  head << "<?xml version=\"1.0\"?>\n"
       << "<VTKFile type=\"UnstructuredGrid\" version=\"1.0\" byte_order=\"LittleEndian\" header_type=\"UInt64\">\n"
       << "  <UnstructuredGrid>\n"
       << "    <FieldData>\n";
  const std::vector<double> time{static_cast<double>(engine.iteration()) * engine.time_step()};
  const std::vector<double> temperature{engine.temperature()};
  head << "      <DataArray type=\"Float64\" Name=\"time_s\" NumberOfTuples=\"1\" format=\"appended\" offset=\""
       << data.add(time) << "\"/>\n";
  head << "      <DataArray type=\"Float64\" Name=\"T_K\" NumberOfTuples=\"1\" format=\"appended\" offset=\""
       << data.add(temperature) << "\"/>\n";
  head << "    </FieldData>\n"
       << "    <Piece NumberOfPoints=\"" << n << "\" NumberOfCells=\"" << nb << "\">\n"
       << "      <Points>\n";
  array_tag(head, "Float64", "position_m", 3, data.add(points));
  head << "      </Points>\n      <PointData Scalars=\"radius\">\n";
  array_tag(head, "Float64", "radius", 1, data.add(el.radius));
  array_tag(head, "Int32", "phase", 1, data.add(phase));
  array_tag(head, "Float64", "displacement_m", 3, data.add(displacement));
  array_tag(head, "Float64", "velocity_m_per_s", 3, data.add(velocity));
  array_tag(head, "Int32", "broken_bonds", 1, data.add(broken_per_element));
  head << "      </PointData>\n      <CellData Scalars=\"broken\">\n";
  array_tag(head, "UInt8", "broken", 1, data.add(broken));
  array_tag(head, "UInt8", "type", 1, data.add(type));
  array_tag(head, "Float64", "axial_force_N", 1, data.add(axial));
  head << "      </CellData>\n      <Cells>\n";
  array_tag(head, "Int64", "connectivity", 1, data.add(connectivity));
  array_tag(head, "Int64", "offsets", 1, data.add(offsets));
  array_tag(head, "UInt8", "types", 1, data.add(cell_types));
  head << "      </Cells>\n    </Piece>\n  </UnstructuredGrid>\n  <AppendedData encoding=\"raw\">\n   _";

  const std::string name = file_name(engine.iteration());
  AtomicFile f(dir_ / name);
  f.stream() << head.str();
  f.stream().write(data.bytes().data(), static_cast<std::streamsize>(data.bytes().size()));
  f.stream() << "\n  </AppendedData>\n</VTKFile>\n";
  f.commit();
  last_ = engine.iteration();
  written_.push_back({time.front(), std::string("snapshots/") + name});
  write_collection();
}

void Snapshots::restore(const std::filesystem::path& from_dir, std::uint64_t iteration, double dt_s) {
  if (!enabled()) return;
  namespace fs = std::filesystem;
  std::error_code ec;
  const fs::path from = from_dir / "snapshots";
  const bool here = fs::equivalent(from, dir_, ec);
  std::map<std::uint64_t, fs::path> found;  // by iteration
  for (const auto& e : fs::directory_iterator(from, ec)) {
    const std::string n = e.path().filename().string();
    if (n.size() != 25 || n.rfind("snapshot_", 0) != 0 || e.path().extension() != ".vtu") continue;
    const std::string digits = n.substr(9, 12);
    if (digits.find_first_not_of("0123456789") != std::string::npos) continue;
    found[std::stoull(digits)] = e.path();
  }
  written_.clear();
  last_ = std::numeric_limits<std::uint64_t>::max();
  for (const auto& [it, file] : found) {
    if (it > iteration) {  // written after the checkpoint
      if (here) fs::remove(file, ec);
      continue;
    }
    if (!here) {
      const fs::path to = dir_ / file.filename();
      fs::remove(to, ec);
      fs::create_hard_link(file, to, ec);
      if (ec) fs::copy_file(file, to, fs::copy_options::overwrite_existing);
    }
    written_.push_back({static_cast<double>(it) * dt_s, "snapshots/" + file_name(it)});
    last_ = it;
  }
  write_collection();
}

void Snapshots::write_collection() const {
  if (!enabled()) return;
  std::ostringstream o;
  o.precision(17);
  o << "<?xml version=\"1.0\"?>\n<VTKFile type=\"Collection\" version=\"0.1\" byte_order=\"LittleEndian\">\n"
    << "  <Collection>\n";
  for (const Entry& e : written_)
    o << "    <DataSet timestep=\"" << e.time_s << "\" group=\"\" part=\"0\" file=\"" << e.file << "\"/>\n";
  o << "  </Collection>\n</VTKFile>\n";
  write_file_atomically(pvd_, o.str());
}

}  // namespace thermodem
