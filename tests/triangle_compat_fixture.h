// Shared by the Triangle drop-in tests (markers, attributes, -o2, switches): a temp dir, the gdmr program run
// through the shell, and the output files read back as Triangle-style records.
#pragma once
#include <gtest/gtest.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <string>
#include <vector>

#include "file_records.h"

namespace gdmr {
namespace {

#pragma GCC diagnostic ignored "-Wunused-function"

namespace fs = std::filesystem;

struct CliResult {
  int status = -1;
  std::string out, err;
};

class CompatTest : public ::testing::Test {
 protected:
  void SetUp() override {
    const auto* info = ::testing::UnitTest::GetInstance()->current_test_info();
    dir_ = fs::temp_directory_path() / ("gdmr_compat_" + std::to_string(::getpid()) + "_" + info->name());
    fs::remove_all(dir_);
    fs::create_directories(dir_);
  }
  void TearDown() override { fs::remove_all(dir_); }
  std::string path(const std::string& name) const { return (dir_ / name).string(); }
  std::string q(const std::string& name) const { return "'" + path(name) + "'"; }
  void write(const std::string& name, const std::string& text) const { std::ofstream(path(name)) << text; }

  // gdmr with `args` (shell words; file names through q()), the cpu backend unless args name one.
  CliResult gdmr(const std::string& args, const std::string& prefix = "") const {
    const std::string o = path("_stdout"), e = path("_stderr");
    const std::string cmd = prefix + "'" + std::string(GDMR_CLI_PATH) + "' " +
                            (args.find("--backend") == std::string::npos ? "--backend cpu " : "") + args + " >'" + o +
                            "' 2>'" + e + "'";
    const int rc = std::system(cmd.c_str());
    CliResult r;
    r.status = (rc != -1 && WIFEXITED(rc)) ? WEXITSTATUS(rc) : -1;
    r.out = testing_files::slurp(o);
    r.err = testing_files::slurp(e);
    return r;
  }
  std::vector<std::vector<std::string>> records(const std::string& name) const {
    return testing_files::records(path(name));
  }
  fs::path dir_;
};

double num(const std::string& s) { return std::strtod(s.c_str(), nullptr); }

}  // namespace
}  // namespace gdmr
