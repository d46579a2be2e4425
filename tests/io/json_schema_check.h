// SPDX-License-Identifier: GPL-3.0-or-later
// A small JSON Schema (draft 2020-12) checker for the keywords exofit's published schemas use:
// type, const, enum, required, properties, additionalProperties, propertyNames, pattern,
// items, minItems, maxItems, minimum, maximum, exclusiveMinimum, exclusiveMaximum, minLength
// and local $ref. It keeps docs/*.schema.json honest against what the writers produce.
#pragma once

#include <nlohmann/json.hpp>
#include <regex>
#include <string>
#include <vector>

namespace exofit::test {

class JsonSchemaCheck {
 public:
  explicit JsonSchemaCheck(nlohmann::json schema) : root_(std::move(schema)) {}

  // Every violation of `doc`, as "path: reason"; empty when the document conforms.
  std::vector<std::string> violations(const nlohmann::json& doc) const {
    std::vector<std::string> out;
    check(root_, doc, "$", out);
    return out;
  }

 private:
  const nlohmann::json& resolve(const nlohmann::json& schema) const {
    if (!schema.contains("$ref")) return schema;
    const std::string ref = schema["$ref"];
    const std::string prefix = "#/$defs/";
    return resolve(root_.at("$defs").at(ref.substr(prefix.size())));
  }

  static bool hasType(const nlohmann::json& v, const std::string& type) {
    if (type == "object") return v.is_object();
    if (type == "array") return v.is_array();
    if (type == "string") return v.is_string();
    if (type == "boolean") return v.is_boolean();
    if (type == "number") return v.is_number();
    if (type == "integer") return v.is_number_integer() || v.is_number_unsigned();
    return false;
  }

  void check(const nlohmann::json& schemaIn, const nlohmann::json& v, const std::string& path,
             std::vector<std::string>& out) const {
    const nlohmann::json& s = resolve(schemaIn);
    const auto bad = [&](const std::string& why) { out.push_back(path + ": " + why); };
    if (s.contains("type") && !hasType(v, s["type"]))
      return bad("not of type " + s["type"].get<std::string>());
    if (s.contains("const") && v != s["const"]) bad("must equal " + s["const"].dump());
    if (s.contains("enum")) {
      bool found = false;
      for (const auto& e : s["enum"]) found |= e == v;
      if (!found) bad("not one of " + s["enum"].dump());
    }
    if (v.is_number()) {
      const double x = v.get<double>();
      if (s.contains("minimum") && x < s["minimum"].get<double>()) bad("below minimum");
      if (s.contains("maximum") && x > s["maximum"].get<double>()) bad("above maximum");
      if (s.contains("exclusiveMinimum") && x <= s["exclusiveMinimum"].get<double>())
        bad("not above exclusiveMinimum");
      if (s.contains("exclusiveMaximum") && x >= s["exclusiveMaximum"].get<double>())
        bad("not below exclusiveMaximum");
    }
    if (v.is_string()) {
      const std::string text = v;
      if (s.contains("pattern") &&
          !std::regex_search(text, std::regex(s["pattern"].get<std::string>())))
        bad("does not match " + s["pattern"].get<std::string>());
      if (s.contains("minLength") && text.size() < s["minLength"].get<size_t>()) bad("too short");
    }
    if (v.is_array()) {
      if (s.contains("minItems") && v.size() < s["minItems"].get<size_t>()) bad("too few items");
      if (s.contains("maxItems") && v.size() > s["maxItems"].get<size_t>()) bad("too many items");
      if (s.contains("items"))
        for (size_t i = 0; i < v.size(); ++i)
          check(s["items"], v[i], path + "[" + std::to_string(i) + "]", out);
    }
    if (v.is_object()) {
      if (s.contains("required"))
        for (const auto& key : s["required"])
          if (!v.contains(key.get<std::string>())) bad("missing " + key.get<std::string>());
      for (const auto& [key, value] : v.items()) {
        const std::string child = path + "." + key;
        if (s.contains("propertyNames") && s["propertyNames"].contains("pattern") &&
            !std::regex_search(key, std::regex(s["propertyNames"]["pattern"].get<std::string>())))
          bad("property name " + key + " not allowed");
        if (s.contains("properties") && s["properties"].contains(key)) {
          check(s["properties"][key], value, child, out);
        } else if (s.contains("additionalProperties")) {
          const auto& extra = s["additionalProperties"];
          if (extra.is_boolean()) {
            if (!extra.get<bool>()) bad("unexpected property " + key);
          } else {
            check(extra, value, child, out);
          }
        }
      }
    }
  }

  nlohmann::json root_;
};

}  // namespace exofit::test
