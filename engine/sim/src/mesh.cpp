#include "catchsim/sim/mesh.hpp"

#include "catchsim/robot/types.hpp"

#include <assimp/Importer.hpp>
#include <assimp/postprocess.h>
#include <assimp/scene.h>

#include <algorithm>
#include <cctype>
#include <cmath>
#include <filesystem>

namespace catchsim {

Mesh load_mesh(const std::string& path, const MeshLimits& limits) {
  namespace fs = std::filesystem;
  std::error_code ec;
  if (!fs::is_regular_file(path, ec)) throw InputError(path + ": mesh file not found");
  const std::uintmax_t bytes = fs::file_size(path, ec);
  if (ec) throw InputError(path + ": cannot read mesh file size");
  if (bytes > limits.max_file_bytes)
    throw InputError(path + ": mesh file is " + std::to_string(bytes) + " bytes, over the cap of " +
                     std::to_string(limits.max_file_bytes));
  std::string ext = fs::path(path).extension().string();
  std::transform(ext.begin(), ext.end(), ext.begin(), [](unsigned char c) { return std::tolower(c); });
  // assimp's importers have a history of fuzzing crashes: accept only what the project ships.
  // Not COLLADA: fuzzing found inputs that crash assimp 5.2's importer for it (tests/fuzz/regressions/fuzz_mesh).
  if (ext != ".obj" && ext != ".stl")
    throw InputError(path + ": unsupported mesh format '" + ext + "' (supported: .obj, .stl)");

  Assimp::Importer importer;
  const aiScene* scene = importer.ReadFile(
      path, aiProcess_Triangulate | aiProcess_JoinIdenticalVertices | aiProcess_GenSmoothNormals |
                aiProcess_ValidateDataStructure | aiProcess_FindInvalidData | aiProcess_PreTransformVertices);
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
