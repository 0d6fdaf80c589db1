#include <cstdint>
#include <cstring>
#include <fstream>
#include <map>
#include <sstream>

#include "draftlab/core/error.hpp"
#include "draftlab/core/file.hpp"
#include "draftlab/dem/geometry/mesh.hpp"

namespace draftlab::dem {
namespace {

struct VertexKey {
  double x, y, z;
  bool operator<(const VertexKey& o) const {
    if (x != o.x) return x < o.x;
    if (y != o.y) return y < o.y;
    return z < o.z;
  }
};

class MeshBuilder {
 public:
  void add(const std::array<Vec3, 3>& t) {
    std::array<int, 3> ids;
    for (int k = 0; k < 3; ++k) {
      const VertexKey key{t[k].x(), t[k].y(), t[k].z()};
      auto [it, inserted] = index_.try_emplace(key, static_cast<int>(mesh_.vertices.size()));
      if (inserted) mesh_.vertices.push_back(t[k]);
      ids[k] = it->second;
    }
    if (ids[0] == ids[1] || ids[1] == ids[2] || ids[0] == ids[2]) return;  // degenerate: no area
    mesh_.triangles.push_back(ids);
  }
  TriangleMesh take() { return std::move(mesh_); }

 private:
  TriangleMesh mesh_;
  std::map<VertexKey, int> index_;
};

std::string read_all(const std::filesystem::path& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw InputError({.file = path.string()}, "cannot open STL file");
  std::ostringstream s;
  s << in.rdbuf();
  return s.str();
}

TriangleMesh parse_binary(const std::string& bytes, const std::string& file) {
  std::uint32_t n = 0;
  std::memcpy(&n, bytes.data() + 80, 4);
  MeshBuilder b;
  for (std::uint32_t i = 0; i < n; ++i) {
    const char* rec = bytes.data() + 84 + 50 * static_cast<std::size_t>(i);
    std::array<Vec3, 3> t;
    for (int k = 0; k < 3; ++k) {
      float xyz[3];
      std::memcpy(xyz, rec + 12 + 12 * k, 12);
      t[k] = Vec3(xyz[0], xyz[1], xyz[2]);
      if (!t[k].allFinite())
        throw InputError({.file = file, .field = "triangle " + std::to_string(i + 1)}, "vertex is not a finite number");
    }
    b.add(t);
  }
  return b.take();
}

TriangleMesh parse_ascii(const std::string& text, const std::string& file) {
  std::istringstream in(text);
  std::string line;
  long line_no = 0;
  MeshBuilder b;
  std::array<Vec3, 3> t;
  int nv = -1;  // -1 outside a facet
  while (std::getline(in, line)) {
    ++line_no;
    std::istringstream ls(line);
    std::string word;
    if (!(ls >> word)) continue;
    if (word == "facet") {
      nv = 0;
    } else if (word == "vertex") {
      double x, y, z;
      if (nv < 0 || nv >= 3 || !(ls >> x >> y >> z))
        throw InputError({.file = file, .line = line_no, .field = "vertex"},
                         nv < 0 || nv >= 3 ? "vertex outside a facet or more than three in one" : "vertex needs three numbers");
      t[nv++] = Vec3(x, y, z);
    } else if (word == "endfacet") {
      if (nv != 3) throw InputError({.file = file, .line = line_no, .field = "facet"}, "facet without three vertices");
      b.add(t);
      nv = -1;
    } else if (word != "solid" && word != "endsolid" && word != "outer" && word != "endloop" && word != "normal") {
      throw InputError({.file = file, .line = line_no, .field = word}, "unexpected keyword in ASCII STL");
    }
  }
  if (nv >= 0) throw InputError({.file = file, .line = line_no, .field = "facet"}, "file ends inside a facet");
  return b.take();
}

}  // namespace

TriangleMesh read_stl(const std::filesystem::path& path) {
  const std::string bytes = read_all(path);
  const std::string file = path.string();
  // A binary STL may also begin with "solid"; its size settles which one it is.
  if (bytes.size() >= 84) {
    std::uint32_t n = 0;
    std::memcpy(&n, bytes.data() + 80, 4);
    if (bytes.size() == 84 + 50 * static_cast<std::size_t>(n)) return parse_binary(bytes, file);
  }
  if (bytes.rfind("solid", 0) == 0) {
    TriangleMesh m = parse_ascii(bytes, file);
    if (m.triangles.empty()) throw InputError({.file = file}, "STL file holds no triangles");
    return m;
  }
  throw InputError({.file = file}, "neither an ASCII STL (starting with 'solid') nor a binary STL of consistent size");
}

void write_stl_ascii(const std::filesystem::path& path, const TriangleMesh& mesh, const std::string& name) {
  std::ostringstream out;
  out.precision(17);
  out << "solid " << name << "\n";
  for (const auto& t : mesh.triangles) {
    const Vec3 &a = mesh.vertices[t[0]], &b = mesh.vertices[t[1]], &c = mesh.vertices[t[2]];
    const Vec3 n = (b - a).cross(c - a).normalized();
    out << " facet normal " << n.x() << ' ' << n.y() << ' ' << n.z() << "\n  outer loop\n";
    for (const Vec3* v : {&a, &b, &c}) out << "   vertex " << v->x() << ' ' << v->y() << ' ' << v->z() << "\n";
    out << "  endloop\n endfacet\n";
  }
  out << "endsolid " << name << "\n";
  write_file_replacing(path, out.str());
}

}  // namespace draftlab::dem
