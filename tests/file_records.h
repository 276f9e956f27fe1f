// Reading files back in tests: whole contents, and Triangle-style records (whitespace-separated tokens per line,
// '#' comments and blank lines dropped).
#pragma once
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

namespace gdmr::testing_files {

inline std::string slurp(const std::string& p) {
  std::ifstream f(p, std::ios::binary);
  std::stringstream ss;
  ss << f.rdbuf();
  return ss.str();
}

inline std::vector<std::vector<std::string>> records(const std::string& p) {
  std::vector<std::vector<std::string>> out;
  std::istringstream in(slurp(p));
  std::string line;
  while (std::getline(in, line)) {
    line = line.substr(0, line.find('#'));
    std::istringstream ls(line);
    std::vector<std::string> r;
    for (std::string tok; ls >> tok;) r.push_back(tok);
    if (!r.empty()) out.push_back(r);
  }
  return out;
}

}  // namespace gdmr::testing_files
