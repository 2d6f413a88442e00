// tests/support/paper_formulas.hpp — reads data/paper_formulas.txt (the paper's 11 formulas)
// for tests, benchmarks and examples.
#pragma once

#include <fstream>
#include <stdexcept>
#include <string>
#include <vector>

namespace ltldiff::support {

struct paper_task {
  std::string name;
  int agents = 0;
  std::vector<std::string> propositions;  // text of p1, p2, ...
  std::string formula;                    // over atoms p1, p2, ...
};

inline std::vector<paper_task> read_paper_formulas(const std::string& path) {
  std::ifstream in(path);
  if (!in) throw std::runtime_error("cannot open " + path);
  std::vector<paper_task> tasks;
  std::string line;
  for (int no = 1; std::getline(in, line); ++no) {
    if (line.empty() || line[0] == '#') continue;
    if (line[0] == '[') {
      tasks.emplace_back().name = line.substr(1, line.find(']') - 1);
      continue;
    }
    const auto eq = line.find(" = ");
    if (eq == std::string::npos || tasks.empty())
      throw std::runtime_error(path + ":" + std::to_string(no) + ": expected 'key = value'");
    const std::string key = line.substr(0, eq), value = line.substr(eq + 3);
    if (key == "agents")
      tasks.back().agents = std::stoi(value);
    else if (key == "formula")
      tasks.back().formula = value;
    else if (key == std::string("p").append(std::to_string(tasks.back().propositions.size() + 1)))
      tasks.back().propositions.push_back(value);
    else
      throw std::runtime_error(path + ":" + std::to_string(no) + ": unexpected key " + key);
  }
  return tasks;
}

// The atom names p1..pn of a task.
inline std::vector<std::string> atom_names(const paper_task& t) {
  std::vector<std::string> names;
  for (std::size_t i = 1; i <= t.propositions.size(); ++i)
    names.push_back(std::string("p").append(std::to_string(i)));
  return names;
}

}  // namespace ltldiff::support
