#include "driver/snapshots.hpp"

#include "driver/atomic_file.hpp"
#include "driver/vtk_files.hpp"

#include "thermodem/bonds/bond_loop.hpp"

#include <cmath>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <fstream>
#include <iterator>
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

// The temperature T_K [K] a snapshot written by write_vtu() holds; NaN when the file is not one.
double snapshot_temperature(const std::filesystem::path& file) {
  try {
    return read_vtu(file).T_K;
  } catch (const std::invalid_argument&) {
    return std::numeric_limits<double>::quiet_NaN();
  }
}

void array_tag(std::ostream& o, const char* type, const char* name, int components, std::uint64_t offset) {
  o << "        <DataArray type=\"" << type << "\" Name=\"" << name << "\" NumberOfComponents=\"" << components
    << "\" format=\"appended\" offset=\"" << offset << "\"/>\n";
}

void field_tag(std::ostream& o, const char* type, const char* name, std::uint64_t offset) {
  o << "      <DataArray type=\"" << type << "\" Name=\"" << name << "\" NumberOfTuples=\"1\" format=\"appended\" offset=\""
    << offset << "\"/>\n";
}

// A collection of `entries` with the given time values, in increasing time order.
void write_pvd(const std::filesystem::path& file, const std::multimap<double, std::string>& entries) {
  std::ostringstream o;
  o.precision(17);
  o << "<?xml version=\"1.0\"?>\n<VTKFile type=\"Collection\" version=\"0.1\" byte_order=\"LittleEndian\">\n"
    << "  <Collection>\n";
  for (const auto& [time, name] : entries)
    o << "    <DataSet timestep=\"" << time << "\" group=\"\" part=\"0\" file=\"" << name << "\"/>\n";
  o << "  </Collection>\n</VTKFile>\n";
  write_file_atomically(file, o.str());
}

}  // namespace

