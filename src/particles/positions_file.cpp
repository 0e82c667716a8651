#include "particles/positions_file.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cctype>
#include <charconv>
#include <cmath>
#include <fstream>
#include <numeric>
#include <sstream>
#include <stdexcept>
#include <string>

namespace granula {

namespace {

// Everything after '#' is a comment in the LAMMPS format.
std::string stripComment(const std::string& line) {
    const auto hash = line.find('#');
    return hash == std::string::npos ? line : line.substr(0, hash);
}

bool blank(const std::string& s) {
    return std::all_of(s.begin(), s.end(), [](unsigned char c) { return std::isspace(c); });
}

std::vector<std::string> words(const std::string& s) {
    std::istringstream in(s);
    std::vector<std::string> w;
    for (std::string t; in >> t;) w.push_back(t);
    return w;
}

bool toDouble(const std::string& s, double& v) {
    const char* end = s.data() + s.size();
    auto [p, ec] = std::from_chars(s.data(), end, v);
    return ec == std::errc() && p == end;
}

} // namespace

std::vector<FileParticle> readLammpsData(const std::filesystem::path& file) {
    std::ifstream in(file);
    if (!in) throw std::runtime_error(fmt::format("cannot open '{}'", file.string()));
    auto where = [&](long line) { return fmt::format("{}:{}", file.string(), line); };

    long lineNo = 0, atoms = -1;
    std::string line;
    bool inAtoms = false;
    std::vector<std::pair<long long, FileParticle>> rows;
    // The first line is a title and is never parsed.
    if (std::getline(in, line)) ++lineNo;
    while (std::getline(in, line)) {
        ++lineNo;
        const std::string s = stripComment(line);
        if (blank(s)) continue;
        const auto w = words(s);
        if (!inAtoms) {
            if (w.size() == 2 && w[1] == "atoms") {
                double n;
                if (!toDouble(w[0], n) || n < 0 || n != std::floor(n))
                    throw std::runtime_error(where(lineNo) + ": bad atom count '" + w[0] + "'");
                atoms = long(n);
            } else if (w[0] == "Atoms") {
                if (atoms < 0)
                    throw std::runtime_error(where(lineNo) +
                                             ": 'Atoms' section before the 'N atoms' header");
                inAtoms = true;
            }
            continue;
        }
        // A new section (Velocities, ...) ends the atoms.
        if (std::isalpha(static_cast<unsigned char>(w[0][0]))) break;
        if (w.size() < 7)
            throw std::runtime_error(where(lineNo) +
                                     ": expected 'id type diameter density x y z', got " +
                                     std::to_string(w.size()) + " fields");
        double v[7];
        for (int k = 0; k < 7; ++k)
            if (!toDouble(w[k], v[k]))
                throw std::runtime_error(where(lineNo) + ": '" + w[k] + "' is not a number");
        if (!(v[2] > 0.0) || !(v[3] > 0.0))
            throw std::runtime_error(where(lineNo) + ": diameter and density must be positive");
        for (int k = 4; k < 7; ++k)
            if (!std::isfinite(v[k]))
                throw std::runtime_error(where(lineNo) + ": position is not finite");
        if (v[0] != std::floor(v[0]))
            throw std::runtime_error(where(lineNo) + ": atom id '" + w[0] + "' is not an integer");
        rows.push_back({(long long)v[0], {(long long)v[0], {v[4], v[5], v[6]}, 0.5 * v[2], v[3]}});
    }
    if (atoms < 0) throw std::runtime_error(file.string() + ": no 'N atoms' header");
    if (!inAtoms) throw std::runtime_error(file.string() + ": no 'Atoms' section");
    if (long(rows.size()) != atoms)
        throw std::runtime_error(fmt::format("{}: the header announces {} atoms, the Atoms section "
                                             "holds {}",
                                             file.string(), atoms, rows.size()));
    std::sort(rows.begin(), rows.end(), [](auto& a, auto& b) { return a.first < b.first; });
    for (std::size_t i = 1; i < rows.size(); ++i)
        if (rows[i].first == rows[i - 1].first)
            throw std::runtime_error(
                fmt::format("{}: atom id {} appears twice", file.string(), rows[i].first));
    std::vector<FileParticle> out(rows.size());
    for (std::size_t i = 0; i < rows.size(); ++i) out[i] = rows[i].second;
    return out;
}

} // namespace granula
