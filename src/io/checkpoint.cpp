#include "io/checkpoint.hpp"

#include <stdexcept>

namespace granula {

static const char kMagic[8] = {'G', 'R', 'N', 'L', 'C', 'K', 'P', '1'};

CheckpointWriter::CheckpointWriter(const std::filesystem::path& file)
    : file_(file), tmp_(file.string() + ".tmp"), out_(tmp_, std::ios::binary) {
    if (!out_) throw std::runtime_error("cannot write checkpoint " + tmp_.string());
    out_.write(kMagic, sizeof kMagic);
}

void CheckpointWriter::block(const std::string& name, std::size_t size, std::size_t count,
                             const void* data) {
    const std::uint64_t header[3] = {name.size(), size, count};
    out_.write(reinterpret_cast<const char*>(header), sizeof header);
    out_.write(name.data(), std::streamsize(name.size()));
    out_.write(static_cast<const char*>(data), std::streamsize(size * count));
}

void CheckpointWriter::commit() {
    out_.close();
    if (!out_) throw std::runtime_error("writing checkpoint " + tmp_.string() + " failed");
    std::filesystem::rename(tmp_, file_);
}

CheckpointReader::CheckpointReader(const std::filesystem::path& file) : file_(file) {
    std::ifstream in(file, std::ios::binary);
    if (!in) throw std::runtime_error("cannot read checkpoint " + file.string());
    char magic[8];
    in.read(magic, sizeof magic);
    if (!in || std::memcmp(magic, kMagic, sizeof magic) != 0)
        throw std::runtime_error(file.string() + " is not a granula checkpoint");
    for (;;) {
        std::uint64_t header[3];
        in.read(reinterpret_cast<char*>(header), sizeof header);
        if (in.gcount() == 0) break;
        if (!in || header[0] > 4096)
            throw std::runtime_error(file.string() + ": corrupt checkpoint");
        std::string name(header[0], '\0');
        in.read(name.data(), std::streamsize(header[0]));
        Block b;
        b.size = header[1];
        b.count = header[2];
        b.bytes.resize(b.size * b.count);
        in.read(b.bytes.data(), std::streamsize(b.bytes.size()));
        if (!in) throw std::runtime_error(file.string() + ": truncated checkpoint");
        blocks_[name] = std::move(b);
    }
}

const CheckpointReader::Block& CheckpointReader::find(const std::string& name,
                                                      std::size_t size) const {
    auto it = blocks_.find(name);
    if (it == blocks_.end()) fail(name, "is missing");
    if (it->second.size != size) fail(name, "has another element size");
    return it->second;
}

void CheckpointReader::fail(const std::string& name, const std::string& why) const {
    throw std::runtime_error("checkpoint " + file_.string() + ": block '" + name + "' " + why +
                             " (written by another case or version?)");
}

} // namespace granula
