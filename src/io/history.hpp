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
    void row(const std::vector<double>& values);

  private:
    std::ofstream out_;
    std::size_t columns_;
};

} // namespace granula
