#include "files.h"

#include <algorithm>
#include <stdexcept>
#include <system_error>

namespace spatialcot::studio {

namespace fs = std::filesystem;

DataFolders::DataFolders(const std::vector<std::string>& dirs) {
  for (const std::string& d : dirs) {
    std::error_code ec;
    const fs::path c = fs::canonical(d, ec);
    if (ec || !fs::is_directory(c)) {
      throw std::invalid_argument("studio: data folder " + d + " does not exist");
    }
    if (std::find(roots_.begin(), roots_.end(), c) == roots_.end()) roots_.push_back(c);
  }
}

bool DataFolders::Inside(const fs::path& canonical) const {
  for (const fs::path& root : roots_) {
    const auto [r, c] = std::mismatch(root.begin(), root.end(), canonical.begin(), canonical.end());
    if (r == root.end()) return true;
  }
  return false;
}

Reply DataFolders::Resolve(const std::string& path, fs::path* out) const {
  if (path.empty()) return Reply::Error(400, "invalid_argument", "field 'path' is empty");
  if (path.find('\0') != std::string::npos) {
    return Reply::Error(400, "invalid_argument", "field 'path' holds a NUL byte");
  }
  std::vector<fs::path> candidates;
  const fs::path p(path);
  if (p.is_absolute()) {
    candidates.push_back(p);
  } else {
    for (const fs::path& root : roots_) candidates.push_back(root / p);
  }
  bool outside = false;
  for (const fs::path& candidate : candidates) {
    std::error_code ec;
    // weakly_canonical resolves "..", "." and links of the part that exists.
    const fs::path c = fs::weakly_canonical(candidate, ec);
    if (ec) continue;
    if (!Inside(c)) {
      outside = true;
      continue;
    }
    if (fs::is_regular_file(c, ec)) {
      *out = c;
      return Reply::Ok(Json::object());
    }
  }
  if (outside) {
    return Reply::Error(403, "permission_denied",
                        "path " + path + " is outside the studio's data folders (--data)");
  }
  return Reply::Error(404, "not_found", "no file " + path + " in the studio's data folders");
}

std::vector<std::pair<fs::path, uintmax_t>> DataFolders::List(const std::string& ending,
                                                               size_t limit) const {
  std::vector<std::pair<fs::path, uintmax_t>> files;
  for (const fs::path& root : roots_) {
    std::error_code ec;
    for (auto it = fs::recursive_directory_iterator(root, fs::directory_options::skip_permission_denied, ec);
         !ec && it != fs::recursive_directory_iterator(); it.increment(ec)) {
      if (!it->is_regular_file(ec)) continue;
      const std::string name = it->path().filename().string();
      if (name.size() < ending.size() || name.compare(name.size() - ending.size(), ending.size(), ending) != 0) {
        continue;
      }
      files.emplace_back(it->path(), it->file_size(ec));
      if (files.size() >= limit) break;
    }
  }
  std::sort(files.begin(), files.end());
  return files;
}

}  // namespace spatialcot::studio
