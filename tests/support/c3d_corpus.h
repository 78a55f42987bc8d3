// The shared recordings, for tests that run over all of them.
#pragma once

#include <string>
#include <vector>

namespace gapfill::testing {

// Paths of every .c3d in ../shared/data's formats/, fullbody/ and text/, sorted; empty on a bare clone.
std::vector<std::string> CorpusC3dFiles();

// Paths of every recording (.c3d, .csv, .tsv, .trc) in the same folders, sorted; empty on a bare clone.
std::vector<std::string> CorpusRecordings();

}  // namespace gapfill::testing
