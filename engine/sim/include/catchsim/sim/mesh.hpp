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
  /// OBJ faces are polygons, and assimp's triangulation of one of n vertices takes about n^2
  /// steps: 150 faces of 32,767 vertices (28 MB) once took 7 minutes. Each face is bounded, and
  /// so is the sum of n^2 over the file (about a second of work; a mesh of triangles uses 9 per face).
  std::size_t max_face_vertices = 1024;
  std::uint64_t max_triangulation_work = 1ull << 28;
};

/// Loads an OBJ or STL file. Throws InputError naming the file and the problem.
Mesh load_mesh(const std::string& path, const MeshLimits& limits = {});

}  // namespace catchsim
