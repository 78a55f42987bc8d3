#include "c3d_corpus.h"

#include <algorithm>
#include <cctype>
#include <filesystem>

#include "test_data.h"

namespace gapfill::testing {

namespace {

std::vector<std::string> FilesEndingIn(const std::vector<std::string>& extensions) {
  std::vector<std::string> files;
  const auto dir = SharedDataDir();
  if (!dir) return files;
  for (const char* sub : {"formats", "fullbody", "text"}) {
    const std::filesystem::path folder = std::filesystem::path(*dir) / sub;
    if (!std::filesystem::is_directory(folder)) continue;
    for (const auto& e : std::filesystem::directory_iterator(folder)) {
      std::string ext = e.path().extension().string();
      for (char& c : ext) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
      if (std::find(extensions.begin(), extensions.end(), ext) != extensions.end()) files.push_back(e.path().string());
    }
  }
  std::sort(files.begin(), files.end());
  return files;
}

}  // namespace

std::vector<std::string> CorpusC3dFiles() { return FilesEndingIn({".c3d"}); }

std::vector<std::string> CorpusRecordings() { return FilesEndingIn({".c3d", ".csv", ".tsv", ".trc"}); }

}  // namespace gapfill::testing
