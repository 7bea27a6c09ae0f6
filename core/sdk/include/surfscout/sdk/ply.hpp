#pragma once
// PLY files of surface points: what surface models save and what
// `surfscout eval` reads, ours and other systems' (Open3D, CloudCompare,
// MeshLab, voxblox exports).
//
// Written: binary little-endian, one `vertex` element with float properties
// x y z nx ny nz confidence (metres, W; unit normals; confidence in [0, 1]).
// Read: `binary_little_endian` or `ascii` 1.0, the `vertex` element's x y z
// (any numeric type), nx ny nz and confidence when present; other properties
// and elements (faces, colours) are skipped. Thread safety: none needed, no
// shared state.

#include <cstdint>
#include <filesystem>
#include <stdexcept>
#include <vector>

#include "surfscout/sdk/errors.hpp"
#include "surfscout/sdk/interfaces/surface_model.hpp"
#include "surfscout/sdk/types.hpp"

namespace surfscout {

/// A malformed or unsupported file; the message names the file and the rule.
class PlyError : public InputError {
 public:
  explicit PlyError(const std::string& message) : InputError("PLY error", message) {}
};

/// Writes `points` to `file` atomically (writeFileAtomically: a reader never
/// sees a half-written file, a planted link is replaced, not followed).
/// Throws FileWriteError when the file cannot be written.
void writeSurfacePly(const std::filesystem::path& file, const std::vector<SurfacePoint>& points);

/// Reads the vertices of `file`. A file without normals gives NaN normals, one
/// without a `confidence` property NaN confidences, so that a caller cannot
/// mistake "not stored" for a value. Throws PlyError naming the file and the
/// violated rule (not a PLY file, unsupported format, no x/y/z, truncated data,
/// unparsable number, counts the data cannot hold, a file over a third of the
/// memory budget or a stream over kMaxStreamBytes).
std::vector<SurfacePoint> readSurfacePly(const std::filesystem::path& file);

/// Checks a PLY file's header against its size without reading its data: for
/// a reader that allocates by the header's counts (Assimp, for a scene's
/// mesh). Throws PlyError when the counts need more bytes than the file has.
void checkPlyCounts(const std::filesystem::path& file);

/// 8-bit RGB colour per mesh vertex.
struct Rgb {
  std::uint8_t red = 0;
  std::uint8_t green = 0;
  std::uint8_t blue = 0;
};

/// Writes a triangle mesh with one colour per vertex (`colors.size()` must
/// equal `mesh.vertices.size()`) as binary little-endian PLY: vertex float
/// x y z, uchar red green blue; face list uchar int vertex_indices. Atomic like
/// writeSurfacePly. Throws PlyError on a size mismatch or a write failure.
void writeMeshPly(const std::filesystem::path& file, const TriangleMesh& mesh,
                  const std::vector<Rgb>& colors);

}  // namespace surfscout
