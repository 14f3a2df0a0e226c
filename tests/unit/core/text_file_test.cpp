// readTextFile / checkJsonText: bounded, non-blocking reads of small text inputs and the strict
// JSON rules (issue 12, items 7 and 15).
#include <gtest/gtest.h>
#include <lucent/core/text_file.h>
#include <support/test_support.h>
#include <sys/stat.h>

#include <fstream>
#include <string>

namespace lucent {

TEST(TextFile, ReadsARegularFile) {
    test::TempDir dir;
    std::ofstream(dir / "a.json") << R"({"a": 1})";
    auto text = readTextFile(dir / "a.json", "test file");
    ASSERT_TRUE(text) << text.error().describe();
    EXPECT_EQ(*text, R"({"a": 1})");
}

TEST(TextFile, RefusesFoldersDevicesAndFifosWithoutBlocking) {
    test::TempDir dir;
    ASSERT_EQ(::mkfifo((dir / "fifo").c_str(), 0600), 0);
    for (const std::filesystem::path& p :
         {std::filesystem::path("/dev/zero"), std::filesystem::path("/dev/urandom"), dir / "fifo",
          dir.path()}) {
        auto text =
            readTextFile(p, "test file");  // a FIFO without a writer would block a plain open
        ASSERT_FALSE(text) << p;
        EXPECT_EQ(text.error().code, ErrorCode::InvalidFormat);
        EXPECT_EQ(text.error().path, p);
    }
    EXPECT_NE(readTextFile(dir.path(), "test file").error().message.find("folder"),
              std::string::npos);
    EXPECT_EQ(readTextFile(dir / "missing", "test file").error().code, ErrorCode::NotFound);
}

TEST(TextFile, RefusesFilesOverTheCap) {
    test::TempDir dir;
    std::ofstream(dir / "big") << std::string(2000, ' ');
    auto text = readTextFile(dir / "big", "test file", 1000);
    ASSERT_FALSE(text);
    EXPECT_EQ(text.error().code, ErrorCode::TooLarge);
    EXPECT_TRUE(readTextFile(dir / "big", "test file", 2000));
}

TEST(StrictJson, AcceptsOrdinaryJson) {
    EXPECT_TRUE(checkJsonText(R"({"a": [1, 2, {"b": null}], "c": {"a": 1}} )", "x.json"));
    EXPECT_TRUE(checkJsonText("[[1, 2, 3]]\n", "x.json"));
}

TEST(StrictJson, RefusesDuplicatesTrailingGarbageAndDeepNesting) {
    struct Case {
        const char* text;
        const char* says;
    };
    for (const Case& c :
         {Case{R"({"a": 1, "a": 2})", "duplicate key \"a\""},
          Case{R"({"x": {"b": 1, "b": 1}})", "duplicate key \"b\""},
          Case{R"({"a": 1} {"b": 2})", "not valid JSON"}, Case{R"([1, 2] x)", "not valid JSON"},
          Case{R"({"a": 1)", "not valid JSON"}}) {
        auto ok = checkJsonText(c.text, "x.json");
        ASSERT_FALSE(ok) << c.text;
        EXPECT_EQ(ok.error().code, ErrorCode::InvalidFormat);
        EXPECT_EQ(ok.error().path, "x.json");
        EXPECT_NE(ok.error().message.find(c.says), std::string::npos) << ok.error().message;
    }
    const std::string deep =
        std::string(kMaxJsonDepth + 1, '[') + std::string(kMaxJsonDepth + 1, ']');
    EXPECT_FALSE(checkJsonText(deep, "x.json"));
    const std::string ok = std::string(kMaxJsonDepth, '[') + std::string(kMaxJsonDepth, ']');
    EXPECT_TRUE(checkJsonText(ok, "x.json"));
}

}  // namespace lucent
