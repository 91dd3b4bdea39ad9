#include "catchsim/sim/mesh.hpp"

#include "catchsim/core/fields.hpp"
#include "catchsim/robot/types.hpp"

#include <assimp/Importer.hpp>
#include <assimp/postprocess.h>
#include <assimp/scene.h>

#include <algorithm>
#include <cctype>
#include <cmath>
#include <filesystem>

namespace catchsim {

namespace {

/// Refuses an OBJ whose polygons would take assimp's triangulation unbounded time (MeshLimits).
void check_obj_faces(const std::string& bytes, const std::string& path, const MeshLimits& limits) {
  // A backslash before the newline continues the statement, as assimp reads it.
  auto continued = [&](std::size_t start, std::size_t end) {
    std::size_t k = end;
    if (k > start && bytes[k - 1] == '\r') --k;
    return end < bytes.size() && k > start && bytes[k - 1] == '\\';
  };
  std::uint64_t work = 0;
  std::size_t line_no = 1;
  for (std::size_t pos = 0; pos < bytes.size();) {
    const std::size_t first_line = line_no;
    std::size_t end = std::min(bytes.find('\n', pos), bytes.size());
    while (continued(pos, end)) {
      end = std::min(bytes.find('\n', end + 1), bytes.size());
      ++line_no;
    }
    std::size_t i = pos;
    while (i < end && (bytes[i] == ' ' || bytes[i] == '\t')) ++i;
    if (i + 1 < end && bytes[i] == 'f' && (bytes[i + 1] == ' ' || bytes[i + 1] == '\t')) {
      std::uint64_t n = 0;
      bool in_word = false;
      for (std::size_t k = i + 1; k < end; ++k) {
        const char c = bytes[k];
        const bool space = c == ' ' || c == '\t' || c == '\r' || c == '\n' || c == '\\';
        if (!space && !in_word) ++n;
        in_word = !space;
      }
      if (n > limits.max_face_vertices)
        throw InputError(path + ":" + std::to_string(first_line) + ": a face of " + std::to_string(n) +
                         " vertices, over the limit of " + std::to_string(limits.max_face_vertices) +
                         " (triangulating a face takes time growing with the square of its vertices)");
      work += n * n;
      if (work > limits.max_triangulation_work)
        throw InputError(path + ":" + std::to_string(first_line) + ": the faces so far would take " +
                         std::to_string(work) + " steps to triangulate (the sum of each face's vertices squared), "
                         "over the limit of " + std::to_string(limits.max_triangulation_work));
    }
    pos = end + 1;
    ++line_no;
  }
}

/// Turns every `mtllib` of an OBJ into `#tllib` (a statement at a line's start into a comment),
/// lines and offsets kept: catchsim reads geometry only, and assimp 5.2 crashed resolving a material
/// library from memory on fuzzed files, the keyword also after bytes its parser skips
/// (tests/fuzz/regressions/fuzz_mesh/obj_mtllib_*).
void drop_material_libraries(std::string& bytes) {
  for (std::size_t at = bytes.find("mtllib"); at != std::string::npos; at = bytes.find("mtllib", at + 1))
    bytes[at] = '#';
}

}  // namespace

Mesh load_mesh(const std::string& path, const MeshLimits& limits) {
  namespace fs = std::filesystem;
  std::string ext = fs::path(path).extension().string();
  std::transform(ext.begin(), ext.end(), ext.begin(), [](unsigned char c) { return std::tolower(c); });
  // assimp's importers have a history of fuzzing crashes: accept only what the project ships.
  // Not COLLADA: fuzzing found inputs that crash assimp 5.2's importer for it (tests/fuzz/regressions/fuzz_mesh).
  if (ext != ".obj" && ext != ".stl")
    throw InputError(path + ": unsupported mesh format '" + ext + "' (supported: .obj, .stl)");
  std::error_code ec;
  if (!fs::exists(path, ec)) throw InputError(path + ": mesh file not found");
  // Read here, through the one opener (regular files only, the cap before a byte is read), and
  // handed to assimp from memory: what is checked is what is loaded.
  std::string bytes = fields::read_file(path, "mesh file", limits.max_file_bytes);
  if (bytes.empty()) throw InputError(path + ": cannot load mesh: the file is empty");
  if (ext == ".obj") {
    check_obj_faces(bytes, path, limits);
    drop_material_libraries(bytes);
  }

  Assimp::Importer importer;
  const aiScene* scene = importer.ReadFileFromMemory(
      bytes.data(), bytes.size(),
      aiProcess_Triangulate | aiProcess_JoinIdenticalVertices | aiProcess_GenSmoothNormals |
          aiProcess_ValidateDataStructure | aiProcess_FindInvalidData | aiProcess_PreTransformVertices,
      ext.c_str() + 1);
  if (scene == nullptr || (scene->mFlags & AI_SCENE_FLAGS_INCOMPLETE) != 0 || scene->mNumMeshes == 0)
    throw InputError(path + ": cannot load mesh: " + importer.GetErrorString() +
                     (std::string(importer.GetErrorString()).find("No meshes remaining") != std::string::npos
                          ? " (every mesh was invalid: non-finite vertices or degenerate faces)"
                          : ""));

  Mesh out;
  for (unsigned m = 0; m < scene->mNumMeshes; ++m) {
    const aiMesh* mesh = scene->mMeshes[m];
    const auto base = static_cast<std::uint32_t>(out.vertices.size());
    for (unsigned v = 0; v < mesh->mNumVertices; ++v) {
      const aiVector3D& p = mesh->mVertices[v];
      if (!std::isfinite(p.x) || !std::isfinite(p.y) || !std::isfinite(p.z))
        throw InputError(path + ": vertex " + std::to_string(v) + " of mesh " + std::to_string(m) +
                         " is not finite");
      out.vertices.emplace_back(p.x, p.y, p.z);
      const aiVector3D n = mesh->HasNormals() ? mesh->mNormals[v] : aiVector3D(0, 0, 1);
      out.normals.emplace_back(n.x, n.y, n.z);
    }
    for (unsigned f = 0; f < mesh->mNumFaces; ++f) {
      const aiFace& face = mesh->mFaces[f];
      if (face.mNumIndices != 3) continue;  // points and lines left by triangulation
      for (unsigned k = 0; k < 3; ++k) out.indices.push_back(base + face.mIndices[k]);
    }
    if (out.indices.size() / 3 > limits.max_triangles)
      throw InputError(path + ": more than " + std::to_string(limits.max_triangles) + " triangles");
  }
  if (out.indices.empty()) throw InputError(path + ": mesh has no triangles");
  return out;
}

}  // namespace catchsim
