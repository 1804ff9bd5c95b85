#pragma once
#include <cstddef>
#include <string>
#include <vector>

#include "child_schedule.hpp"  // not_run, and the order run_all starts children in

namespace edwards::cli {

// Runs this same program with other arguments as child processes, so that independent stages
// (and sweep points) use both cores: HDF5 from Debian is not thread-safe, processes are.
struct child {
  std::vector<std::string> args;  // without the program name
  std::string log;                // stdout and stderr go here
  // Children of the same run_all (earlier indices) that must have ended with exit 0 first: the
  // ones that write this child's input. If one failed, this child is not run (exit code not_run).
  std::vector<std::size_t> after = {};
  int pid = -1;
};

// Starts a child; throws std::runtime_error when it cannot.
void start(child& c);
// Waits for it; returns its exit code (128 + signal when killed).
int wait(child& c);
// Runs all, at most `parallel` at a time, each as soon as a slot is free and its `after` children
// have ended (the first such in index order: schedule_children); returns the exit codes in order.
std::vector<int> run_all(std::vector<child>& children, int parallel);

}  // namespace edwards::cli
