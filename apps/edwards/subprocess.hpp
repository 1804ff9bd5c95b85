#pragma once
#include <string>
#include <vector>

namespace edwards::cli {

// Runs this same program with other arguments as child processes, so that independent stages
// (and sweep points) use both cores: HDF5 from Debian is not thread-safe, processes are.
struct child {
  std::vector<std::string> args;  // without the program name
  std::string log;                // stdout and stderr go here
  int pid = -1;
};

// Starts a child; throws std::runtime_error when it cannot.
void start(child& c);
// Waits for it; returns its exit code (128 + signal when killed).
int wait(child& c);
// Runs all, at most `parallel` at a time; returns the exit codes in order.
std::vector<int> run_all(std::vector<child>& children, int parallel);

}  // namespace edwards::cli
