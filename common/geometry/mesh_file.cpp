#include "common/geometry/mesh_file.h"

#include <array>
#include <charconv>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <fstream>
#include <iterator>
#include <limits>
#include <locale>
#include <sstream>
#include <unordered_map>

namespace teleprog::geometry {
namespace {

std::string lower(std::string s) {
  for (char& c : s) {
    if (c >= 'A' && c <= 'Z') c = static_cast<char>(c - 'A' + 'a');
  }
  return s;
}

bool is_space(char c) { return c == ' ' || c == '\t' || c == '\n' || c == '\r' || c == '\f' || c == '\v'; }

void check_scale(const std::string& path, double scale) {
  if (!std::isfinite(scale) || scale <= 0) throw MeshFileError(path + ": scale must be positive and finite");
}

std::string read_all(const std::string& path, MeshFormat format) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw MeshFileError(path + ": cannot open the " + to_string(format) + " file");
  std::string data((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  if (in.bad()) throw MeshFileError(path + ": cannot read the " + to_string(format) + " file");
  return data;
}

// ---------------------------------------------------------------------------------------------
// STL corner welding: a uniform grid of cells no smaller than the tolerance, so a vertex within the
// tolerance of a corner lies in the corner's cell or one of its 26 neighbours.

struct CellHash {
  std::size_t operator()(const std::array<long long, 3>& c) const {
    const auto h = static_cast<std::uint64_t>(c[0]) * 73856093u ^
                   static_cast<std::uint64_t>(c[1]) * 19349663u ^
                   static_cast<std::uint64_t>(c[2]) * 83492791u;
    return static_cast<std::size_t>(h);
  }
};

class Welder {
 public:
  Welder(const Vector3& lo_m, double diagonal_m, double tolerance_m)
      : lo_m_(lo_m), tolerance_m_(tolerance_m) {
    // Cells at least 1e-15 x the diagonal keep the cell indices far from overflow.
    cell_m_ = std::max(tolerance_m, 1e-15 * diagonal_m);
    if (!(cell_m_ > 0)) cell_m_ = 1.0;  // all corners coincide: only exact matches
  }

  /// Index in `vertices_m` of the first vertex within the tolerance of p_m (appended if none).
  int add(const Vector3& p_m, std::vector<Vector3>& vertices_m) {
    const std::array<long long, 3> c = cell_of(p_m);
    int best = -1;
    for (long long dx = -1; dx <= 1; ++dx) {
      for (long long dy = -1; dy <= 1; ++dy) {
        for (long long dz = -1; dz <= 1; ++dz) {
          const auto it = grid_.find({c[0] + dx, c[1] + dy, c[2] + dz});
          if (it == grid_.end()) continue;
          for (int i : it->second) {
            if ((best < 0 || i < best) && (vertices_m[static_cast<std::size_t>(i)] - p_m).norm() <= tolerance_m_) {
              best = i;
            }
          }
        }
      }
    }
    if (best >= 0) return best;
    const int index = static_cast<int>(vertices_m.size());
    vertices_m.push_back(p_m);
    grid_[c].push_back(index);
    return index;
  }

 private:
  std::array<long long, 3> cell_of(const Vector3& p_m) const {
    const Vector3 q = (p_m - lo_m_) / cell_m_;
    return {static_cast<long long>(std::floor(q.x())), static_cast<long long>(std::floor(q.y())),
            static_cast<long long>(std::floor(q.z()))};
  }

  Vector3 lo_m_;
  double tolerance_m_;
  double cell_m_ = 1.0;
  std::unordered_map<std::array<long long, 3>, std::vector<int>, CellHash> grid_;
};

// Triangles as read from an STL file, three corners each, with where each came from.
struct TriangleSoup {
  std::vector<Vector3> corners_m;       // 3 per triangle
  std::vector<std::string> locations;   // "PATH:LINE: facet 3" or "PATH: triangle 3 (byte 134)"
};

const char* ordinal(int k) { return k == 0 ? "1st" : (k == 1 ? "2nd" : "3rd"); }

MeshData weld(const std::string& path, const TriangleSoup& soup, double weld_relative_tolerance,
              bool binary) {
  MeshData mesh;
  mesh.format = MeshFormat::kStl;
  mesh.binary = binary;
  Vector3 lo_m = soup.corners_m.front(), hi_m = soup.corners_m.front();
  for (const auto& p : soup.corners_m) {
    lo_m = lo_m.cwiseMin(p);
    hi_m = hi_m.cwiseMax(p);
  }
  const double diagonal_m = (hi_m - lo_m).norm();
  if (!std::isfinite(diagonal_m)) {
    throw MeshFileError(path + ": the corners span a non-finite bounding box");
  }
  const double tolerance_m = weld_relative_tolerance * diagonal_m;
  Welder welder(lo_m, diagonal_m, tolerance_m);
  const std::size_t triangles = soup.corners_m.size() / 3;
  for (std::size_t t = 0; t < triangles; ++t) {
    std::vector<int> face(3);
    for (std::size_t k = 0; k < 3; ++k) face[k] = welder.add(soup.corners_m[3 * t + k], mesh.vertices_m);
    for (int a = 0; a < 3; ++a) {
      for (int b = a + 1; b < 3; ++b) {
        if (face[static_cast<std::size_t>(a)] == face[static_cast<std::size_t>(b)]) {
          std::ostringstream tol;
          tol << tolerance_m;
          throw MeshFileError(soup.locations[t] + " is degenerate: its " + ordinal(a) + " and " +
                              ordinal(b) + " corners coincide (corners closer than " + tol.str() +
                              " m are welded)");
        }
      }
    }
    mesh.faces.push_back(std::move(face));
  }
  return mesh;
}

// ---------------------------------------------------------------------------------------------
// Binary STL.

std::uint32_t le_u32(const unsigned char* p) {
  return static_cast<std::uint32_t>(p[0]) | (static_cast<std::uint32_t>(p[1]) << 8) |
         (static_cast<std::uint32_t>(p[2]) << 16) | (static_cast<std::uint32_t>(p[3]) << 24);
}

float le_f32(const unsigned char* p) {
  static_assert(sizeof(float) == 4 && std::numeric_limits<float>::is_iec559, "IEEE-754 float32 needed");
  const std::uint32_t bits = le_u32(p);
  float f;
  std::memcpy(&f, &bits, sizeof f);
  return f;
}

constexpr std::uint64_t kBinaryHeaderBytes = 84;  // 80-byte header + uint32 count
constexpr std::uint64_t kBinaryTriangleBytes = 50;

bool starts_with_solid(const std::string& data) {
  std::size_t i = 0;
  while (i < data.size() && is_space(data[i])) ++i;
  if (data.size() - i < 5 || lower(data.substr(i, 5)) != "solid") return false;
  return data.size() == i + 5 || is_space(data[i + 5]);
}

TriangleSoup read_binary_stl(const std::string& path, const std::string& data, double scale) {
  const std::uint64_t size = data.size();
  const std::string hint = starts_with_solid(data)
                               ? " (it starts with 'solid' but is not ASCII STL text: it holds NUL bytes)"
                               : "";
  if (size < kBinaryHeaderBytes) {
    throw MeshFileError(path + ": truncated binary STL: the file has " + std::to_string(size) +
                        " bytes, expected at least 84 (an 80-byte header and a uint32 triangle count)" +
                        hint);
  }
  const auto* bytes = reinterpret_cast<const unsigned char*>(data.data());
  const std::uint64_t count = le_u32(bytes + 80);
  const std::uint64_t expected = kBinaryHeaderBytes + kBinaryTriangleBytes * count;
  if (size != expected) {
    throw MeshFileError(path + ": " + (size < expected ? "truncated binary STL" : "binary STL size does not match its triangle count") +
                        ": the header declares " + std::to_string(count) + " triangles (84 + 50 x " +
                        std::to_string(count) + " = " + std::to_string(expected) +
                        " bytes) but the file has " + std::to_string(size) + " bytes" + hint);
  }
  if (count == 0) throw MeshFileError(path + ": binary STL with no triangles");
  TriangleSoup soup;
  soup.corners_m.reserve(3 * count);
  for (std::uint64_t t = 0; t < count; ++t) {
    const std::uint64_t offset = kBinaryHeaderBytes + kBinaryTriangleBytes * t;
    const std::string where = path + ": triangle " + std::to_string(t) + " (byte " + std::to_string(offset) + ")";
    for (std::uint64_t k = 0; k < 3; ++k) {
      const unsigned char* p = bytes + offset + 12 + 12 * k;  // after the 12-byte normal (ignored)
      const Vector3 raw(le_f32(p), le_f32(p + 4), le_f32(p + 8));
      const Vector3 p_m = scale * raw;
      if (!p_m.allFinite()) {
        std::ostringstream text;
        text << where << ": the " << ordinal(static_cast<int>(k)) << " corner (" << raw.x() << ", "
             << raw.y() << ", " << raw.z() << ") is not finite" << (raw.allFinite() ? " after scaling" : "");
        throw MeshFileError(text.str());
      }
      soup.corners_m.push_back(p_m);
    }
    soup.locations.push_back(where);
  }
  return soup;
}

// ---------------------------------------------------------------------------------------------
// ASCII STL.

class Tokens {
 public:
  explicit Tokens(const std::string& text) : text_(text) {}

  /// The next whitespace-separated token; false at the end of the text.
  bool next(std::string& token) {
    while (pos_ < text_.size() && is_space(text_[pos_])) {
      if (text_[pos_] == '\n') ++line_;
      ++pos_;
    }
    if (pos_ >= text_.size()) return false;
    const std::size_t start = pos_;
    while (pos_ < text_.size() && !is_space(text_[pos_])) ++pos_;
    token = text_.substr(start, pos_ - start);
    return true;
  }
  /// Skips to the start of the next line (the solid's name after "solid" / "endsolid").
  void skip_line() {
    while (pos_ < text_.size() && text_[pos_] != '\n') ++pos_;
  }
  /// The line of the last token read (the last line at the end of the text).
  int line() const { return line_; }

 private:
  const std::string& text_;
  std::size_t pos_ = 0;
  int line_ = 1;
};

TriangleSoup read_ascii_stl(const std::string& path, const std::string& data, double scale) {
  Tokens tokens(data);
  auto fail = [&](const std::string& message) -> void {
    throw MeshFileError(path + ":" + std::to_string(tokens.line()) + ": " + message);
  };
  std::string token;
  auto expect = [&](const char* what) -> std::string {
    if (!tokens.next(token)) fail(std::string("unexpected end of file, expected ") + what);
    return lower(token);
  };
  auto keyword = [&](const char* word) {
    if (expect((std::string("'") + word + "'").c_str()) != word) {
      fail(std::string("expected '") + word + "', found '" + token + "'");
    }
  };
  auto number = [&](const char* what) -> double {
    expect(what);
    const char* first = token.data();
    const char* last = token.data() + token.size();
    if (first != last && *first == '+') ++first;
    double value = 0;
    const auto [end, error] = std::from_chars(first, last, value);
    if (error == std::errc::result_out_of_range) fail("number '" + token + "' is out of range");
    if (error != std::errc() || end != last) {
      fail(std::string("expected ") + what + ", found '" + token + "'");
    }
    return value;
  };

  TriangleSoup soup;
  keyword("solid");
  tokens.skip_line();  // the solid's name
  for (;;) {
    const std::string word = expect("'facet' or 'endsolid'");
    if (word == "endsolid") {
      if (soup.corners_m.empty()) fail("the solid has no facets");
      break;
    }
    if (word != "facet") fail("expected 'facet' or 'endsolid', found '" + token + "'");
    const int facet_line = tokens.line();
    const std::string where = path + ":" + std::to_string(facet_line) + ": facet " +
                              std::to_string(soup.locations.size());
    keyword("normal");
    for (int i = 0; i < 3; ++i) number("a normal component");  // ignored: the winding orients
    keyword("outer");
    keyword("loop");
    for (int k = 0; k < 3; ++k) {
      const std::string w = expect("'vertex'");
      if (w == "endloop") {
        fail("a facet needs 3 vertices, found " + std::to_string(k));
      }
      if (w != "vertex") fail("expected 'vertex', found '" + token + "'");
      Vector3 raw;
      raw.x() = number("a vertex coordinate x");
      raw.y() = number("a vertex coordinate y");
      raw.z() = number("a vertex coordinate z");
      const Vector3 p_m = scale * raw;
      if (!raw.allFinite()) fail("vertex coordinates are not finite");
      if (!p_m.allFinite()) fail("vertex coordinates are not finite after scaling");
      soup.corners_m.push_back(p_m);
    }
    const std::string w = expect("'endloop'");
    if (w == "vertex") fail("a facet must have exactly 3 vertices (found a 4th)");
    if (w != "endloop") fail("expected 'endloop', found '" + token + "'");
    keyword("endfacet");
    soup.locations.push_back(where);
  }
  tokens.skip_line();  // the name after endsolid
  if (tokens.next(token)) {
    fail(lower(token) == "solid" ? "a second 'solid': one solid per STL file"
                                 : "expected the end of the file after 'endsolid', found '" + token + "'");
  }
  return soup;
}

}  // namespace

const char* to_string(MeshFormat format) {
  switch (format) {
    case MeshFormat::kObj: return "OBJ";
    case MeshFormat::kStl: return "STL";
  }
  return "?";
}

std::string mesh_file_extension(const std::string& path) {
  const auto slash = path.rfind('/');
  const std::string name = slash == std::string::npos ? path : path.substr(slash + 1);
  const auto dot = name.rfind('.');
  return dot == std::string::npos ? "" : name.substr(dot);
}

std::optional<MeshFormat> mesh_format_from_path(const std::string& path) {
  const std::string ext = lower(mesh_file_extension(path));
  if (ext == ".obj") return MeshFormat::kObj;
  if (ext == ".stl") return MeshFormat::kStl;
  return std::nullopt;
}

MeshData read_obj_file(const std::string& path, double scale) {
  std::ifstream in(path);
  if (!in) throw MeshFileError(path + ": cannot open the OBJ file");
  check_scale(path, scale);
  MeshData mesh;
  mesh.format = MeshFormat::kObj;
  std::string line;
  int line_no = 0;
  while (std::getline(in, line)) {
    ++line_no;
    const std::string where = path + ":" + std::to_string(line_no) + ": ";
    std::istringstream ls(line);
    ls.imbue(std::locale::classic());
    std::string tag;
    if (!(ls >> tag) || tag[0] == '#') continue;
    if (tag == "v") {
      double x, y, z;
      if (!(ls >> x >> y >> z)) throw MeshFileError(where + "expected 'v x y z'");
      const Vector3 p(x * scale, y * scale, z * scale);
      if (!p.allFinite()) throw MeshFileError(where + "vertex coordinates are not finite");
      mesh.vertices_m.push_back(p);
    } else if (tag == "f") {
      std::vector<int> loop;
      std::string token;
      while (ls >> token) {
        const std::string index_text = token.substr(0, token.find('/'));
        std::size_t used = 0;
        long idx = 0;
        try {
          idx = std::stol(index_text, &used);
        } catch (const std::exception&) {
          used = 0;
        }
        if (used != index_text.size() || index_text.empty() || idx == 0) {
          throw MeshFileError(where + "bad face index '" + token + "'");
        }
        const long count = static_cast<long>(mesh.vertices_m.size());
        const long resolved = idx > 0 ? idx - 1 : count + idx;
        if (resolved < 0 || resolved >= count) {
          throw MeshFileError(where + "face index " + std::to_string(idx) +
                              " refers to a vertex not defined yet (" + std::to_string(count) +
                              " so far)");
        }
        loop.push_back(static_cast<int>(resolved));
      }
      if (loop.size() < 3) throw MeshFileError(where + "a face needs at least 3 vertices");
      mesh.faces.push_back(std::move(loop));
    } else if (tag == "vt" || tag == "vn" || tag == "o" || tag == "g" || tag == "s" ||
               tag == "usemtl" || tag == "mtllib" || tag == "vp") {
      continue;
    } else if (tag == "l" || tag == "p") {
      throw MeshFileError(where + "lines and points are not solids ('" + tag + "')");
    } else {
      throw MeshFileError(where + "unknown OBJ statement '" + tag + "'");
    }
  }
  return mesh;
}

MeshData read_stl_file(const std::string& path, double scale, double weld_relative_tolerance) {
  const std::string data = read_all(path, MeshFormat::kStl);
  check_scale(path, scale);
  if (data.empty()) throw MeshFileError(path + ": the STL file is empty");
  if (!std::isfinite(weld_relative_tolerance) || weld_relative_tolerance < 0) {
    throw MeshFileError(path + ": the weld tolerance must be finite and >= 0");
  }
  bool binary = true;
  if (data.size() >= kBinaryHeaderBytes) {
    const auto* bytes = reinterpret_cast<const unsigned char*>(data.data());
    binary = data.size() == kBinaryHeaderBytes + kBinaryTriangleBytes * le_u32(bytes + 80);
  }
  if (!binary || data.size() < kBinaryHeaderBytes) {
    binary = !(starts_with_solid(data) && data.find('\0') == std::string::npos);
  }
  const TriangleSoup soup = binary ? read_binary_stl(path, data, scale) : read_ascii_stl(path, data, scale);
  return weld(path, soup, weld_relative_tolerance, binary);
}

MeshData read_mesh_file(const std::string& path, double scale, double weld_relative_tolerance) {
  const auto format = mesh_format_from_path(path);
  if (!format) {
    throw MeshFileError(path + ": unsupported mesh format '" + mesh_file_extension(path) +
                        "' (expected Wavefront .obj or STL .stl)");
  }
  return *format == MeshFormat::kObj ? read_obj_file(path, scale)
                                     : read_stl_file(path, scale, weld_relative_tolerance);
}

std::string mesh_file_error(const std::string& path, const std::string& reason) {
  const bool stl = mesh_format_from_path(path) == MeshFormat::kStl;
  return path + ": " + reason +
         (stl ? " (STL: faces are the facets in file order and vertices the distinct welded corners in order of first "
                "use, both from 0)"
              : "");
}

}  // namespace teleprog::geometry
