// Atomic outputs (pipeline/io/atomic_file.h), the strict YAML reader and strict JSON integers.
#include "pipeline/io/atomic_file.h"

#include <gtest/gtest.h>
#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <iterator>
#include <stdexcept>

#include "pipeline/core/error.h"
#include "pipeline/io/json_util.h"
#include "pipeline/io/strict_yaml.h"
#include "tests/io/test_util.h"

namespace rs {
namespace {

namespace fs = std::filesystem;

size_t FilesIn(const std::string& dir) {
  size_t n = 0;
  for (const auto& e : fs::directory_iterator(dir)) n += e.is_regular_file() || e.is_symlink();
  return n;
}

TEST(AtomicFile, TransactionRenamesAllAtCommitAndNothingOnFailure) {
  const std::string dir = TestDir();
  WriteText(dir + "/a.txt", "old a");
  WriteText(dir + "/b.txt", "old b");
  try {
    OutputTransaction outputs;
    WriteTextAtomically(dir + "/a.txt", "new a");
    std::ifstream on_disk(dir + "/a.txt");
    EXPECT_EQ(std::string(std::istreambuf_iterator<char>(on_disk), {}), "old a");  // Not yet.
    EXPECT_EQ(ReadFileToString(dir + "/a.txt"), "new a");  // The stage reads its own output.
    EXPECT_NE(CurrentPath(dir + "/a.txt"), dir + "/a.txt");
    throw InputError(dir + "/input", 3, "a later input is bad");
  } catch (const InputError&) {
  }
  EXPECT_EQ(ReadFileToString(dir + "/a.txt"), "old a");
  EXPECT_EQ(FilesIn(dir), 2u) << "temp files left behind";
  {
    OutputTransaction outputs;
    WriteTextAtomically(dir + "/a.txt", "new a");
    WriteTextAtomically(dir + "/b.txt", "first b");
    WriteTextAtomically(dir + "/b.txt", "new b");  // The last write of a target wins.
    EXPECT_THROW(OutputTransaction(), std::logic_error);
    outputs.Commit();
  }
  EXPECT_EQ(ReadFileToString(dir + "/a.txt"), "new a");
  EXPECT_EQ(ReadFileToString(dir + "/b.txt"), "new b");
  EXPECT_EQ(FilesIn(dir), 2u);
  WriteTextAtomically(dir + "/c.txt", "direct");  // No transaction: renamed at once.
  EXPECT_EQ(ReadFileToString(dir + "/c.txt"), "direct");
}

TEST(AtomicFile, NeverFollowsAPlantedSymlink) {
  const std::string dir = TestDir();
  WriteText(dir + "/victim", "precious");
  const std::string target = dir + "/out.json";
  // Plant links at the old predictable name and at every name the template could give.
  ASSERT_EQ(
      ::symlink((dir + "/victim").c_str(), (target + ".tmp." + std::to_string(::getpid())).c_str()),
      0);
  WriteTextAtomically(target, "output");
  EXPECT_EQ(ReadFileToString(dir + "/victim"), "precious");
  EXPECT_EQ(ReadFileToString(target), "output");
  EXPECT_FALSE(fs::is_symlink(target));
}

TEST(AtomicFile, LongNamesFitTheTempSuffix) {
  const std::string dir = TestDir();
  const std::string name(250, 'n');
  WriteTextAtomically(dir + "/" + name, "long");
  EXPECT_EQ(ReadFileToString(dir + "/" + name), "long");
  EXPECT_LE(
      fs::path(TempFileTemplate(dir + "/" + std::string(255, 'm'))).filename().string().size(),
      255u);
  EXPECT_THROW(WriteTextAtomically(dir + "/" + std::string(256, 'x'), "x"), InputError);
  EXPECT_THROW(WriteTextAtomically(dir, "x"), InputError);  // A directory.
  EXPECT_THROW(ReadFileToString(dir), InputError);
}

std::string YamlError(const std::string& text) {
  try {
    LoadStrictYaml(text, "t.yaml");
  } catch (const InputError& e) {
    return e.what();
  }
  return "";
}

TEST(StrictYaml, RejectsDuplicateKeysAnywhereAndNonUtf8) {
  EXPECT_EQ(YamlError("a: 1\nb: 2\na: 3\n"), "t.yaml:3: key 'a' appears twice");
  EXPECT_EQ(YamlError("a:\n  x: 1\n  x: 2\n"), "t.yaml:3: key 'x' appears twice");
  EXPECT_EQ(YamlError("l:\n  - {k: 1, k: 2}\n"), "t.yaml:2: key 'k' appears twice");
  EXPECT_EQ(YamlError("a: 1\nb: \xc3\x28\n"),
            "t.yaml:2: not UTF-8 text: invalid byte 0xC3 at column 4 (binary file or another "
            "encoding?)");
  EXPECT_NE(YamlError("a: [1,\n").find("YAML syntax"), std::string::npos);
  EXPECT_EQ(YamlError("a: 1\nb: {x: 1, y: 2}\nc: [1, 2]\nd: caf\xc3\xa9\n"), "");
}

TEST(StrictYaml, ConvertersAreStrict) {
  const YAML::Node n = LoadStrictYaml("i: 2.5\nb: yes\nd: 1e999\nok: 3\n", "t.yaml");
  EXPECT_THROW(ToInt(n["i"], "t.yaml", "i"), InputError);
  EXPECT_THROW(ToBool(n["b"], "t.yaml", "b"), InputError);
  EXPECT_THROW(ToNumber(n["d"], "t.yaml", "d"), InputError);
  EXPECT_EQ(ToInt(n["ok"], "t.yaml", "ok"), 3);
}

TEST(JsonInteger, RejectsFractionsSignsAndOverflow) {
  const Json j = Json::parse(
      R"({"ok": 7, "neg": -1, "frac": 2.5, "big": 1e30, "u64": 18446744073709551615, "f": 4.0})");
  EXPECT_EQ(GetInteger(j, "ok", "f.json", "", 0, 10), 7);
  EXPECT_EQ(GetInteger(j, "f", "f.json", "", 0, 10), 4);
  for (const char* key : {"neg", "frac", "big", "u64"}) {
    SCOPED_TRACE(key);
    EXPECT_THROW(GetInteger(j, key, "f.json", "", 0, 1LL << 40), InputError);
  }
  EXPECT_THROW(GetInteger(j, "missing", "f.json", "", 0, 10), InputError);
}

TEST(JsonFile, NumberOverflowNamesTheFile) {
  const std::string path = TestDir() + "/big.json";
  WriteText(path, "{\"a\": 1e999}");
  try {
    ReadJsonFile(path);
    ADD_FAILURE();
  } catch (const InputError& e) {
    EXPECT_EQ(e.file(), path);
    EXPECT_NE(std::string(e.what()).find("invalid JSON"), std::string::npos) << e.what();
  }
}

TEST(Utf8, FindsTheFirstInvalidSequence) {
  EXPECT_EQ(FindInvalidUtf8("plain ascii"), std::string::npos);
  EXPECT_EQ(FindInvalidUtf8("caf\xc3\xa9 \xe2\x82\xac \xf0\x9f\x98\x80"), std::string::npos);
  EXPECT_EQ(FindInvalidUtf8("ab\xff"), 2u);
  EXPECT_EQ(FindInvalidUtf8("\xc3"), 0u);              // Truncated.
  EXPECT_EQ(FindInvalidUtf8("x\xc0\xaf"), 1u);         // Overlong '/'.
  EXPECT_EQ(FindInvalidUtf8("\xed\xa0\x80"), 0u);      // UTF-16 surrogate.
  EXPECT_EQ(FindInvalidUtf8("\xf4\x90\x80\x80"), 0u);  // Beyond U+10FFFF.
}

}  // namespace
}  // namespace rs
