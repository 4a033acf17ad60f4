// An MTL (Wavefront material library) reader of our own for untrusted files, so OBJ files never reach assimp.
// Read: `newmtl`, `Kd`, `Ks`, `Ke` (r [g b], g and b default to r), `Ns`, `d`/`Tr` (checked; transparency is not
// rendered) and `map_Kd` (a file name, no options). Every other statement is noted once per kind as ignored.
#pragma once

#include <optional>
#include <set>
#include <string>
#include <string_view>
#include <vector>

#include "core/color.h"

namespace ct {

/// One `newmtl` block. Defaults are the MTL ones assimp used: Kd 0.6, Ks 0, Ke 0, Ns 0.
struct MtlMaterial {
  std::string name;
  Color kd{0.6f, 0.6f, 0.6f};
  Color ks{0, 0, 0};
  Color ke{0, 0, 0};
  float ns = 0;
  std::optional<std::string> mapKd;  ///< as written, relative to the mesh's folder
};

struct MtlLibrary {
  std::vector<MtlMaterial> materials;  ///< in file order, names unique
  std::set<std::string> ignored;       ///< short phrases for the import's warning ("transparency (MTL d/Tr)", ...)
};

/// Parses a whole MTL file held in memory. Kd and Ks must lie in [0, 1], Ke be finite and >= 0, Ns finite and
/// >= 0, d and Tr in [0, 1]. Throws std::runtime_error "<where>:<line>: <reason>" for a malformed or out-of-range
/// value, a statement before the first `newmtl`, a `newmtl` without a name or a name defined twice.
MtlLibrary parseMtl(std::string_view data, const std::string& where);

}  // namespace ct
