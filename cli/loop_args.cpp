// loop_args.cpp: loop parameters from flags and --params files, merged and validated by the schema.
#include "loop_args.hpp"

#include <algorithm>
#include <cerrno>
#include <cmath>
#include <cstring>
#include <fstream>
#include <iostream>
#include <numbers>

#include "model/composite.hpp"
#include "model/loop.hpp"
#include "schema/json_guard.hpp"

namespace spmscan::cli {

using nlohmann::json;

// One flag per key of the loop parameter object. Numbers are taken as double by CLI11 and the
// schema judges them, so --m 3.5 is rejected with the same message as "m": 3.5 in a file.
struct LoopArgs::Flag {
  const char* key;   // the JSON key
  const char* name;  // the flag, e.g. "--dalpha1-rad"
  const char* type;  // the value's type name in the help
  bool integer;      // an integer key (m, n, y_power)
  const char* help;  // what it is, its unit and range
  double value = 0.0;
  bool on = false;  // the value of --y-abs / --no-y-abs
  CLI::Option* opt = nullptr;
};

namespace {

constexpr const char* kGroup = "Loop parameters (all subcommands; see docs/loop-schema.md)";

std::string default_text(const char* key) {
  return to_json(LoopParams{}).at(key).dump();
}

// A flag's number as JSON: whole numbers for the integer keys print and parse as integers.
json flag_json(double v, bool integer) {
  if (integer && std::isfinite(v) && v == std::trunc(v) && std::abs(v) < 1e9) {
    return static_cast<long long>(v);
  }
  return v;
}

std::string read_all(const std::string& file) {
  if (file == "-") return {std::istreambuf_iterator<char>(std::cin), {}};
  std::ifstream in(file, std::ios::binary);
  if (!in) throw UsageError("cannot read --params " + file + ": " + std::strerror(errno));
  return {std::istreambuf_iterator<char>(in), {}};
}

}  // namespace

std::string wrapped(const std::string& text, std::size_t width) {
  std::string out, line, word;
  auto chars = [](const std::string& s) {  // UTF-8 code points, not bytes
    return static_cast<std::size_t>(
        std::count_if(s.begin(), s.end(), [](char c) { return (c & 0xC0) != 0x80; }));
  };
  auto flush_word = [&] {
    if (!line.empty() && chars(line) + 1 + chars(word) > width) {
      out += line + "\n";
      line.clear();
    }
    line += (line.empty() ? "" : " ") + word;
    word.clear();
  };
  for (char c : text) {
    if (c == ' ' || c == '\n') {
      if (!word.empty()) flush_word();
      if (c == '\n') {
        out += line + "\n";
        line.clear();
      }
    } else {
      word += c;
    }
  }
  if (!word.empty()) flush_word();
  return out + line;
}

std::string invalid_parameter_message(const ParamError& e, const std::string& source) {
  std::string s =
      "invalid loop parameter " + e.field + " = " + e.value + source + ": allowed " + e.allowed;
  if (!e.reason.empty()) s += " (" + e.reason + ")";
  return s;
}

LoopArgs::LoopArgs() {
  const Flag table[] = {
      {"a", "--a", "X", false, "split point a: y = 0 at x = ±a (coercivity), x units; ≥ 0"},
      {"bx", "--bx", "X", false, "saturation point, x coordinate bx, x units; > 0"},
      {"by", "--by", "Y", false, "saturation point, y coordinate by, y units; > 0"},
      {"m", "--m", "ODD", true, "curvature power m of the splitting curve cos^m; odd, 1 … 99"},
      {"n", "--n", "INT", true,
       "type power n of sin^n: 1 Leaf, even Crescent, odd ≥ 3 Classical; 1 … 99"},
      {"dalpha1_rad", "--dalpha1-rad", "RAD", false,
       "phase shift Δα1 of cos^m (2020:13), rad: tilts the loop at the split point"},
      {"dalpha2_rad", "--dalpha2-rad", "RAD", false, "phase shift Δα2 of sin^n (2020:13), rad"},
      {"dalpha3_rad", "--dalpha3-rad", "RAD", false, "phase shift Δα3 of y (2020:13), rad"},
      {"rotation_theta_rad", "--rotation-theta-rad", "RAD", false,
       "tilt by rotation θ, split point kept (2020:14), rad; |θ| < π/2; not with skew"},
      {"skew_theta_rad", "--skew-theta-rad", "RAD", false,
       "tilt by skew θ along x (2020:29), rad; |θ| < π/2"},
      {"skew_kappa_rad", "--skew-kappa-rad", "RAD", false,
       "curvature by skew κ along y (2020:30), rad; |κ| < π/2"},
      {"x0", "--x0", "X", false, "shift along x (1995:5), e.g. a bias voltage, x units"},
      {"y0", "--y0", "Y", false, "shift along y (1995:5), e.g. creep or drift, y units"},
      {"y_power", "--y-power", "INT", true,
       "k of y = by·sin^k (2020:26): 1 plain, even Bat, odd ≥ 3 Astro; 1 … 99"},
  };
  for (const Flag& f : table)
    flags_.push_back(std::make_unique<Flag>(f));
  flags_.push_back(std::make_unique<Flag>(
      Flag{"y_abs", "--y-abs,!--no-y-abs", "", false,
           "y = |by·sin α|: the Bat loop of the 1995 paper (--no-y-abs turns it off)"}));
}

LoopArgs::~LoopArgs() = default;

void LoopArgs::add_to(CLI::App& loop) {
  loop.add_option("--params", params_files_,
                  wrapped("loop parameter object as JSON (docs/loop-schema.md), - for stdin; a "
                          "JSON array holds several loops; repeatable (plot draws them all); "
                          "the flags below override the file's values"))
      ->type_name("FILE")
      ->allow_extra_args(false)  // one file per --params, so a positional FILE may follow
      ->group(kGroup);
  family_opt_ =
      loop.add_option("--family", family_,
                      wrapped("a loop of this family (spmscan loop families lists them), its "
                              "keys at their defaults and set by --param; instead of --params"))
          ->type_name("NAME")
          ->group(kGroup)
          ->excludes("--params");
  param_opt_ = loop.add_option("--param", param_values_,
                               wrapped("set one key of the loop object, KEY=VALUE (VALUE as JSON: "
                                       "0.5, true; KEY may be a path such as parts/1/a); "
                                       "repeatable, after the file's values and the flags"))
                   ->type_name("KEY=VALUE")
                   ->allow_extra_args(false)
                   ->group(kGroup);
  for (auto& f : flags_) {
    const std::string help = std::string(f->help) + " [default " + default_text(f->key) + "]";
    if (std::string(f->key) == "y_abs") {
      f->opt = loop.add_flag(f->name, f->on, wrapped(help));
    } else {
      f->opt = loop.add_option(f->name, f->value, wrapped(help))->type_name(f->type);
    }
    f->opt->group(kGroup);
  }
  phase_tilt_opt_ =
      loop.add_option("--phase-tilt-deg", phase_tilt_deg_,
                      wrapped("tilt at the split point by θ degrees: sets Δα1 = "
                              "−atan(by·tanθ/(m·a)) (2020:17) from the final a, by, m; "
                              "|θ| < 90, needs a > 0"))
          ->type_name("DEG")
          ->group(kGroup)
          ->excludes("--dalpha1-rad");
}

std::string LoopArgs::given_flags() const {
  std::string given;
  for (const auto& f : flags_) {
    if (f->opt->count() > 0) given += (given.empty() ? "" : ", ") + f->opt->get_name();
  }
  for (const CLI::Option* o : {phase_tilt_opt_, family_opt_, param_opt_}) {
    if (o->count() > 0) given += (given.empty() ? "" : ", ") + o->get_name();
  }
  return given;
}

json LoopArgs::overlay(json j, const std::string& where) const {
  std::string given;
  for (const auto& f : flags_) {
    if (f->opt->count() > 0) given += (given.empty() ? "" : ", ") + f->opt->get_name();
  }
  if (phase_tilt_opt_->count() > 0)
    given += (given.empty() ? "" : ", ") + std::string("--phase-tilt-deg");
  if (!j.is_object()) return j;
  for (const std::string& kv : param_values_) {
    // --param KEY=VALUE: VALUE is JSON where it parses (0.5, true, 3), else a string.
    const auto eq = kv.find('=');
    if (eq == std::string::npos || eq == 0) {
      throw UsageError("invalid option --param " + kv + ": allowed KEY=VALUE, e.g. gamma_deg=30");
    }
    const std::string key = kv.substr(0, eq), text = kv.substr(eq + 1);
    auto parsed = schema::parse_json(text);
    if (!parsed && parsed.error().kind != schema::JsonErrorKind::kSyntax) {
      throw UsageError("invalid option --param " + kv + ": " + parsed.error().message);
    }
    json v = parsed ? std::move(parsed.value()) : json(text);
    try {
      j[json::json_pointer(key.front() == '/' ? key : "/" + key)] = std::move(v);
    } catch (const json::exception& e) {
      throw UsageError("invalid option --param " + kv + ": allowed KEY=VALUE with KEY a key or " +
                       "a path such as parts/1/a into the loop object" + where);
    }
  }
  if (given.empty()) return j;
  if (j.contains("terms")) {
    throw UsageError("loop parameter flags (" + given + ") do not apply to the composite loop" +
                     where + "; set them inside its terms");
  }
  for (const auto& f : flags_) {
    if (f->opt->count() == 0) continue;
    j[f->key] = std::string(f->key) == "y_abs" ? json(f->on) : flag_json(f->value, f->integer);
  }
  return j;
}

LoopSpec LoopArgs::finish(const json& given, const std::string& source,
                          const std::string& path) const {
  const std::string where = source == "flags" ? "" : " in " + source;
  auto fail = [&](const ParamError& e) {
    // Name the flag when a flag, not the file, supplied the rejected value.
    for (const std::string& kv : param_values_) {
      const std::string key = kv.substr(0, kv.find('='));
      if (e.field == path + (key.front() == '/' ? "" : "/") + key) {
        return UsageError(invalid_parameter_message(e, " from --param " + kv));
      }
    }
    for (const auto& f : flags_) {
      if (f->opt->count() > 0 && e.field == path + "/" + f->key && !where.empty()) {
        return UsageError(invalid_parameter_message(e, " from " + f->opt->get_name()));
      }
    }
    return UsageError(invalid_parameter_message(e, where));
  };
  json j = overlay(given, where);
  if (phase_tilt_opt_->count() > 0) {
    if (j.is_object() && j.contains("family")) {
      throw UsageError("--phase-tilt-deg applies to a plain loop, not to the family loop" + where +
                       " (2020:17 is the smooth loop's tilt)");
    }
    auto p = loop_params_from_json(j, path);
    if (!p) throw fail(p.error());
    if (!(std::abs(phase_tilt_deg_) < 90.0) || !(p->a > 0.0)) {
      throw UsageError("invalid option --phase-tilt-deg = " + json(phase_tilt_deg_).dump() +
                       ": allowed |θ| < 90 with a > 0 (a = " + json(p->a).dump() +
                       "; 2020:17 divides by m·a)");
    }
    j["dalpha1_rad"] =
        dalpha1_for_tilt(p->a, p->by, p->m, phase_tilt_deg_ * std::numbers::pi / 180.0);
  }
  auto spec = loop_spec_from_json(j, path);
  if (!spec) throw fail(spec.error());
  return spec.value();
}

std::vector<GivenLoop> LoopArgs::loops() const {
  if (family_opt_->count() > 0) {
    // Every key written out, so that --param can reach into the default parts.
    const FamilyInfo* info = family_by_name(family_);
    const json j = info ? to_json(default_family_spec(*info)) : json{{"family", family_}};
    return {{finish(j, "flags", "")}};
  }
  if (params_files_.empty()) return {{finish(json::object(), "flags", "")}};
  std::vector<GivenLoop> out;
  int stdin_uses = 0;
  for (const auto& file : params_files_) {
    if (file == "-" && ++stdin_uses > 1) throw UsageError("--params - (stdin) may be given once");
    const std::string name = file == "-" ? "stdin" : file;
    auto parsed = schema::parse_json(read_all(file));
    if (!parsed) {
      throw UsageError("--params " + name + " is not valid JSON: " + parsed.error().message);
    }
    const json j = std::move(parsed.value());
    if (!j.is_array()) {
      out.push_back({finish(j, name, "")});
      continue;
    }
    if (j.empty()) throw UsageError("--params " + name + " holds an empty array: no loop");
    for (std::size_t i = 0; i < j.size(); ++i) {
      out.push_back({finish(j[i], name, "/" + std::to_string(i))});
    }
  }
  return out;
}

GivenLoop LoopArgs::one_loop(const std::string& subcommand) const {
  auto all = loops();
  if (all.size() != 1) {
    throw UsageError("spmscan loop " + subcommand + " takes one loop, " +
                     std::to_string(all.size()) + " were given (only plot draws several)");
  }
  return all.front();
}

std::shared_ptr<const Curve> make_curve(const LoopSpec& spec) {
  if (const auto* p = std::get_if<LoopParams>(&spec)) {
    auto l = Loop::make(*p);
    if (!l) throw UsageError(invalid_parameter_message(l.error()));
    return std::make_shared<Loop>(l.value());
  }
  if (const auto* f = std::get_if<FamilySpec>(&spec)) {
    auto c = make_family(*f);
    if (!c) throw UsageError(invalid_parameter_message(c.error()));
    return c.value();
  }
  auto c = CompositeLoop::make(std::get<std::vector<CompositeTerm>>(spec));
  if (!c) throw UsageError(invalid_parameter_message(c.error()));
  return std::make_shared<CompositeLoop>(c.value());
}

void write_output(const std::string& path, const std::string& text) {
  if (path == "-") {
    std::cout << text << std::flush;
    if (!std::cout) throw std::runtime_error("cannot write to stdout");
    return;
  }
  std::ofstream out(path, std::ios::binary);
  out << text;
  out.close();
  if (!out) throw std::runtime_error("cannot write " + path + ": " + std::strerror(errno));
}

}  // namespace spmscan::cli
