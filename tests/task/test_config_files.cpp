// The "_file" rule of plugin configs (segue/task/config_files.hpp): which keys are paths, found at
// any depth, in document order, and rewritten in place by the manifest reader's visitor.
#include <segue/task/config_files.hpp>

#include <catch2/catch.hpp>

#include <nlohmann/json.hpp>

#include <string>
#include <utility>
#include <vector>

using nlohmann::json;
using segue::task::for_each_file_value;
using segue::task::is_file_key;

TEST_CASE("a file key ends in _file and names something") {
   CHECK(is_file_key("network_file"));
   CHECK(is_file_key("a_file"));
   CHECK_FALSE(is_file_key("_file"));
   CHECK_FALSE(is_file_key("file"));
   CHECK_FALSE(is_file_key("network_file_name"));
   CHECK_FALSE(is_file_key("networkfile"));
}

TEST_CASE("file values are found at any depth, strings only, and can be rewritten") {
   json                     config = json::parse(R"({"a_file": "x.json", "n_file": 3,
      "inner": {"b_file": "y.csv", "list": [{"c_file": "z.bin"}, "w_file"]}, "name": "q_file"})");
   std::vector<std::string> found;
   for_each_file_value(std::as_const(config),
                       [&](const json &v) { found.push_back(v.get<std::string>()); });
   CHECK(found == std::vector<std::string>{"x.json", "y.csv", "z.bin"});
   for_each_file_value(config, [](json &v) { v = "/abs/" + v.get<std::string>(); });
   CHECK(config["a_file"] == "/abs/x.json");
   CHECK(config["inner"]["list"][0]["c_file"] == "/abs/z.bin");
   CHECK(config["n_file"] == 3);
   CHECK(config["name"] == "q_file");
}
