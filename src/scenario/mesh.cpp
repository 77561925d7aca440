// Mesh files (OBJ, STL) through Assimp, read into memory first: the reader decides what is read
// (a regular file, bounded in size) and Assimp parses bytes only, so it never opens other files.
#include "bfsim/scenario/mesh.hpp"

#include <assimp/Importer.hpp>
#include <assimp/postprocess.h>
#include <assimp/scene.h>

#include <algorithm>
#include <cctype>
#include <cstdint>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <map>
#include <mutex>
#include <optional>
#include <string_view>

#include <sys/stat.h>
#include <time.h>

#include "bfsim/scenario/limits.hpp"

namespace bfsim {

namespace fs = std::filesystem;

double TriangleMesh::bounding_radius(int dimension) const {
  double r2 = 0;
  for (const Eigen::Vector3d& v : vertices) {
    r2 = std::max(r2, dimension == 2 ? v.head<2>().squaredNorm() : v.squaredNorm());
  }
  return std::sqrt(r2);
}

Eigen::Vector3d TriangleMesh::lower() const {
  Eigen::Vector3d lo = Eigen::Vector3d::Constant(vertices.empty() ? 0.0 : HUGE_VAL);
  for (const Eigen::Vector3d& v : vertices) lo = lo.cwiseMin(v);
  return lo;
}

Eigen::Vector3d TriangleMesh::upper() const {
  Eigen::Vector3d hi = Eigen::Vector3d::Constant(vertices.empty() ? 0.0 : -HUGE_VAL);
  for (const Eigen::Vector3d& v : vertices) hi = hi.cwiseMax(v);
  return hi;
}

namespace {

std::string lower_ext(const std::string& path) {
  std::string e = fs::path(path).extension().string();
  std::transform(e.begin(), e.end(), e.begin(), [](unsigned char c) { return static_cast<char>(std::tolower(c)); });
  return e;
}

std::string read_bounded(const std::string& path) {
  std::error_code ec;
  const fs::file_status st = fs::status(path, ec);
  if (ec || !fs::exists(st)) throw MeshError("no such file");
  if (!fs::is_regular_file(st)) throw MeshError("not a regular file");
  const auto size = fs::file_size(path, ec);
  if (ec) throw MeshError("cannot read the file: " + ec.message());
  if (size > limits::kMaxMeshFileBytes) {
    throw MeshError("the file is " + std::to_string(size) + " bytes, more than the limit of " +
                    std::to_string(limits::kMaxMeshFileBytes));
  }
  std::ifstream in(path, std::ios::binary);
  if (!in) throw MeshError("cannot open the file for reading");
  std::string bytes(static_cast<std::size_t>(size), '\0');
  in.read(bytes.data(), static_cast<std::streamsize>(bytes.size()));
  if (in.gcount() != static_cast<std::streamsize>(bytes.size())) throw MeshError("cannot read the file");
  return bytes;
}

std::string mesh_ext(const std::string& path) {
  const std::string ext = lower_ext(path);
  if (ext != ".obj" && ext != ".stl") throw MeshError("expected an .obj or .stl file, got '" + ext + "'");
  return ext;
}

// The mesh in a file's bytes; `ext` (".obj" or ".stl") says how to read them.
TriangleMesh parse_mesh(const std::string& bytes, const std::string& ext) {
  if (bytes.empty()) throw MeshError("the file is empty");
  Assimp::Importer importer;
  const aiScene* scene = importer.ReadFileFromMemory(
      bytes.data(), bytes.size(),
      aiProcess_Triangulate | aiProcess_PreTransformVertices,
      ext.c_str() + 1);
  if (!scene || (scene->mFlags & AI_SCENE_FLAGS_INCOMPLETE)) {
    std::string why = importer.GetErrorString();
    if (why.size() > 120) why = why.substr(0, 120) + "...";
    for (char& c : why) {
      if (c == '\n' || c == '\r') c = ' ';
    }
    throw MeshError("not a readable " + ext.substr(1) + " mesh" + (why.empty() ? "" : ": " + why));
  }
  // Vertices are welded by position (exactly equal coordinates): Assimp keeps STL's per-facet
  // copies apart because their normals differ, and a body needs only positions.
  TriangleMesh out;
  std::map<std::array<double, 3>, std::uint32_t> weld;
  for (unsigned m = 0; m < scene->mNumMeshes; ++m) {
    const aiMesh* mesh = scene->mMeshes[m];
    std::vector<std::uint32_t> index(mesh->mNumVertices);
    for (unsigned v = 0; v < mesh->mNumVertices; ++v) {
      const aiVector3D& a = mesh->mVertices[v];
      const std::array<double, 3> key{a.x, a.y, a.z};
      const auto [it, fresh] = weld.emplace(key, static_cast<std::uint32_t>(out.vertices.size()));
      if (fresh) out.vertices.emplace_back(key[0], key[1], key[2]);
      index[v] = it->second;
    }
    for (unsigned f = 0; f < mesh->mNumFaces; ++f) {
      const aiFace& face = mesh->mFaces[f];
      if (face.mNumIndices != 3) continue;  // points and lines are not surfaces
      const std::array<std::uint32_t, 3> t{index[face.mIndices[0]], index[face.mIndices[1]], index[face.mIndices[2]]};
      if (t[0] == t[1] || t[1] == t[2] || t[0] == t[2]) continue;  // degenerate after welding
      out.triangles.push_back(t);
      if (out.triangles.size() > limits::kMaxMeshTriangles) {
        throw MeshError("more than " + std::to_string(limits::kMaxMeshTriangles) + " triangles (simulator limit)");
      }
    }
  }
  if (out.triangles.empty()) throw MeshError("the mesh has no triangles");
  for (const Eigen::Vector3d& v : out.vertices) {
    if (!v.allFinite()) throw MeshError("a vertex coordinate is not a finite number");
    if (v.cwiseAbs().maxCoeff() > limits::kMaxRadius) {
      throw MeshError("a vertex is more than 1000 m from the body origin (simulator limit)");
    }
  }
  const Eigen::Vector3d extent = out.upper() - out.lower();
  if (extent.minCoeff() < limits::kMinBoxEdge) {
    throw MeshError("the mesh is flat (extent below 1e-6 m along an axis): a body needs a volume");
  }
  return out;
}

// What tells a file's content apart without reading it: which file (device, inode), its size,
// and its modification and change times to the nanosecond.
struct FileStamp {
  std::uint64_t device = 0, inode = 0;
  std::int64_t size = 0, mtime_ns = 0, ctime_ns = 0;
  bool operator==(const FileStamp&) const = default;
};

std::optional<FileStamp> stamp_of(const std::string& path) {
  struct stat st {};
  if (::stat(path.c_str(), &st) != 0) return std::nullopt;
  const auto ns = [](const timespec& t) { return std::int64_t{t.tv_sec} * 1'000'000'000 + t.tv_nsec; };
  return FileStamp{static_cast<std::uint64_t>(st.st_dev), static_cast<std::uint64_t>(st.st_ino),
                   static_cast<std::int64_t>(st.st_size), ns(st.st_mtim), ns(st.st_ctim)};
}

// File systems advance mtime and ctime in ticks of the kernel's coarse clock (milliseconds; some
// file systems by seconds), so a file rewritten within that long of its last change, at the same
// size, keeps its stamp. A stamp this recent is not trusted: the entry's content is compared.
bool recent(const FileStamp& st) {
  constexpr std::int64_t kRacyNs = 2'000'000'000;
  timespec now{};
  ::clock_gettime(CLOCK_REALTIME, &now);
  const std::int64_t now_ns = std::int64_t{now.tv_sec} * 1'000'000'000 + now.tv_nsec;
  return now_ns - std::max(st.mtime_ns, st.ctime_ns) < kRacyNs;
}

struct CachedMesh {
  FileStamp stamp;    // when read (taken before reading: a change during the read changes it)
  std::size_t hash;   // of the bytes read
  bool racy;          // the stamp was recent(): check the content at the next lookup
  std::shared_ptr<const TriangleMesh> mesh;
};

}  // namespace

TriangleMesh load_mesh(const std::string& path) {
  const std::string ext = mesh_ext(path);
  return parse_mesh(read_bounded(path), ext);
}

std::shared_ptr<const TriangleMesh> load_mesh_cached(const std::string& path) {
  static std::mutex mutex;
  static std::map<std::string, CachedMesh> cache;
  const std::string ext = mesh_ext(path);
  const std::optional<FileStamp> stamp = stamp_of(path);
  if (!stamp) return std::make_shared<const TriangleMesh>(load_mesh(path));  // throws its reason
  std::optional<CachedMesh> known;
  {
    const std::lock_guard<std::mutex> lock(mutex);
    const auto it = cache.find(path);
    if (it != cache.end()) {
      if (it->second.stamp == *stamp && !it->second.racy) return it->second.mesh;
      known = it->second;
    }
  }
  // Read outside the lock. The same bytes as last time keep the same mesh object.
  const std::string bytes = read_bounded(path);
  const std::size_t hash = std::hash<std::string_view>{}(bytes);
  std::shared_ptr<const TriangleMesh> mesh = known && known->hash == hash
                                                 ? known->mesh
                                                 : std::make_shared<const TriangleMesh>(parse_mesh(bytes, ext));
  const std::lock_guard<std::mutex> lock(mutex);
  cache.insert_or_assign(path, CachedMesh{*stamp, hash, recent(*stamp), mesh});
  return mesh;
}

}  // namespace bfsim
