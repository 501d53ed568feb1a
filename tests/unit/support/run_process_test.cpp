// run_process (issue 16): the program and its arguments reach the tool as they are, no shell in
// between; its output, exit status and signal death come back; a program that cannot be started
// is named.
#include "support/run_process.hpp"

#include <gtest/gtest.h>

#include <csignal>
#include <filesystem>
#include <stdexcept>

#include "support/shared_object.hpp"

namespace threefold {
namespace {

TEST(RunProcess, PassesEveryArgumentAsItIs) {
  const std::string hostile = "it's \"odd\" $(touch pwned) `touch pwned` é; exit 7";
  const ProcessResult result = run_process({"printf", "[%s][%s]", hostile, "two words"});
  EXPECT_EQ(result.exit_status, 0);
  EXPECT_EQ(result.signal, 0);
  EXPECT_EQ(result.output, "[" + hostile + "][two words]");
  EXPECT_FALSE(std::filesystem::exists("pwned"));
}

TEST(RunProcess, CapturesStdoutAndStderrAndTheExitStatus) {
  const ProcessResult result = run_process({"sh", "-c", "echo out; echo err >&2; exit 3"});
  EXPECT_EQ(result.exit_status, 3);
  EXPECT_FALSE(result.ok());
  EXPECT_EQ(result.output, "out\nerr\n");
  EXPECT_EQ(result.status_text(), "exit status 3");
}

TEST(RunProcess, ReportsASignalDeath) {
  const ProcessResult result = run_process({"sh", "-c", "kill -KILL $$"});
  EXPECT_EQ(result.signal, SIGKILL);
  EXPECT_EQ(result.exit_status, 128 + SIGKILL);
  EXPECT_EQ(result.status_text(), "killed by signal 9 (SIGKILL)");
}

TEST(RunProcess, GivesTheToolAnEmptyStdin) {
  const ProcessResult result = run_process({"cat"});
  EXPECT_EQ(result.exit_status, 0);
  EXPECT_EQ(result.output, "");
}

TEST(RunProcess, NamesAProgramThatCannotBeStarted) {
  try {
    run_process({"threefold-no-such-program", "x"});
    FAIL() << "no exception";
  } catch (const std::runtime_error& error) {
    EXPECT_EQ(std::string(error.what()),
              "cannot start threefold-no-such-program: No such file or directory");
  }
  EXPECT_THROW(run_process({}), std::invalid_argument);
}

TEST(RunBuildCommand, ShowsTheCommandAndTheToolsOutput) {
  EXPECT_NO_THROW(run_tool("true", {"true"}));
  try {
    run_tool("thing build", {"threefold-no-such-compiler"});
    FAIL() << "no exception";
  } catch (const std::runtime_error& error) {
    EXPECT_EQ(std::string(error.what()),
              "thing build failed: cannot start threefold-no-such-compiler: No such file or "
              "directory");
  }
  try {
    run_tool("thing build", {"sh", "-c", "echo broken >&2; exit 1"});
    FAIL() << "no exception";
  } catch (const std::runtime_error& error) {
    EXPECT_EQ(std::string(error.what()),
              "thing build failed:\nsh -c echo broken >&2; exit 1\nbroken\n");
  }
  try {
    run_tool("thing build", {"sh", "-c", "kill -KILL $$"});
    FAIL() << "no exception";
  } catch (const std::runtime_error& error) {
    EXPECT_EQ(std::string(error.what()),
              "thing build failed (killed by signal 9 (SIGKILL)):\nsh -c kill -KILL $$\n");
  }
}

}  // namespace
}  // namespace threefold
