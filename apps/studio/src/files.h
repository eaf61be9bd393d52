// The folders the studio may read (StudioOptions::data_dirs): every path a request names is
// resolved against them, and one that leads outside them (.., symbolic links, absolute paths
// elsewhere) is refused.
#pragma once

#include <filesystem>
#include <string>
#include <vector>

#include "reply.h"

namespace spatialcot::studio {

class DataFolders {
 public:
  /// Throws std::invalid_argument for a folder that does not exist.
  explicit DataFolders(const std::vector<std::string>& dirs);

  /// The canonical path of an existing file under a data folder. `path` is absolute, or relative
  /// to the first folder holding it. 403 when it resolves outside every folder, 404 when no such
  /// file exists inside them. On success `*out` is set and the reply is OK.
  Reply Resolve(const std::string& path, std::filesystem::path* out) const;
  /// Files under the folders whose names end in `ending`, at most `limit`, sorted.
  std::vector<std::pair<std::filesystem::path, uintmax_t>> List(const std::string& ending,
                                                                 size_t limit) const;
  const std::vector<std::filesystem::path>& roots() const { return roots_; }

 private:
  bool Inside(const std::filesystem::path& canonical) const;
  std::vector<std::filesystem::path> roots_;
};

}  // namespace spatialcot::studio
