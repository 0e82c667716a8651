#include "io/vtu_reader.hpp"

#include <cstdint>
#include <cstdio>
#include <cstring>
#include <fstream>
#include <sstream>
#include <stdexcept>

namespace granula {

std::vector<unsigned char> decodeBase64(const std::string& text) {
    auto value = [](char c) -> int {
        if (c >= 'A' && c <= 'Z') return c - 'A';
        if (c >= 'a' && c <= 'z') return c - 'a' + 26;
        if (c >= '0' && c <= '9') return c - '0' + 52;
        if (c == '+') return 62;
        if (c == '/') return 63;
        return -1;
    };
    std::vector<unsigned char> out;
    std::uint32_t acc = 0;
    int bits = 0;
    for (char c : text) {
        const int v = value(c);
        if (v < 0) continue; // whitespace and '=' padding
        acc = acc << 6 | std::uint32_t(v);
        bits += 6;
        if (bits >= 8) {
            bits -= 8;
            out.push_back((acc >> bits) & 0xff);
        }
    }
    return out;
}

static std::vector<double> array(const std::string& xml, const std::string& name,
                                 const std::filesystem::path& file) {
    const auto tag = xml.find("Name=\"" + name + "\"");
    if (tag == std::string::npos)
        throw std::runtime_error(file.string() + ": no array '" + name +
                                 "' (not a granula snapshot?)");
    const auto start = xml.find('>', tag) + 1, end = xml.find("</DataArray>", start);
    const auto bytes = decodeBase64(xml.substr(start, end - start));
    if (bytes.size() < 8)
        throw std::runtime_error(file.string() + ": array '" + name + "' is empty");
    std::uint64_t n;
    std::memcpy(&n, bytes.data(), 8);
    if (bytes.size() < 8 + n || n % 8)
        throw std::runtime_error(file.string() + ": array '" + name + "' is truncated");
    std::vector<double> v(n / 8);
    std::memcpy(v.data(), bytes.data() + 8, n);
    return v;
}

ParticleSnapshot readParticlesVtu(const std::filesystem::path& file) {
    std::ifstream in(file);
    if (!in) throw std::runtime_error("cannot read " + file.string());
    std::stringstream ss;
    ss << in.rdbuf();
    const std::string xml = ss.str();
    ParticleSnapshot s;
    s.radius = array(xml, "radius", file);
    const auto p = array(xml, "Points", file);
    if (p.size() != 3 * s.radius.size())
        throw std::runtime_error(file.string() + ": inconsistent arrays");
    for (std::size_t i = 0; i < s.radius.size(); ++i)
        s.position.push_back({p[3 * i], p[3 * i + 1], p[3 * i + 2]});
    return s;
}

GridScalar readGridVtiScalar(const std::filesystem::path& file, const std::string& name) {
    std::ifstream in(file);
    if (!in) throw std::runtime_error("cannot read " + file.string());
    std::stringstream ss;
    ss << in.rdbuf();
    const std::string xml = ss.str();
    GridScalar g;
    const auto at = xml.find("WholeExtent=\"");
    int lo[3] = {0, 0, 0};
    if (at == std::string::npos || std::sscanf(xml.c_str() + at + 13, "%d %d %d %d %d %d", &lo[0],
                                               &g.n[0], &lo[1], &g.n[1], &lo[2], &g.n[2]) != 6)
        throw std::runtime_error(file.string() +
                                 ": no WholeExtent (not a granula fluid snapshot?)");
    for (int d = 0; d < 3; ++d) g.n[d] -= lo[d];
    g.values = array(xml, name, file);
    if (g.values.size() != std::size_t(g.n[0]) * g.n[1] * g.n[2])
        throw std::runtime_error(file.string() + ": array '" + name + "' does not fit the grid");
    return g;
}

} // namespace granula
