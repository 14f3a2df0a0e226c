// Strict appearance JSON (issue 12, item 15): points in increasing order, no duplicate keys,
// nothing after the object.
#include <gtest/gtest.h>
#include <lucent/transfer/appearance.h>

#include <string>

namespace lucent::transfer {

TEST(AppearanceJsonRules, RefusesWhatUsedToBeAcceptedSilently) {
    struct Case {
        const char* json;
        const char* says;
    };
    for (const Case& c :
         {Case{R"({"scalarOpacity": [[0, 0], [100, 1]]} garbage)", "not valid JSON"},
          Case{R"({"scalarOpacity": [[0, 0]], "scalarOpacity": [[0, 1]]})", "duplicate key"},
          Case{R"({"scalarOpacity": [[100, 0], [0, 1]]})", "increasing order"},
          Case{R"({"scalarOpacity": [[0, 0], [0, 1]]})", "increasing order"},
          Case{R"({"scalarOpacity": [[0, 0]], "gradientOpacity": [[5, 1], [1, 0]]})", "increasing"},
          Case{R"({"scalarOpacity": [[0, 0]], "color": [[9, 1, 1, 1], [3, 0, 0, 0]]})",
               "increasing"}}) {
        auto a = appearanceFromJson(c.json, "tf.json");
        ASSERT_FALSE(a) << c.json;
        EXPECT_EQ(a.error().path, "tf.json");
        EXPECT_NE(a.error().message.find(c.says), std::string::npos) << a.error().message;
    }
    EXPECT_TRUE(appearanceFromJson(R"({"scalarOpacity": [[0, 0], [100, 1]]}  )", "tf.json"));
}

}  // namespace lucent::transfer
