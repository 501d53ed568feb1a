#pragma once
// What the pocl build of a user's kernel file needs to know from the front end's IR
// (model/frontend/sdk_frontend.hpp) besides the declarations: where each channel operation is
// (so a report names the function behind a ring's blocked operation, from the line the prelude's
// macros record), and which work-item functions and __local variables each kernel reaches (so a
// launch PoCL would run differently from golden is refused instead).
#include <map>
#include <set>
#include <string>
#include <vector>

#include "frontend/sdk_frontend.hpp"

namespace threefold {

struct PoclChannelSite {
  std::string file;  // the file's name, without its folder
  unsigned line = 0;
  std::string function;  // the function the call is in (a kernel or a helper)
  std::string channel;   // a channel's name (without an element) or a host pipe argument's
  bool read = false;     // read or non-blocking read; else a write
};

struct PoclKernelUse {
  std::set<std::string> work_item_functions;  // "get_global_id", ... reached from the kernel
  bool compute_id = false;                    // reaches get_compute_id()
  bool channels = false;                      // reaches a channel or pipe operation
  std::set<std::string> local_variables;      // __local variables declared in what it reaches
};

struct PoclProgramFacts {
  std::vector<PoclChannelSite> sites;
  std::map<std::string, PoclKernelUse> kernels;
  // The site of a ring's blocked operation: by line, channel and direction; nullptr if unknown.
  const PoclChannelSite* site(unsigned line, const std::string& channel, bool read) const;
};

PoclProgramFacts analyse_for_pocl(const model::SdkModule& module);

}  // namespace threefold
