#include "io/history.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <stdexcept>

namespace granula {

HistoryCsv::HistoryCsv(const std::filesystem::path& file, const std::vector<std::string>& columns)
    : out_(file), columns_(columns.size()) {
    if (!out_) throw std::runtime_error("cannot write " + file.string());
    for (std::size_t i = 0; i < columns.size(); ++i) out_ << (i ? "," : "") << columns[i];
    out_ << "\n";
}

HistoryCsv::HistoryCsv(const std::filesystem::path& file, std::size_t columns,
                       const std::string& kept)
    : out_(file), columns_(columns) {
    if (!out_) throw std::runtime_error("cannot write " + file.string());
    out_ << kept;
    out_.flush();
}

HistoryCsv HistoryCsv::resume(const std::filesystem::path& file,
                              const std::vector<std::string>& columns, double time) {
    std::ifstream in(file);
    std::string want;
    for (std::size_t i = 0; i < columns.size(); ++i) want += (i ? "," : "") + columns[i];
    std::string line, kept, pad;
    bool header = true;
    while (std::getline(in, line)) {
        if (header) {
            // A history of an earlier version that wrote fewer columns goes on under this
            // version's header, its rows with nan where they have no value; rows of another
            // width would otherwise follow rows of this one under the old header.
            if (line != want) {
                if (want.rfind(line + ",", 0) != 0)
                    throw std::runtime_error(
                        file.string() +
                        " has other columns than this version of granula writes (the run was "
                        "started by another version): continue it with that version, or start "
                        "it again");
                for (auto c = std::count(line.begin(), line.end(), ',') + 1;
                     c < std::ptrdiff_t(columns.size()); ++c)
                    pad += ",nan";
            }
            kept += want + "\n";
            header = false;
            continue;
        }
        if (std::stod(line.substr(0, line.find(','))) <= time * (1 + 1e-9)) // written to 10 digits
            kept += line + pad + "\n";
    }
    if (kept.empty()) return HistoryCsv(file, columns);
    return HistoryCsv(file, columns.size(), kept);
}

void HistoryCsv::row(const std::vector<double>& values) {
    if (values.size() != columns_) throw std::logic_error("history row of the wrong width");
    for (std::size_t i = 0; i < values.size(); ++i)
        out_ << (i ? "," : "") << fmt::format("{:.10g}", values[i]);
    out_ << "\n";
    out_.flush();
}

} // namespace granula
