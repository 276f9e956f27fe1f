// The resident loop's CLI switches (--loop resident|passes, --batch N): they parse and reach a refinement, the
// resident loop's files are the reference's byte for byte, and bad values are usage errors. The loop itself is
// tests/test_resident_loop.cpp.
#include <gtest/gtest.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cstdlib>
#include <filesystem>
#include <string>
#include <vector>

#include "backend_params.h"
#include "file_records.h"

namespace gdmr {
namespace {

namespace fs = std::filesystem;

struct CliRun {
  int status = -1;
  std::string err;
};

class ResidentCli : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = fs::temp_directory_path() /
           ("gdmr_resident_" + std::to_string(::getpid()) + "_" +
            ::testing::UnitTest::GetInstance()->current_test_info()->name());
    fs::remove_all(dir_);
    fs::create_directories(dir_);
  }
  void TearDown() override { fs::remove_all(dir_); }
  std::string path(const std::string& name) const { return (dir_ / name).string(); }
  CliRun gdmr(const std::string& args) const {
    const std::string e = path("_stderr");
    const std::string cmd = "'" + std::string(GDMR_CLI_PATH) + "' " + args + " >/dev/null 2>'" + e + "'";
    const int rc = std::system(cmd.c_str());
    CliRun r;
    r.status = (rc != -1 && WIFEXITED(rc)) ? WEXITSTATUS(rc) : -1;
    r.err = testing_files::slurp(e);
    fs::remove(e);
    return r;
  }
  fs::path dir_;
};

std::string quoted(const std::string& s) { return "'" + s + "'"; }
const std::string kKey = quoted(std::string(GDMR_ASSETS_DIR) + "/key.poly");

// Both switches parse and reach a refinement: the serial reference with --loop passes / resident and any batch, and
// (where a Vulkan device exists) the resident loop at --batch 3 writes the reference's files byte for byte.
TEST_F(ResidentCli, LoopAndBatchParse) {
  for (const char* sw : {"--loop resident --batch 1", "--loop passes", "--batch 64", "--loop resident --batch 3"}) {
    const CliRun r = gdmr(std::string("-pq30 -Q --check --backend cpu --mis device ") + sw +" --output " + quoted(path("cpu")) +
                          " " + kKey);
    EXPECT_EQ(r.status, 0) << sw << ": " << r.err;
  }
  ASSERT_TRUE(fs::exists(path("cpu.ele")));
#ifdef GDMR_HAVE_VULKAN
  if (!make_test_backend("vulkan")) GTEST_SKIP() << "no usable Vulkan device for the CLI comparison";
  const CliRun r = gdmr("-pq30 -Q --check --backend vulkan --mis device --loop resident --batch 3 --output " +
                        quoted(path("vk")) + " " + kKey);
  ASSERT_EQ(r.status, 0) << r.err;
  for (const char* ext : {".node", ".ele", ".poly"})
    EXPECT_EQ(testing_files::slurp(path(std::string("vk") + ext)), testing_files::slurp(path(std::string("cpu") + ext)))
        << ext;
#endif
}

// Bad values are usage errors (exit 2) that name the switch and what it takes; nothing is written.
TEST_F(ResidentCli, BadLoopOrBatchIsAUsageError) {
  struct Bad {
    std::string args, message;
  };
  for (const Bad& c : std::vector<Bad>{
           {"--batch 0", "--batch 0: iterations per submit, 1 to 64"},
           {"--batch 65", "--batch 65: iterations per submit, 1 to 64"},
           {"--batch -3", "--batch"},
           {"--batch x", "--batch: 'x' is not a non-negative whole number"},
           {"--loop foo", "--loop foo: resident or passes"},
           {"--loop", "--loop"},
       }) {
    const CliRun r = gdmr("-pq30 --mis device --output " + quoted(path("k")) + " " + kKey + " " + c.args);
    EXPECT_EQ(r.status, 2) << c.args << ": " << r.err;
    EXPECT_EQ(r.err.rfind("gdmr: ", 0), 0u) << c.args << ": " << r.err;
    EXPECT_NE(r.err.find(c.message), std::string::npos) << c.args << ": " << r.err;
  }
  EXPECT_FALSE(fs::exists(path("k.node")));
}


}  // namespace
}  // namespace gdmr
