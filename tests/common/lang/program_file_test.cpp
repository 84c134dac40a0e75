#include "common/lang/program_file.h"

#include <gtest/gtest.h>

#include <cstdio>
#include <fstream>
#include <string>

namespace teleprog::lang {
namespace {

std::string write(const std::string& name, const std::string& text) {
  const std::string path = TELEPROG_BINARY_DIR "/" + name;
  std::ofstream(path, std::ios::binary) << text;
  return path;
}

TEST(ProgramFile, AValidFileGivesItsProgram) {
  const std::string path = write("program_file_ok.tp", "Move (<0, 0, 0.01>, 0)\n");
  const Program p = load_program_file(path);
  ASSERT_EQ(p.streams.size(), 1u);
  EXPECT_EQ(p.streams[0].commands.size(), 1u);
  std::remove(path.c_str());
}

TEST(ProgramFile, AMissingFileIsNamed) {
  try {
    load_program_file("/nonexistent/p.tp");
    FAIL();
  } catch (const std::runtime_error& e) {
    EXPECT_STREQ(e.what(), "/nonexistent/p.tp: cannot open file");
  }
}

TEST(ProgramFile, ATextWithManyErrorsListsAtMostTenAndSaysHowManyMore) {
  std::string text;
  for (int i = 0; i < 200; ++i) text += "Slid (<0, 0, 0.01>)\n";
  const std::string path = write("program_file_many_errors.tp", text);
  try {
    load_program_file(path);
    FAIL();
  } catch (const ProgramFileError& e) {
    const std::string what = e.what();
    std::size_t lines = 1;
    for (char c : what) lines += c == '\n';
    EXPECT_EQ(lines, kMaxListedDiagnostics + 1) << what;
    EXPECT_GT(e.diagnostics().size(), kMaxListedDiagnostics);
    EXPECT_NE(what.find(path + ":1:"), std::string::npos) << what;
    EXPECT_NE(what.find("more errors"), std::string::npos) << what;
  }
  std::remove(path.c_str());
}

TEST(ProgramFile, ABinaryFileGivesOneMessageNamingTheFileAndTheFirstBadByte) {
  std::string junk = "Move (<0, 0, 0.01>, 0)\n";
  for (int i = 0; i < 200; ++i) junk += std::string(1, static_cast<char>(0x80 + (i % 64))) + "\n";
  const std::string path = write("program_file_binary.tp", junk);
  try {
    load_program_file(path);
    FAIL();
  } catch (const ProgramFileError& e) {
    EXPECT_EQ(std::string(e.what()), path + ":2:1: not a text file: byte 0x80 at offset 23 (a teleprogram is UTF-8 "
                                            "text, docs/command_language.md)");
    EXPECT_EQ(e.diagnostics().size(), 1u);
  }
  std::remove(path.c_str());
}

TEST(ProgramFile, ANulByteOrAControlByteIsNotText) {
  EXPECT_TRUE(check_program_text(std::string("Move\0", 5), "p.tp"));
  EXPECT_TRUE(check_program_text("Move\x01", "p.tp"));
  EXPECT_TRUE(check_program_text("\xC3(", "p.tp"));  // a lead byte without its continuation
  EXPECT_FALSE(check_program_text("# \xCE\xB8 = 0.3 rad\r\n\tFreeSpace ()\f\n", "p.tp"));  // UTF-8 in a comment
}

TEST(ProgramFile, AProgramWithoutCommandsIsRejected) {
  for (const char* text : {"", "# only a comment\n", "Stream 1 seq 1 {\n}\n"}) {
    const std::string path = write("program_file_empty.tp", text);
    try {
      load_program_file(path);
      FAIL() << text;
    } catch (const ProgramFileError& e) {
      EXPECT_EQ(std::string(e.what()), path + ":1:1: no commands: the teleprogram is empty");
    }
    std::remove(path.c_str());
  }
}

}  // namespace
}  // namespace teleprog::lang
