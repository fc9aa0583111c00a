// loop_families.cpp: `spmscan loop families` — the family registry as a Markdown table or JSON.
#include <memory>

#include "commands.hpp"
#include "family/family.hpp"
#include "schema/family_json.hpp"

namespace spmscan::cli {
namespace {

struct FamiliesOptions {
  bool json = false;
  bool schema = false;
  std::string out = "-";
};

// A table cell: '|' would end it.
std::string cell(const std::string& s) {
  std::string out;
  for (char c : s)
    out += c == '|' ? std::string("\\|") : std::string(1, c);
  return out;
}

// One row per family: name, title, equations, figure, parts, keys with ranges and meanings.
std::string markdown() {
  std::string s =
      "| family | loop | equations | figure | parts | keys: range (default) — meaning |\n"
      "| --- | --- | --- | --- | --- | --- |\n";
  for (const FamilyInfo& f : families()) {
    std::string keys;
    for (const FamilyParam& p : f.params) {
      const auto d = to_json(default_family_spec(f)).at(p.key);
      keys += (keys.empty() ? "" : "<br>") + std::string("`") + p.key +
              "`: " + family_param_range(p) + " (" + d.dump() + ") — " + p.meaning;
    }
    const std::string parts = f.max_parts == 0             ? "—"
                              : f.min_parts == f.max_parts ? std::to_string(f.min_parts)
                                                           : std::to_string(f.min_parts) + " … " +
                                                                 std::to_string(f.max_parts);
    s += "| `" + std::string(f.name) + "` | " + cell(f.title) + " | " + cell(f.equations) + " | " +
         cell(f.figure) + " | " + parts + " | " + cell(keys.empty() ? "—" : keys) + " |\n";
  }
  return s;
}

}  // namespace

void add_loop_families(CLI::App& loop) {
  auto o = std::make_shared<FamiliesOptions>();
  CLI::App* sub = loop.add_subcommand(
      "families", "the loop families: equations, figure, keys with ranges and meanings");
  sub->footer(
      "Every family registered (lib/family), in the order of the 2020 paper. The default output\n"
      "is the Markdown table of docs/loop-schema.md; --json gives [{name, title, equations,\n"
      "figure, parts {min, max}, keys [{key, kind, default, min, max, min_open, max_open, range,\n"
      "meaning}]}]; --schema the JSON Schema of the \"family\" form ($defs/family of\n"
      "config/loop-params.schema.json). Use a family with --family NAME --param KEY=VALUE, or\n"
      "a --params file {\"family\": NAME, KEY: VALUE, …, \"parts\": [ … ]}.");
  auto* json_opt = sub->add_flag("--json", o->json, "print the registry as JSON");
  sub->add_flag("--schema", o->schema, "print the JSON Schema of the family form")
      ->excludes(json_opt);
  sub->add_option("--out,-o", o->out, "output file, '-' for stdout [default -]")->type_name("FILE");
  sub->callback([o] {
    const std::string text = o->schema ? family_json_schema().dump(2) + "\n"
                             : o->json ? families_json().dump(2) + "\n"
                                       : markdown();
    write_output(o->out, text);
  });
}

}  // namespace spmscan::cli
