#include "ltldiff/spec/extract.hpp"

#include <catch2/catch.hpp>

using ltldiff::spec::extract_json_object;

TEST_CASE("the JSON object is found in fences, text and nesting", "[spec][extract]") {
  CHECK(extract_json_object(R"({"a": 1})").json == R"({"a": 1})");
  CHECK(extract_json_object("Sure! Here it is:\n{\"a\": {\"b\": [1]}}\nAnything else?").json ==
        "{\"a\": {\"b\": [1]}}");
  CHECK(extract_json_object("```json\n{\"a\": 1}\n```\nThe formula says...{nope}").json ==
        "{\"a\": 1}");
  CHECK(extract_json_object("```\n{\"a\": 2}\n```").json == "{\"a\": 2}");
  // Braces and escaped quotes inside strings do not end the object.
  CHECK(extract_json_object(R"(x {"f": "G(a) } \" {", "g": 1} y)").json ==
        R"({"f": "G(a) } \" {", "g": 1})");
  // Not repaired: a trailing comma stays for the JSON parser to reject.
  CHECK(extract_json_object(R"({"a": 1,})").json == R"({"a": 1,})");
}

TEST_CASE("answers without a complete object give a reason", "[spec][extract]") {
  CHECK(extract_json_object("I cannot help with that.").reason == "no JSON object in the answer");
  CHECK(extract_json_object(R"({"a": {"b": 1})").reason ==
        "the JSON object in the answer is not closed");
  CHECK_FALSE(extract_json_object("").ok());
}
