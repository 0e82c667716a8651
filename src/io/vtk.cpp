#include "io/vtk.hpp"

#include <fmt/format.h>

#include <cstdint>
#include <cstring>
#include <fstream>
#include <stdexcept>

namespace granula {

std::string base64(const void* data, std::size_t bytes) {
    static const char* t = "ABCDEFGHIJKLMNOPQRSTUVWXYZabcdefghijklmnopqrstuvwxyz0123456789+/";
    const auto* p = static_cast<const unsigned char*>(data);
    std::string out;
    out.reserve((bytes + 2) / 3 * 4);
    std::size_t i = 0;
    for (; i + 2 < bytes; i += 3) {
        const std::uint32_t v = p[i] << 16 | p[i + 1] << 8 | p[i + 2];
        out += t[v >> 18], out += t[(v >> 12) & 63], out += t[(v >> 6) & 63], out += t[v & 63];
    }
    if (i < bytes) {
        std::uint32_t v = p[i] << 16;
        if (i + 1 < bytes) v |= p[i + 1] << 8;
        out += t[v >> 18], out += t[(v >> 12) & 63];
        out += i + 1 < bytes ? t[(v >> 6) & 63] : '=';
        out += '=';
    }
    return out;
}

// Binary inline data: a UInt64 byte count header, then the payload, base64-encoded together.
static std::string encode(const void* data, std::size_t bytes) {
    std::vector<unsigned char> buf(sizeof(std::uint64_t) + bytes);
    const std::uint64_t n = bytes;
    std::memcpy(buf.data(), &n, sizeof n);
    if (bytes) std::memcpy(buf.data() + sizeof n, data, bytes);
    return base64(buf.data(), buf.size());
}

static void dataArray(std::ofstream& o, const std::string& name, int components, const double* v,
                      std::size_t count) {
    o << fmt::format("<DataArray type=\"Float64\" Name=\"{}\" NumberOfComponents=\"{}\" "
                     "format=\"binary\">\n",
                     name, components)
      << encode(v, count * components * sizeof(double)) << "\n</DataArray>\n";
}

static std::ofstream openOrThrow(const std::filesystem::path& file) {
    std::ofstream o(file);
    if (!o) throw std::runtime_error("cannot write " + file.string());
    return o;
}

void writeParticlesVtu(const std::filesystem::path& file, const std::vector<Vec3>& points,
                       const PointData& data) {
    auto o = openOrThrow(file);
    const std::size_t n = points.size();
    o << "<?xml version=\"1.0\"?>\n<VTKFile type=\"UnstructuredGrid\" version=\"1.0\" "
         "byte_order=\"LittleEndian\" header_type=\"UInt64\">\n<UnstructuredGrid>\n"
      << fmt::format("<Piece NumberOfPoints=\"{}\" NumberOfCells=\"{}\">\n", n, n);
    o << "<PointData>\n";
    for (const auto& [name, v] : data.scalars) dataArray(o, name, 1, v->data(), n);
    for (const auto& [name, v] : data.vectors) dataArray(o, name, 3, &(*v)[0].x, n);
    o << "</PointData>\n<Points>\n";
    dataArray(o, "Points", 3, n ? &points[0].x : nullptr, n);
    o << "</Points>\n<Cells>\n";
    // One vertex cell per particle, so ParaView's glyph and threshold filters see cells too.
    std::vector<std::int64_t> conn(n), offs(n);
    std::vector<std::uint8_t> types(n, 1);
    for (std::size_t i = 0; i < n; ++i) conn[i] = std::int64_t(i), offs[i] = std::int64_t(i + 1);
    o << "<DataArray type=\"Int64\" Name=\"connectivity\" format=\"binary\">\n"
      << encode(conn.data(), n * 8) << "\n</DataArray>\n"
      << "<DataArray type=\"Int64\" Name=\"offsets\" format=\"binary\">\n"
      << encode(offs.data(), n * 8) << "\n</DataArray>\n"
      << "<DataArray type=\"UInt8\" Name=\"types\" format=\"binary\">\n"
      << encode(types.data(), n) << "\n</DataArray>\n";
    o << "</Cells>\n</Piece>\n</UnstructuredGrid>\n</VTKFile>\n";
}

void writeGridVti(const std::filesystem::path& file, const Grid& g, const CellData& data) {
    auto o = openOrThrow(file);
    o << "<?xml version=\"1.0\"?>\n<VTKFile type=\"ImageData\" version=\"1.0\" "
         "byte_order=\"LittleEndian\" header_type=\"UInt64\">\n"
      << fmt::format("<ImageData WholeExtent=\"0 {} 0 {} 0 {}\" Origin=\"{:.12g} {:.12g} {:.12g}\" "
                     "Spacing=\"{:.12g} {:.12g} {:.12g}\">\n",
                     g.nx, g.ny, g.nz, g.origin.x, g.origin.y, g.origin.z, g.dx, g.dx, g.dx)
      << fmt::format("<Piece Extent=\"0 {} 0 {} 0 {}\">\n<CellData>\n", g.nx, g.ny, g.nz);
    for (const auto& [name, v] : data.scalars) dataArray(o, name, 1, v->data(), g.cells());
    for (const auto& [name, v] : data.vectors) dataArray(o, name, 3, &(*v)[0].x, g.cells());
    o << "</CellData>\n</Piece>\n</ImageData>\n</VTKFile>\n";
}

std::vector<std::pair<double, std::string>> readPvdEntries(const std::filesystem::path& file) {
    std::vector<std::pair<double, std::string>> entries;
    std::ifstream in(file);
    std::string line;
    while (std::getline(in, line)) {
        const auto t = line.find("timestep=\""), f = line.find("file=\"");
        if (t == std::string::npos || f == std::string::npos) continue;
        entries.emplace_back(std::stod(line.substr(t + 10)),
                             line.substr(f + 6, line.find('"', f + 6) - f - 6));
    }
    return entries;
}

std::size_t PvdSeries::resume(double time) {
    entries_.clear();
    for (const auto& [ts, name] : readPvdEntries(file_))
        if (ts <= time * (1 + 1e-8)) entries_.emplace_back(ts, name); // written to 9 digits
    return entries_.size();
}

void PvdSeries::add(double time, const std::string& relativeFile) {
    entries_.emplace_back(time, relativeFile);
    auto o = openOrThrow(file_);
    o << "<?xml version=\"1.0\"?>\n<VTKFile type=\"Collection\" version=\"1.0\">\n<Collection>\n";
    for (const auto& [t, f] : entries_)
        o << fmt::format("<DataSet timestep=\"{:.9g}\" part=\"0\" file=\"{}\"/>\n", t, f);
    o << "</Collection>\n</VTKFile>\n";
}

} // namespace granula
