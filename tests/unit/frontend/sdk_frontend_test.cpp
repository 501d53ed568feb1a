// The SDK front end on our own kernels in the SDK's syntax: what it reads from each construct,
// and the static channel checks after compute-unit replication and unrolling.
#include <fmt/format.h>
#include <gtest/gtest.h>
#include <llvm/IR/Module.h>

#include <algorithm>

#include "estimator/channel_graph.hpp"
#include "estimator/design_estimate.hpp"
#include "frontend/sdk_frontend.hpp"
#include "frontend/sdk_hls.hpp"
#include "support/test_files.hpp"

namespace threefold::model {
namespace {

std::filesystem::path sdk_kernel(const char* name) {
  return threefold::test::source_dir() / "tests" / "kernels" / "sdk" / name;
}

SdkModule compile(const char* name, std::map<std::string, std::string> defines = {}) {
  return compile_sdk_source({sdk_kernel(name), std::move(defines), {}, {}});
}

std::vector<std::string> uses_of(const ChannelGraph& graph, const std::string& kernel) {
  std::vector<std::string> found;
  for (const ChannelUse& u : graph.uses)
    if (u.kernel == kernel) found.push_back(u.operation + " " + u.channel);
  return found;
}

TEST(SdkFrontend, ReadsEveryKernelAttribute) {
  const SdkModule m = compile("dialect.cl");
  const SdkProgram& p = m.program;
  ASSERT_EQ(p.kernels.size(), 7u);
  const KernelInfo* stage = p.kernel("stage");
  ASSERT_NE(stage, nullptr);
  EXPECT_TRUE(stage->autorun);
  EXPECT_EQ(stage->max_global_work_dim, 0);
  EXPECT_TRUE(p.kernel("vector_source")->task);  // __attribute((task)), one underscore
  const KernelInfo* scale = p.kernel("scale");
  EXPECT_FALSE(scale->single_work_item());
  EXPECT_EQ(scale->simd_work_items, 4);
  ASSERT_TRUE(scale->reqd_work_group_size);
  EXPECT_EQ(*scale->reqd_work_group_size, (std::vector<uint64_t>{64, 1, 1}));
  const KernelInfo* loopback = p.kernel("loopback");
  ASSERT_EQ(loopback->params.size(), 3u);
  EXPECT_EQ(loopback->params[0].kind, KernelParam::Kind::pipe);
  EXPECT_TRUE(loopback->params[0].host_pipe);
  EXPECT_TRUE(loopback->params[0].read_only_pipe);
  EXPECT_FALSE(loopback->params[1].read_only_pipe);
  EXPECT_EQ(loopback->params[0].pointee_bytes, 16u);
  EXPECT_EQ(loopback->params[2].kind, KernelParam::Kind::scalar);
  EXPECT_EQ(p.kernel("poller")->params[0].kind, KernelParam::Kind::global_pointer);
  EXPECT_EQ(p.kernel("poller")->params[0].pointee_bytes, 4u);
}

TEST(SdkFrontend, ReadsChannelsWithTheirPayloadsDepthsAndIo) {
  const SdkModule m = compile("dialect.cl");
  const SdkProgram& p = m.program;
  ASSERT_EQ(p.channels.size(), 5u);
  EXPECT_EQ(p.channel("samples")->payload_bytes, 8u);  // a struct payload
  EXPECT_EQ(p.channel("samples")->depth, 4);
  EXPECT_EQ(p.channel("vectors")->payload_bytes, 16u);  // float4
  EXPECT_EQ(p.channel("vectors")->depth, 0);            // no depth given
  EXPECT_EQ(p.channel("wide")->payload_bytes, 32u);     // int8
  EXPECT_EQ(p.channel("sensor_in")->io, "sensor0");
  EXPECT_EQ(p.channel("polled")->extents, (std::vector<uint64_t>{2}));
  EXPECT_EQ(p.channel("polled")->element_name(1), "polled[1]");
  EXPECT_EQ(p.channel("polled")->location.line, 14u);
}

TEST(SdkFrontend, ReadsLoopPragmasAndMemoryAttributes) {
  const SdkModule m = compile("dialect.cl");
  const SdkProgram& p = m.program;
  std::vector<std::string> pragmas;
  for (const LoopPragma& l : p.loop_pragmas)
    pragmas.push_back(fmt::format("{}@{}={}", l.name, l.location.line, l.value.value_or(-1)));
  EXPECT_EQ(pragmas, (std::vector<std::string>{"ii@38=2", "ivdep@49=-1"}));
  const auto banked =
      std::find_if(p.memories.begin(), p.memories.end(),
                   [](const MemoryAttributes& a) { return a.variable == "banked"; });
  ASSERT_NE(banked, p.memories.end());
  EXPECT_EQ(banked->attributes.at("numbanks"), (std::vector<int64_t>{4}));
  EXPECT_EQ(banked->attributes.at("bankwidth"), (std::vector<int64_t>{4}));
}

TEST(SdkFrontend, ChecksEveryOperationOfTheDialect) {
  SdkModule m = compile("dialect.cl");
  prepare_for_hls(m);
  const ChannelGraph graph = check_channels(*m.module, m.program);
  EXPECT_FALSE(graph.has_errors());
  EXPECT_EQ(uses_of(graph, "poller"),
            (std::vector<std::string>{"non-blocking read polled[0]", "read vectors", "read wide",
                                      "read samples"}));
  EXPECT_EQ(uses_of(graph, "feeder"),
            (std::vector<std::string>{"non-blocking write polled[0]", "write polled[1]"}));
  EXPECT_EQ(uses_of(graph, "loopback"),
            (std::vector<std::string>{"read from_host", "write to_host"}));
}

TEST(SdkFrontend, ReplicatesComputeUnitsWithTheirOwnChannel) {
  SdkModule m = compile("compute_units.cl");
  prepare_for_hls(m);
  const ChannelGraph graph = check_channels(*m.module, m.program);
  EXPECT_FALSE(graph.has_errors());
  EXPECT_EQ(uses_of(graph, "producer"),
            (std::vector<std::string>{"write work[0]", "write work[1]", "write work[2]",
                                      "write work[3]"}));
  for (int c = 0; c < 4; ++c)
    EXPECT_EQ(uses_of(graph, fmt::format("consumer[{}]", c)),
              (std::vector<std::string>{fmt::format("read work[{}]", c)}));
  EXPECT_TRUE(m.module->getFunction("consumer.cu3"));
  EXPECT_FALSE(m.module->getFunction("consumer"));
}

TEST(SdkFrontend, RefusesAChannelWithTwoWritersNamingBothLines) {
  SdkModule m = compile("two_writers.cl");
  prepare_for_hls(m);
  const ChannelGraph graph = check_channels(*m.module, m.program);
  ASSERT_TRUE(graph.has_errors());
  ASSERT_EQ(graph.findings.size(), 1u);
  EXPECT_EQ(graph.findings[0].message,
            "channel shared_link (declared at two_writers.cl:4) is written by 2 kernels: "
            "first_writer at two_writers.cl:8; second_writer at "
            "two_writers.cl:13; a channel needs exactly one writer kernel");
}

TEST(SdkFrontend, RefusesAChannelIndexUnknownAtCompileTime) {
  SdkModule m = compile("dynamic_index.cl");
  prepare_for_hls(m);
  const ChannelGraph graph = check_channels(*m.module, m.program);
  ASSERT_TRUE(graph.has_errors());
  EXPECT_NE(graph.findings[0].message.find("dynamic_index.cl:8: channel array lanes is indexed by "
                                           "a value not known at compile time in kernel picker"),
            std::string::npos)
      << graph.findings[0].message;
}

// The front end's error text for a kernel file it must refuse; empty (and a failure) if it
// compiles.
std::string refusal_of(const char* name, std::map<std::string, std::string> defines = {}) {
  try {
    compile(name, std::move(defines));
  } catch (const FrontendError& e) {
    return e.what();
  }
  ADD_FAILURE() << name << ": no error";
  return {};
}

TEST(SdkFrontend, PrintsSyntaxErrorsAsACompilerDoes) {
  const std::string text = refusal_of("syntax_error.cl");
  EXPECT_EQ(text.rfind(sdk_kernel("syntax_error.cl").string() +
                           ":8:39: error: expected ';' at end of declaration",
                       0),
            0u)
      << text;
}

TEST(SdkFrontend, RefusesWhatTheSdkRefusesAsADiagnosticAtItsLine) {
  const std::string text = refusal_of("autorun_with_arguments.cl");
  EXPECT_EQ(text.rfind(sdk_kernel("autorun_with_arguments.cl").string() +
                           ":5:15: error: autorun kernel 'starts_itself' cannot have arguments",
                       0),
            0u)
      << text;
}

TEST(SdkFrontend, RefusesANegativeLoopPragmaValueAtItsColumn) {
  const std::string text = refusal_of("negative_pragma.cl");
  EXPECT_EQ(text.rfind(sdk_kernel("negative_pragma.cl").string() +
                           ":9:25: error: the value of '#pragma max_concurrency' must not be "
                           "negative",
                       0),
            0u)
      << text;
}

// scheduler_target_fmax_mhz(N) sets the clock the estimator's schedule chains recurrences for;
// a value that is no clock is refused, not read as the default.
TEST(SdkFrontend, RefusesASchedulerTargetThatIsNoClock) {
  for (const char* value : {"0", "-240", "20000"}) {
    SCOPED_TRACE(value);
    const std::string text = refusal_of("target_fmax.cl", {{"TARGET_MHZ", value}});
    EXPECT_EQ(text.rfind(sdk_kernel("target_fmax.cl").string() +
                             ":7:42: error: scheduler_target_fmax_mhz must be 1 to 10000 (MHz)",
                         0),
              0u)
        << text;
  }
  EXPECT_NO_THROW(compile("target_fmax.cl", {{"TARGET_MHZ", "300"}}));
}

// Not the first number of an expression (`3-4`, `(1-2)`, `2 -1`): refused where the macro that
// holds it is used.
TEST(SdkFrontend, RefusesALoopPragmaValueThatIsNotOneLiteral) {
  for (const char* value : {"3-4", "(1-2)", "2 -1"}) {
    SCOPED_TRACE(value);
    const std::string text = refusal_of("negative_pragma.cl", {{"VALUE", value}});
    EXPECT_EQ(text.rfind(sdk_kernel("negative_pragma.cl").string() +
                             ":9:25: error: the value of '#pragma max_concurrency' must be one "
                             "integer literal",
                         0),
              0u)
        << text;
  }
  EXPECT_NO_THROW(compile("negative_pragma.cl", {{"VALUE", "2"}}));
}

// What fuzzing found (tests/fuzz/regressions/frontend/): each input is refused with diagnostics
// or compiles; none crashes. The fuzz build runs them under the sanitizers as well.
TEST(SdkFrontend, FuzzFindingsAreRefusedNotCrashes) {
  const auto dir = threefold::test::source_dir() / "tests" / "fuzz" / "regressions" / "frontend";
  int inputs = 0;
  for (const auto& entry : std::filesystem::directory_iterator(dir)) {
    ++inputs;
    // Inputs named clang_crash_* crash clang 15 itself: the front end reports that crash.
    const bool crashes_clang = entry.path().filename().string().starts_with("clang_crash_");
    try {
      compile_sdk_source({entry.path(), {}, {}, {}});
      ADD_FAILURE() << entry.path() << " was accepted";
    } catch (const FrontendError& e) {
      EXPECT_NE(std::string(e.what()).find(crashes_clang ? "clang 15's parser crashed" : "error:"),
                std::string::npos)
          << e.what();
    }
  }
  EXPECT_GT(inputs, 0);
}

TEST(SdkFrontend, ReadsDefinesAsAocTakesThem) {
  const SdkModule m = compile("compute_units.cl", {{"CONSUMERS", "2"}});
  EXPECT_EQ(m.program.channel("work")->extents, (std::vector<uint64_t>{2}));
}

TEST(SdkFrontend, RecordsFunctionsDeclaredButNotDefined) {
  const SdkModule m = compile("hdl_function.cl");
  ASSERT_EQ(m.program.external_functions.size(), 1u);
  EXPECT_EQ(m.program.external_functions[0].name, "my_rtl_popcount");
  EXPECT_EQ(m.program.external_functions[0].location.line, 4u);
}

TEST(SdkFrontend, HonoursPragmaIiInTheEstimate) {
  SdkModule m = compile("dialect.cl");
  prepare_for_hls(m);
  const DesignEstimate estimate = estimate_sdk_module("dialect", *m.module);
  const auto k = std::find_if(estimate.kernels.begin(), estimate.kernels.end(),
                              [](const KernelEstimate& e) { return e.name == "vector_source"; });
  ASSERT_NE(k, estimate.kernels.end());
  ASSERT_EQ(k->loops.size(), 1u);
  EXPECT_EQ(k->loops[0].ii, 2);
  EXPECT_EQ(k->loops[0].ii_reason, "#pragma ii 2");
}

TEST(SdkFrontend, PricesPrivateArraysOverSixtyFourBytesAsMemories) {
  SdkModule m = compile("private_arrays.cl");
  prepare_for_hls(m);
  const DesignEstimate estimate = estimate_sdk_module("private_arrays", *m.module);
  ASSERT_EQ(estimate.kernels.size(), 1u);
  const KernelEstimate& k = estimate.kernels[0];
  ASSERT_EQ(k.memories.size(), 1u);  // history; recent (32 bytes) is registers
  EXPECT_EQ(k.memories[0].words, 1024u);
  EXPECT_EQ(k.memories[0].width_bits, 32);
  EXPECT_GE(k.memories[0].resources.m20k_blocks, 1);
  // The loop's II comes from history's read-modify-write through memory, not from recent's.
  const auto loop = std::find_if(k.loops.begin(), k.loops.end(),
                                 [](const LoopEstimate& l) { return !l.trip_count.has_value(); });
  ASSERT_NE(loop, k.loops.end());
  EXPECT_GT(loop->ii, 1);
  EXPECT_NE(loop->ii_reason.find("through memory history"), std::string::npos) << loop->ii_reason;
}

// aoc builds a kernel that calls no work-item function as a single work-item kernel, attribute
// or not; one that calls get_global_id() through a helper is an NDRange kernel.
TEST(SdkFrontend, InfersSingleWorkItemKernelsAsAocDoes) {
  const SdkModule m = compile("kernel_memory.cl");
  const KernelInfo* histogram = m.program.kernel("running_histogram");
  ASSERT_NE(histogram, nullptr);
  EXPECT_FALSE(histogram->task);
  EXPECT_FALSE(histogram->uses_work_item_functions);
  EXPECT_TRUE(histogram->single_work_item());
  const KernelInfo* indexed = m.program.kernel("indexed");
  ASSERT_NE(indexed, nullptr);
  EXPECT_TRUE(indexed->uses_work_item_functions);
  EXPECT_FALSE(indexed->single_work_item());
}

}  // namespace
}  // namespace threefold::model
