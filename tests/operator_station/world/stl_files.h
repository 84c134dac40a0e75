#pragma once
// Small STL (ASCII and binary) and OBJ files written from triangle lists, for the mesh-file tests
// (tests/world, tests/workcell). Corners counter-clockwise seen from outside.

#include <algorithm>
#include <array>
#include <cstdint>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <map>
#include <string>
#include <vector>

namespace teleprog::test_stl {

using Corner = std::array<double, 3>;
using Triangle = std::array<Corner, 3>;

/// The unit cube [0, 1]^3 as 12 triangles (two per side, outward winding).
inline std::vector<Triangle> unit_cube_triangles() {
  const Corner c[8] = {{0, 0, 0}, {1, 0, 0}, {0, 1, 0}, {1, 1, 0},
                       {0, 0, 1}, {1, 0, 1}, {0, 1, 1}, {1, 1, 1}};
  const int f[12][3] = {{0, 2, 3}, {0, 3, 1}, {4, 5, 7}, {4, 7, 6}, {0, 1, 5}, {0, 5, 4},
                        {2, 6, 7}, {2, 7, 3}, {0, 4, 6}, {0, 6, 2}, {1, 3, 7}, {1, 7, 5}};
  std::vector<Triangle> t;
  for (const auto& i : f) t.push_back({c[i[0]], c[i[1]], c[i[2]]});
  return t;
}

/// The tetrahedron (0,0,0), (1,0,0), (0,1,0), (0,0,1): volume 1/6.
inline std::vector<Triangle> unit_tetrahedron_triangles() {
  const Corner o{0, 0, 0}, x{1, 0, 0}, y{0, 1, 0}, z{0, 0, 1};
  return {{o, y, x}, {o, x, z}, {o, z, y}, {x, y, z}};
}

/// "solid NAME / facet normal 0 0 0 / outer loop / vertex ... / endloop / endfacet / endsolid".
inline std::string ascii_stl(const std::vector<Triangle>& triangles, const std::string& name = "part") {
  std::string s = "solid " + name + "\n";
  char buf[128];
  for (const auto& t : triangles) {
    s += "  facet normal 0 0 0\n    outer loop\n";
    for (const auto& c : t) {
      std::snprintf(buf, sizeof buf, "      vertex %.17g %.17g %.17g\n", c[0], c[1], c[2]);
      s += buf;
    }
    s += "    endloop\n  endfacet\n";
  }
  return s + "endsolid " + name + "\n";
}

/// 80-byte header (starting with `header`), uint32 count (`declared_count`, default the real one),
/// 50 bytes per triangle (zero normal, float32 corners, zero attribute), little-endian.
inline std::string binary_stl(const std::vector<Triangle>& triangles, const std::string& header = "binary test part",
                              long long declared_count = -1) {
  std::string s(80, ' ');
  s.replace(0, std::min<std::size_t>(header.size(), 80), header.substr(0, 80));
  auto put_u32 = [&](std::uint32_t v) {
    for (int i = 0; i < 4; ++i) s.push_back(static_cast<char>((v >> (8 * i)) & 0xffu));
  };
  auto put_f32 = [&](float f) {
    std::uint32_t bits;
    std::memcpy(&bits, &f, 4);
    put_u32(bits);
  };
  put_u32(static_cast<std::uint32_t>(declared_count < 0 ? static_cast<long long>(triangles.size()) : declared_count));
  for (const auto& t : triangles) {
    for (int i = 0; i < 3; ++i) put_f32(0.0f);
    for (const auto& c : t) {
      for (double x : c) put_f32(static_cast<float>(x));
    }
    s.push_back('\0');
    s.push_back('\0');
  }
  return s;
}

/// The same triangles as an OBJ file, with shared vertices (exact duplicates merged).
inline std::string obj_of(const std::vector<Triangle>& triangles) {
  std::map<Corner, int> index;
  std::string v, f;
  char buf[128];
  for (const auto& t : triangles) {
    f += "f";
    for (const auto& c : t) {
      auto it = index.find(c);
      if (it == index.end()) {
        it = index.emplace(c, static_cast<int>(index.size()) + 1).first;
        std::snprintf(buf, sizeof buf, "v %.17g %.17g %.17g\n", c[0], c[1], c[2]);
        v += buf;
      }
      f += " " + std::to_string(it->second);
    }
    f += "\n";
  }
  return v + f;
}

/// The folder the tests write their mesh files into, relative to TELEPROG_BINARY_DIR.
inline constexpr const char* kDir = "mesh_test_files";

/// Writes `bytes` to TELEPROG_BINARY_DIR/mesh_test_files/name (creating the folder) and returns
/// the path.
inline std::string write_file(const std::string& name, const std::string& bytes) {
  const std::string dir = std::string(TELEPROG_BINARY_DIR) + "/" + kDir;
  std::filesystem::create_directories(dir);
  const std::string path = dir + "/" + name;
  std::ofstream(path, std::ios::binary | std::ios::trunc) << bytes;
  return path;
}

}  // namespace teleprog::test_stl
