#pragma once
// The recordings the design tests run on, with the options each needs.
#include <string>

#include "stereo/stereo_recording.hpp"
#include "support/test_files.hpp"

namespace threefold::test {

struct NamedRecording {
  std::string name;
  StereoRecording recording;
};

// "scene" (the bundled simulated scene), "nstlogo" or "moving_persons". Calls GTEST_SKIP-able
// failures through the returned flag: false when the shared streams are missing.
bool load_named_recording(const std::string& name, StereoRecording& out);

}  // namespace threefold::test
