// Mesh writers: binary STL, binary little-endian PLY with normals, Wavefront OBJ with normals.
// Each writes to a temporary file beside the target and renames it into place.
#pragma once

#include <lucent/core/result.h>
#include <lucent/surface/mesh.h>

#include <filesystem>
#include <optional>

namespace lucent::surface {

enum class MeshFormat { Stl, Ply, Obj };

// From the extension (case-insensitive .stl, .ply, .obj); nullopt otherwise.
std::optional<MeshFormat> meshFormatFromPath(const std::filesystem::path& path);

Result<void> writeStl(const Mesh& mesh, const std::filesystem::path& path);
Result<void> writePly(const Mesh& mesh, const std::filesystem::path& path);
Result<void> writeObj(const Mesh& mesh, const std::filesystem::path& path);
// Picks the writer from the extension; InvalidArgument for an unknown one or an empty mesh.
Result<void> writeMesh(const Mesh& mesh, const std::filesystem::path& path);

}  // namespace lucent::surface
