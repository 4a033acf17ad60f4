// Line iteration for the text readers of our own (OBJ, MTL).
#pragma once

#include <cstddef>
#include <string_view>

namespace ct {

/// Calls f(line, lineNo) for each line of `data` (numbered from 1; "\n" or "\r\n" endings removed).
template <class F>
void forEachLine(std::string_view data, F&& f) {
  size_t pos = 0;
  for (size_t lineNo = 1; pos < data.size(); ++lineNo) {
    size_t eol = data.find('\n', pos);
    if (eol == std::string_view::npos) eol = data.size();
    std::string_view line = data.substr(pos, eol - pos);
    pos = eol + 1;
    if (!line.empty() && line.back() == '\r') line.remove_suffix(1);
    f(line, lineNo);
  }
}

}  // namespace ct
