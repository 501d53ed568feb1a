// The Intel branch of the portability header gives the SDK's own syntax, so that a user with a
// board can compile the unmodified kernel files with aoc; and the result is well-formed OpenCL
// (clang against a stub of the SDK's builtins).
#include <gtest/gtest.h>

#include <array>
#include <cstdio>
#include <memory>
#include <regex>

#include "support/test_files.hpp"

namespace threefold {
namespace {

struct Command {
  int status;
  std::string output;
};

Command run(const std::string& command) {
  std::unique_ptr<FILE, int (*)(FILE*)> pipe(popen((command + " 2>&1").c_str(), "r"), pclose);
  std::string output;
  std::array<char, 4096> buffer;
  size_t n;
  while ((n = fread(buffer.data(), 1, buffer.size(), pipe.get())) > 0)
    output.append(buffer.data(), n);
  const int status = pclose(pipe.release());
  return {status, output};
}

std::string preprocess_intel(const std::string& design) {
  const auto kernels = test::source_dir() / "kernels";
  const auto result =
      run(std::string(THREEFOLD_CLANG) +
          " -x cl -cl-std=CL2.0 -cl-no-stdinc -E -P -DTHREEFOLD_TARGET_INTEL -I" +
          kernels.string() + " " + (kernels / "stereo" / (design + ".cl")).string());
  EXPECT_EQ(result.status, 0) << result.output;
  return result.output;
}

void expect_well_formed(const std::string& design, const std::string& text) {
  const auto path = test::write_file(design + ".intel.cl", text);
  const auto stub = test::source_dir() / "tests" / "support" / "intel_sdk_stub.h";
  const auto result = run(std::string(THREEFOLD_CLANG) +
                          " -x cl -cl-std=CL2.0 -fsyntax-only -Xclang -finclude-default-header "
                          "-Wno-unknown-attributes -Wno-ignored-attributes -include " +
                          stub.string() + " " + path.string());
  EXPECT_EQ(result.status, 0) << design << ":\n" << result.output;
}

TEST(IntelBranch, ChannelsUseTheSdkSyntax) {
  const std::string text = preprocess_intel("channels");
  EXPECT_NE(text.find("#pragma OPENCL EXTENSION cl_intel_channels : enable"), std::string::npos);
  EXPECT_TRUE(
      std::regex_search(text, std::regex(R"(channel int4 ca2p __attribute__\(\(depth\(16\)\)\);)")))
      << text.substr(0, 600);
  EXPECT_NE(text.find("write_channel_intel(ca2p, tx)"), std::string::npos);
  EXPECT_NE(text.find("read_channel_intel(ca2p)"), std::string::npos);
  EXPECT_NE(text.find("#pragma unroll 320"), std::string::npos);
  // Nothing of the other builds leaks into the Intel text.
  EXPECT_EQ(text.find("tf_ring"), std::string::npos);
  EXPECT_EQ(text.find("tf_channels"), std::string::npos);
  EXPECT_TRUE(std::regex_search(text, std::regex(R"(short rpol\[2 \* \(320 \* 240\)\];)")))
      << "pixel memories are private on-chip arrays inside the kernel";
  expect_well_formed("channels", text);
}

TEST(IntelBranch, HostPipesUseTheSdkSyntax) {
  const std::string text = preprocess_intel("hostpipes");
  EXPECT_NE(
      text.find("__attribute__((intel_host_accessible, blocking)) __read_only pipe int4 host_in"),
      std::string::npos);
  EXPECT_NE(
      text.find(
          "__attribute__((intel_host_accessible, blocking)) __write_only pipe int4 device_out"),
      std::string::npos);
  EXPECT_NE(text.find("read_pipe(host_in, &indata)"), std::string::npos);
  EXPECT_NE(text.find("write_pipe(ch_out, &od)"), std::string::npos);
  expect_well_formed("hostpipes", text);
}

TEST(IntelBranch, BufferDesignsAreWellFormed) {
  for (const char* design : {"simple", "combined"}) {
    const std::string text = preprocess_intel(design);
    EXPECT_NE(text.find("#pragma unroll 320"), std::string::npos) << design;
    EXPECT_EQ(text.find("__global int rpol"), std::string::npos)
        << design << ": no program-scope arrays for aoc";
    expect_well_formed(design, text);
  }
}

}  // namespace
}  // namespace threefold
