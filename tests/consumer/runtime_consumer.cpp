// The installed runtime: a durable write read back, and the job pool's results by index.
#include <terra/runtime/durable.hpp>
#include <terra/runtime/jobs.hpp>

#include <cstdio>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

int main(int argc, char** argv) {
  if (argc < 2) return 2;
  const std::string path = argv[1];
  std::vector<unsigned long> squares(100, 0);
  terra::runtime::for_each_parallel(squares.size(), 4, [&](std::size_t i) { squares[i] = i * i; });
  std::string text;
  for (unsigned long v : squares) text += std::to_string(v) + "\n";
  terra::runtime::write_durably(path, text);
  std::ifstream in(path);
  std::stringstream back;
  back << in.rdbuf();
  if (back.str() != text) return 1;
  std::printf("runtime consumer: %zu jobs, %zu bytes written durably\n", squares.size(), text.size());
  return 0;
}
