// The particle snapshots ParaView reads (VTK XML UnstructuredGrid, binary arrays in base64 with
// a UInt64 byte count): one vertex cell per particle, so that its glyph and threshold filters
// see cells as well as points, and the points and arrays as written.
#include "io/vtk.hpp"
#include "io/vtu_reader.hpp"

#include <gtest/gtest.h>

#include <cstdint>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <sstream>

using namespace granula;

namespace {

// The values of the binary DataArray named `name`: its base64 text decoded, the byte count
// in front checked against the values it holds.
template <class T> std::vector<T> dataArray(const std::string& xml, const std::string& name) {
    const std::size_t tag = xml.find("Name=\"" + name + "\"");
    EXPECT_NE(tag, std::string::npos) << name;
    if (tag == std::string::npos) return {};
    const std::size_t start = xml.find('>', tag) + 1, end = xml.find("</DataArray>", start);
    std::string text = xml.substr(start, end - start);
    std::erase_if(text, [](char c) { return c == '\n' || c == ' '; });
    const std::vector<unsigned char> bytes = decodeBase64(text);
    EXPECT_GE(bytes.size(), sizeof(std::uint64_t));
    std::uint64_t count = 0;
    std::memcpy(&count, bytes.data(), sizeof count);
    EXPECT_EQ(count, bytes.size() - sizeof count) << name;
    std::vector<T> v(count / sizeof(T));
    std::memcpy(v.data(), bytes.data() + sizeof count, v.size() * sizeof(T));
    return v;
}

} // namespace

TEST(Vtk, AParticleSnapshotHasOneVertexCellPerParticle) {
    const auto file = std::filesystem::temp_directory_path() / "granula_vtk_test.vtu";
    const std::vector<Vec3> x = {{1e-5, 2e-5, 3e-5}, {-4e-5, 0, 5e-5}, {7e-5, 8e-5, -9e-5}};
    const std::vector<double> radius = {1e-5, 1.1e-5, 0.9e-5};
    const std::vector<Vec3> velocity = {{0.1, 0, 0}, {0, -0.2, 0}, {0, 0, 0.3}};
    PointData data;
    data.scalars.push_back({"radius", &radius});
    data.vectors.push_back({"velocity", &velocity});
    writeParticlesVtu(file, x, data);
    std::ifstream in(file);
    std::stringstream text;
    text << in.rdbuf();
    const std::string xml = text.str();
    EXPECT_NE(xml.find("NumberOfPoints=\"3\" NumberOfCells=\"3\""), std::string::npos);

    EXPECT_EQ(dataArray<std::int64_t>(xml, "connectivity"), (std::vector<std::int64_t>{0, 1, 2}));
    EXPECT_EQ(dataArray<std::int64_t>(xml, "offsets"), (std::vector<std::int64_t>{1, 2, 3}));
    EXPECT_EQ(dataArray<std::uint8_t>(xml, "types"),
              (std::vector<std::uint8_t>{1, 1, 1})); // vertex
    const auto v = dataArray<double>(xml, "velocity");
    ASSERT_EQ(v.size(), 9u);
    for (std::size_t i = 0; i < 3; ++i)
        for (int c = 0; c < 3; ++c) EXPECT_EQ(v[3 * i + c], velocity[i][c]);

    const ParticleSnapshot back = readParticlesVtu(file);
    ASSERT_EQ(back.position.size(), 3u);
    for (std::size_t i = 0; i < 3; ++i) {
        for (int c = 0; c < 3; ++c) EXPECT_EQ(back.position[i][c], x[i][c]);
        EXPECT_EQ(back.radius[i], radius[i]);
    }
    std::filesystem::remove(file);
}