void write_vtu(const dem::Engine& engine, const std::filesystem::path& file) {
  const dem::ElementStore& el = engine.elements();
  const dem::BondStore& b = engine.bonds();
  const std::size_t n = el.size(), nb = b.size();
  std::vector<double> points(3 * n), displacement(3 * n), velocity(3 * n);
  std::vector<std::int32_t> broken_per_element(n, 0), phase(n);
  for (std::size_t i = 0; i < n; ++i) {
    const dem::Vec3 x = el.position.get(i), v = el.velocity.get(i), u = x - el.reference_position.get(i);
    for (int c = 0; c < 3; ++c) {
      points[3 * i + c] = x[c];
      velocity[3 * i + c] = v[c];
      displacement[3 * i + c] = u[c];
    }
    phase[i] = el.phase[i];
  }
  std::vector<std::int64_t> connectivity(2 * nb), offsets(nb);
  std::vector<std::uint8_t> cell_types(nb, 3);  // VTK_LINE
  std::vector<std::uint8_t> broken(nb), type(nb);
  std::vector<double> axial(nb), break_T(nb, std::numeric_limits<double>::quiet_NaN());
  std::vector<std::int64_t> break_iteration(nb, -1);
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
  // The break record says when each broken bond broke (a bond breaks once).
  for (const dem::BreakEvent& e : engine.break_log()) {
    break_T[e.bond] = e.temperature_K;
    break_iteration[e.bond] = static_cast<std::int64_t>(e.iteration);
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
  field_tag(head, "Float64", "T_K", data.add(std::vector<double>{engine.temperature()}));
  field_tag(head, "UInt64", "iteration", data.add(std::vector<std::uint64_t>{engine.iteration()}));
  field_tag(head, "Float64", "time_s",
            data.add(std::vector<double>{static_cast<double>(engine.iteration()) * engine.time_step()}));
  field_tag(head, "UInt64", "broken_bonds_total", data.add(std::vector<std::uint64_t>{engine.broken_bonds()}));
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
  if (!engine.temperature_field().empty())  // a thermal stage's field (Engine::set_temperature_field())
    array_tag(head, "Float64", "temperature_K", 1, data.add(engine.temperature_field()));
  head << "      </PointData>\n      <CellData Scalars=\"broken\">\n";
  array_tag(head, "UInt8", "broken", 1, data.add(broken));
  array_tag(head, "UInt8", "type", 1, data.add(type));
  array_tag(head, "Float64", "axial_force_N", 1, data.add(axial));
  array_tag(head, "Float64", "break_T_K", 1, data.add(break_T));
  array_tag(head, "Int64", "break_iteration", 1, data.add(break_iteration));
  head << "      </CellData>\n      <Cells>\n";
  array_tag(head, "Int64", "connectivity", 1, data.add(connectivity));
  array_tag(head, "Int64", "offsets", 1, data.add(offsets));
  array_tag(head, "UInt8", "types", 1, data.add(cell_types));
  head << "      </Cells>\n    </Piece>\n  </UnstructuredGrid>\n  <AppendedData encoding=\"raw\">\n   _";

  AtomicFile f(file);
  f.stream() << head.str();
  f.stream().write(data.bytes().data(), static_cast<std::streamsize>(data.bytes().size()));
  f.stream() << "\n  </AppendedData>\n</VTKFile>\n";
  f.commit();
}

Snapshots::Snapshots(const std::filesystem::path& run_dir, std::size_t every)
    : dir_(run_dir / "snapshots"), every_(every) {
  if (every_ > 0) std::filesystem::create_directories(dir_);
}

void Snapshots::maybe_write(const dem::Engine& engine, bool force) {
  if (!enabled()) return;
  const std::uint64_t it = engine.iteration();
  if (it == last_) return;
  if (!(force || last_ == std::numeric_limits<std::uint64_t>::max() || it >= last_ + every_)) return;
  const std::string name = file_name(it);
  write_vtu(engine, dir_ / name);
  last_ = it;
  written_.push_back({engine.temperature(), it, name});
  write_collection();
}

void Snapshots::restore(const std::filesystem::path& from_dir, std::uint64_t iteration) {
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
    written_.push_back({snapshot_temperature(dir_ / file.filename()), it, file_name(it)});
    last_ = it;
  }
  write_collection();
}

void Snapshots::write_collection() const {
  if (!enabled()) return;
  // The legs of the temperature history: runs of snapshots along which T only falls or only
  // rises (equal temperatures continue a leg); a turning point starts the next leg too.
  std::vector<std::vector<std::size_t>> legs;
  int direction = 0;
  for (std::size_t k = 0; k < written_.size(); ++k) {
    const int d = k == 0 ? 0 : (written_[k].T_K > written_[k - 1].T_K) - (written_[k].T_K < written_[k - 1].T_K);
    if (k == 0) {
      legs.push_back({k});
    } else if (d == 0 || direction == 0 || d == direction) {
      legs.back().push_back(k);
      if (d != 0) direction = d;
    } else {
      legs.push_back({k - 1, k});
      direction = d;
    }
  }
  // By temperature, one leg per collection: ParaView needs one data set per time value, so at
  // a temperature met more than once in a leg the latest snapshot is listed (the end of a stage
  // at constant temperature).
  auto by_temperature = [&](const std::vector<std::size_t>& leg) {
    std::map<double, std::string> latest;
    for (std::size_t k : leg) latest[written_[k].T_K] = written_[k].file;
    return std::multimap<double, std::string>(latest.begin(), latest.end());
  };
  write_pvd(dir_ / "snapshots.pvd", by_temperature(legs.back()));
  if (legs.size() > 1)
    for (std::size_t n = 0; n < legs.size(); ++n)
      write_pvd(dir_ / ("snapshots_leg" + std::to_string(n + 1) + ".pvd"), by_temperature(legs[n]));
  std::multimap<double, std::string> by_iteration;
  for (const Entry& e : written_) by_iteration.emplace(static_cast<double>(e.iteration), e.file);
  write_pvd(dir_ / "snapshots_by_iteration.pvd", by_iteration);
}

}  // namespace thermodem
