#include "cave/core/config.hpp"

#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>

namespace cave {

std::string error_of(const std::function<void()>& fn) {
    try {
        fn();
    } catch (const ConfigError& e) {
        return e.what();
    }
    return "(no error)";
}

TEST(Config, ReadsTypedValuesAndDefaults) {
    const JsonDocument doc = parse_json(R"({"step_ms": 10, "name": "demo", "on": true, "pos": [1, 2, 3],
                                            "rot": [0, 0, 0, 2], "nested": {"threads": 4}})",
                                        "test.json");
    const ConfigNode root(doc);
    EXPECT_DOUBLE_EQ(root.get<double>("step_ms"), 10.0);
    EXPECT_EQ(root.get<std::string>("name"), "demo");
    EXPECT_TRUE(root.get<bool>("on"));
    EXPECT_EQ(root.get<vec3>("pos"), vec3(1, 2, 3));
    const quat q = root.get<quat>("rot");
    EXPECT_FLOAT_EQ(q.w, 1.0f);  // normalised
    EXPECT_EQ(root["nested"].get<int>("threads"), 4);
    EXPECT_EQ(root.get_or<int>("missing", 7), 7);
    EXPECT_EQ(root["nested"].path(), "/nested");
}

TEST(Config, ErrorsNameFilePathAndExpectation) {
    const JsonDocument doc = parse_json(R"({"entities": [{"transform": {"position": "here"}}], "n": 1.5, "u": -1})", "content/scenes/x.json");
    const ConfigNode root(doc);
    EXPECT_EQ(error_of([&] { root["entities"][0]["transform"].get<vec3>("position"); }),
              "content/scenes/x.json: /entities/0/transform/position: expected an array of 3 numbers, got a string");
    EXPECT_EQ(error_of([&] { root["entities"][0].get<std::string>("name"); }), "content/scenes/x.json: /entities/0: missing required field \"name\"");
    EXPECT_EQ(error_of([&] { root["entities"][3]; }), "content/scenes/x.json: /entities: index 3 out of range (1 elements)");
    EXPECT_EQ(error_of([&] { root.get<int>("n"); }), "content/scenes/x.json: /n: expected an integer, got a number (1.5)");
    EXPECT_EQ(error_of([&] { root.get<std::uint32_t>("u"); }),
              "content/scenes/x.json: /u: expected a non-negative 32-bit integer, got a number (-1)");
    EXPECT_EQ(error_of([&] { root["n"]["x"]; }), "content/scenes/x.json: /n: expected an object, got a number (1.5)");
}

TEST(Config, ConfigErrorKeepsItsParts) {
    try {
        ConfigNode(parse_json(R"({"a": {"b": null}})", "f.json").root, "f.json")["a"].get<bool>("b");
        FAIL();
    } catch (const ConfigError& e) {
        EXPECT_EQ(e.file(), "f.json");
        EXPECT_EQ(e.json_path(), "/a/b");
        EXPECT_EQ(e.problem(), "expected true or false, got null");
    }
}

TEST(Config, UnknownFieldsAreRejectedWithTheAllowedList) {
    const JsonDocument doc = parse_json(R"({"camera": {"yfov": 60}})", "s.json");
    EXPECT_EQ(error_of([&] {
                  ConfigNode(doc)["camera"].expect_only({"yfov_deg", "znear"});
              }),
              "s.json: /camera/yfov: unknown field \"yfov\" (allowed: yfov_deg, znear)");
}

TEST(Config, MalformedJsonGivesLineAndColumn) {
    const std::string e = error_of([] { parse_json("{\n  \"a\": 1,\n  \"b\": ]\n}", "bad.json"); });
    EXPECT_NE(e.find("bad.json: (root): malformed JSON at line 3, column 8"), std::string::npos) << e;
}

TEST(Config, ANumberPastADoublesRangeIsAConfigErrorNotAnotherException) {
    // Found by the config_files fuzz target: nlohmann throws out_of_range, not parse_error.
    const std::string e = error_of([] { parse_json(R"({"fx": 4464444444444e444444444444444})", "lens.json"); });
    EXPECT_NE(e.find("lens.json: (root): malformed JSON: number overflow"), std::string::npos) << e;
}

TEST(Config, MissingFileIsAClearError) {
    EXPECT_EQ(error_of([] { load_json_file("/nonexistent/scene.json"); }), "/nonexistent/scene.json: (root): cannot open file (does it exist?)");
}

TEST(Config, LoadsFromDisk) {
    const auto path = std::filesystem::temp_directory_path() / "cave_config_test.json";
    std::ofstream(path) << R"({"x": [1, 2]})";
    const JsonDocument doc = load_json_file(path);
    EXPECT_EQ(doc.file, path.string());
    EXPECT_EQ(ConfigNode(doc)["x"].size(), 2u);
    std::filesystem::remove(path);
}

TEST(Config, RejectsNonFiniteAndZeroQuaternions) {
    const JsonDocument doc = parse_json(R"({"q": [0, 0, 0, 0]})", "q.json");
    EXPECT_EQ(error_of([&] { ConfigNode(doc).get<quat>("q"); }), "q.json: /q: expected a non-zero quaternion [x, y, z, w]");
}

}  // namespace cave
