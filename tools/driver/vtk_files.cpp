#include "driver/vtk_files.hpp"

#include <cstdlib>
#include <cstring>
#include <fstream>
#include <iterator>
#include <stdexcept>
#include <tuple>

namespace thermodem {
namespace {

namespace fs = std::filesystem;

std::string slurp(const fs::path& file) {
  std::ifstream in(file, std::ios::binary);
  if (!in) throw std::invalid_argument(file.string() + ": cannot be opened");
  return std::string((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
}

// The value of attribute `name` in the XML tag that starts at `tag` ("" when absent).
std::string attribute(const std::string& text, std::size_t tag, const std::string& name) {
  const std::size_t end = text.find('>', tag);
  const std::string key = " " + name + "=\"";
  const std::size_t at = text.find(key, tag);
  if (at == std::string::npos || at > end) return "";
  const std::size_t from = at + key.size(), to = text.find('"', from);
  return to == std::string::npos ? "" : text.substr(from, to - from);
}

// The DataArray tags between `open` and `close` (the first of each after `from`).
std::vector<std::size_t> arrays_in(const std::string& text, const std::string& open, const std::string& close) {
  std::vector<std::size_t> tags;
  const std::size_t a = text.find(open), b = text.find(close);
  if (a == std::string::npos || b == std::string::npos) return tags;
  for (std::size_t t = text.find("<DataArray", a); t != std::string::npos && t < b; t = text.find("<DataArray", t + 1))
    tags.push_back(t);
  return tags;
}

}  // namespace

VtuSummary read_vtu(const fs::path& file) {
  const std::string text = slurp(file);
  const std::string marker = "<AppendedData encoding=\"raw\">\n   _";
  const std::size_t data = text.find(marker);
  const std::size_t piece = text.find("<Piece ");
  if (text.find("<VTKFile type=\"UnstructuredGrid\"") == std::string::npos || piece == std::string::npos ||
      data == std::string::npos || text.find("<FieldData>") == std::string::npos)
    throw std::invalid_argument(file.string() + ": a VTK file, but not a snapshot thermodem writes (an unstructured "
                                "grid with field data and raw appended data)");
  VtuSummary s;
  s.bytes = text.size();
  s.points = std::strtoull(attribute(text, piece, "NumberOfPoints").c_str(), nullptr, 10);
  s.cells = std::strtoull(attribute(text, piece, "NumberOfCells").c_str(), nullptr, 10);
  const std::size_t base = data + marker.size();
  // Each appended array: a UInt64 byte count, then its bytes; the last one must end in the file.
  for (std::size_t t = text.find("<DataArray"); t != std::string::npos && t < data; t = text.find("<DataArray", t + 1)) {
    const std::uint64_t offset = std::strtoull(attribute(text, t, "offset").c_str(), nullptr, 10);
    std::uint64_t n = 0;
    if (base + offset + sizeof n <= text.size()) std::memcpy(&n, text.data() + base + offset, sizeof n);
    if (base + offset + sizeof n + n > text.size())
      throw std::invalid_argument(file.string() + ": a thermodem snapshot cut short (truncated: " +
                                  std::to_string(text.size()) + " bytes; its array " + attribute(text, t, "Name") +
                                  " runs past the end)");
  }
  auto field = [&](const char* name, void* out, std::size_t size) {
    const std::size_t t = text.find("Name=\"" + std::string(name) + "\" NumberOfTuples=\"1\"");
    if (t == std::string::npos) return;
    const std::uint64_t offset = std::strtoull(attribute(text, text.rfind("<DataArray", t), "offset").c_str(), nullptr, 10);
    std::memcpy(out, text.data() + base + offset + sizeof(std::uint64_t), size);
  };
  field("T_K", &s.T_K, sizeof s.T_K);
  field("iteration", &s.iteration, sizeof s.iteration);
  field("time_s", &s.time_s, sizeof s.time_s);
  field("broken_bonds_total", &s.broken_bonds, sizeof s.broken_bonds);
  for (auto [list, open, close] : {std::tuple{&s.point_arrays, "<PointData", "</PointData>"},
                                   std::tuple{&s.cell_arrays, "<CellData", "</CellData>"}})
    for (std::size_t t : arrays_in(text, open, close))
      list->push_back({attribute(text, t, "Name"), attribute(text, t, "type"),
                       std::atoi(attribute(text, t, "NumberOfComponents").c_str())});
  return s;
}

std::vector<PvdEntry> read_pvd(const fs::path& file) {
  const std::string text = slurp(file);
  const std::size_t c = text.find("<VTKFile type=\"Collection\"");
  if (c == std::string::npos || text.find("<Collection>") == std::string::npos)
    throw std::invalid_argument(file.string() + ": a VTK file, but not a collection (.pvd) thermodem writes");
  if (text.find("</VTKFile>") == std::string::npos)
    throw std::invalid_argument(file.string() + ": a VTK collection cut short (truncated: no </VTKFile>)");
  std::vector<PvdEntry> entries;
  for (std::size_t t = text.find("<DataSet "); t != std::string::npos; t = text.find("<DataSet ", t + 1))
    entries.push_back({std::strtod(attribute(text, t, "timestep").c_str(), nullptr), attribute(text, t, "file")});
  return entries;
}

}  // namespace thermodem
