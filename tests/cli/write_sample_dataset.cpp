// ltldiff_write_sample_dataset DIR TASK SEED...: a small demonstration dataset for the CLI tests
// (the task's scripted solution for each seed, recorded; tests/support/sample_dataset.hpp).
#include <cstdint>
#include <exception>
#include <iostream>
#include <string>
#include <vector>

#include "ltldiff/arm/tasks.hpp"
#include "sample_dataset.hpp"

int main(int argc, char** argv) {
  if (argc < 4) {
    std::cerr << "usage: ltldiff_write_sample_dataset DIR TASK SEED...\n";
    return 2;
  }
  try {
    std::vector<std::uint64_t> seeds;
    for (int k = 3; k < argc; ++k) seeds.push_back(std::stoull(argv[k]));
    (void)ltldiff::arm::test::write_sample_dataset(argv[1], ltldiff::arm::find_task(argv[2]),
                                                   seeds);
  } catch (const std::exception& e) {
    std::cerr << "ltldiff_write_sample_dataset: " << e.what() << '\n';
    return 2;
  }
  return 0;
}
