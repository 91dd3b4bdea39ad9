#pragma once
/// Triangle meshes through assimp, for the robot's visual meshes. Only the formats the project
/// ships are accepted, sizes are capped, and every vertex must be finite.

#include <Eigen/Core>

#include <cstdint>
#include <string>
#include <vector>

namespace catchsim {

struct Mesh {
  std::vector<Eigen::Vector3f> vertices;
  std::vector<Eigen::Vector3f> normals;  ///< one per vertex
  std::vector<std::uint32_t> indices;    ///< three per triangle
};

struct MeshLimits {
  std::uint64_t max_file_bytes = 32ull << 20;
  std::size_t max_triangles = 1u << 20;
};

/// Loads an OBJ or STL file. Throws InputError naming the file and the problem.
Mesh load_mesh(const std::string& path, const MeshLimits& limits = {});

}  // namespace catchsim
