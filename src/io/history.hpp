#pragma once
// A CSV time history: a header once, then one row per record, flushed so a stopped run keeps
// every row it printed.
#include <filesystem>
#include <fstream>
#include <string>
#include <vector>

namespace granula {

class HistoryCsv {
  public:
    HistoryCsv(const std::filesystem::path& file, const std::vector<std::string>& columns);
    // Continue an existing history after a restart: keeps the rows up to `time` (the rows a
    // stopped run wrote after its last checkpoint are dropped; the restart writes them again).
    static HistoryCsv resume(const std::filesystem::path& file,
                             const std::vector<std::string>& columns, double time);
    void row(const std::vector<double>& values);

  private:
    HistoryCsv(const std::filesystem::path& file, std::size_t columns, const std::string& kept);
    std::ofstream out_;
    std::size_t columns_;
};

} // namespace granula
