#pragma once
// Checkpoints: a run's complete state as named binary blocks, so `granula run --restart DIR`
// continues bit for bit. Each block is (name, element size, count, bytes); the reader checks
// names and sizes, so a checkpoint from another case or version is refused, not misread.
#include <cstdint>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <map>
#include <string>
#include <type_traits>
#include <vector>

namespace granula {

class CheckpointWriter {
  public:
    explicit CheckpointWriter(const std::filesystem::path& file);
    template <class T> void write(const std::string& name, const std::vector<T>& v) {
        static_assert(std::is_trivially_copyable_v<T>);
        block(name, sizeof(T), v.size(), v.data());
    }
    template <class T> void value(const std::string& name, const T& v) {
        static_assert(std::is_trivially_copyable_v<T>);
        block(name, sizeof(T), 1, &v);
    }
    // Writes to a temporary file and renames it, so a crash never leaves half a checkpoint.
    void commit();

  private:
    void block(const std::string& name, std::size_t size, std::size_t count, const void* data);
    std::filesystem::path file_, tmp_;
    std::ofstream out_;
};

class CheckpointReader {
  public:
    explicit CheckpointReader(const std::filesystem::path& file);
    template <class T> std::vector<T> read(const std::string& name) const {
        const auto& b = find(name, sizeof(T));
        std::vector<T> v(b.count);
        if (b.count) std::memcpy(v.data(), b.bytes.data(), b.bytes.size());
        return v;
    }
    template <class T> T value(const std::string& name) const {
        auto v = read<T>(name);
        if (v.size() != 1) fail(name, "is not a single value");
        return v[0];
    }
    bool has(const std::string& name) const { return blocks_.count(name) != 0; }

  private:
    struct Block {
        std::size_t size = 0, count = 0;
        std::vector<char> bytes;
    };
    const Block& find(const std::string& name, std::size_t size) const;
    [[noreturn]] void fail(const std::string& name, const std::string& why) const;
    std::filesystem::path file_;
    std::map<std::string, Block> blocks_;
};

} // namespace granula
