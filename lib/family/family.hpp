// family.hpp: the loop families of the 2020 paper by name — parameter tables, specs, curves.
#pragma once

#include <map>
#include <memory>
#include <optional>
#include <span>
#include <string>
#include <string_view>
#include <vector>

#include "model/curve.hpp"
#include "model/result.hpp"

namespace spmscan {

class Loop;

/// How a family parameter's number is read.
enum class ParamKind {
  kReal,        ///< any real in [min, max]
  kInteger,     ///< an integer in [min, max]
  kOddInteger,  ///< an odd integer in [min, max] (the powers m, k, l)
  kBoolean,     ///< 0 or 1; JSON true / false
};

/// One named parameter of a family, as the loop parameter object spells it.
struct FamilyParam {
  const char* key;        ///< JSON key, e.g. "gamma_deg"
  double fallback;        ///< value when the key is absent
  double min;             ///< lowest allowed value
  double max;             ///< highest allowed value
  ParamKind kind;         ///< how the number is read
  const char* meaning;    ///< one line in the papers' vocabulary, e.g. "gain angle γ"
  bool min_open = false;  ///< true: min itself is not allowed (e.g. bx > 0)
  bool max_open = false;  ///< true: max itself is not allowed (e.g. β < 90°)
};

struct FamilySpec;
class FamilyCurve;

/// A family's entry in the registry.
struct FamilyInfo {
  const char* name;  ///< the "family" key, snake_case, e.g. "backlash_gain"
  const char* title;  ///< in the papers' words, e.g. "backlash with gain (Люфт с Усилением)"
  const char* equations;                ///< the equations it implements, e.g. "2020:47–49"
  const char* figure;                   ///< the 2020 figure it reproduces, e.g. "Fig. 20a"
  std::span<const FamilyParam> params;  ///< its parameters, in print order
  int min_parts;  ///< child loops it is built from, at least ("parts" in JSON); 0: none
  int max_parts;  ///< at most
  /// Builds the curve from a spec that validate_family has accepted (every key present and in
  /// range, parts validated); checks the cross-field rules (e.g. bx > a) and names the field.
  Result<std::shared_ptr<const FamilyCurve>> (*make)(const FamilySpec& spec);
};

/// A loop of some family with its parameters: what the "family" form of the loop parameter
/// object holds. Parts are the loops a compound family is made of (double, triple, sum).
struct FamilySpec {
  std::string family;                    ///< registry name
  std::map<std::string, double> values;  ///< parameter key → value (booleans as 0 / 1)
  std::vector<FamilySpec> parts;         ///< child loops, in the family's order

  /// The value of key; the family's fallback when absent (validated specs hold every key).
  double get(std::string_view key) const;
  /// get(key) as an int (integer and boolean kinds).
  int get_int(std::string_view key) const { return static_cast<int>(get(key)); }

  friend bool operator==(const FamilySpec&, const FamilySpec&) = default;
};

/// A point of a loop with the α where it lies.
struct AlphaPoint {
  double alpha;  ///< parameter α, radians (every family has period T = 2π)
  double x;      ///< input
  double y;      ///< output
};

/// The saturation points b of a loop as the paper places them: where the ascending branch ends
/// (y = by for smooth loops; where x turns, x = ±bx, for the piecewise-linear ones, whose flat
/// whiskers may reach ±by earlier) and where the descending branch ends.
struct SaturationPoints {
  AlphaPoint upper;  ///< upper saturation point (bx, by) for the basic families
  AlphaPoint lower;  ///< lower saturation point (−bx, −by)
};

/// A closed-form area and the equation it comes from.
struct FamilyArea {
  double value;          ///< S, in x-unit·y-unit
  const char* equation;  ///< e.g. "2020:87"
};

/// A value a family derives from its parameters (by a relation or a numerical solution).
struct DerivedValue {
  std::string key;      ///< e.g. "d", "beta_deg", "a1"
  double value;         ///< its value
  std::string meaning;  ///< one line, with the equation, e.g. "upper base d of trp (2020:48)"
};

/// A closed loop of one family, x(α), y(α) over α ∈ [0, 2π) (the pulses' period T is 2π). The
/// analysis code (properties, HCE tables, plotting, the fitter) uses the Curve interface plus
/// what a family knows exactly: its corners, saturation points and closed forms.
class FamilyCurve : public Curve {
 public:
  /// The validated spec it was built from.
  const FamilySpec& spec() const { return spec_; }
  /// Its registry entry.
  const FamilyInfo& info() const { return *info_; }

  /// Every corner of the loop in α order over one period starting at branch_start(kAscending):
  /// kinks (slope jumps) and both ends of every jump of x or y in α (relays). The polygon
  /// through them is the loop exactly when piecewise_linear() is true.
  virtual std::vector<AlphaPoint> corners() const { return {}; }
  /// True when the loop is straight between its corners (the polygon area is exact).
  virtual bool piecewise_linear() const { return false; }
  /// The upper and lower saturation points, exactly.
  virtual SaturationPoints saturation() const = 0;
  /// The area by the paper's closed form where one applies (2020:79–89); empty otherwise.
  virtual std::optional<FamilyArea> area_closed() const { return std::nullopt; }
  /// Values derived from the parameters, e.g. d of (2020:48) or a solved split a1 (2020:59).
  virtual std::vector<DerivedValue> derived() const { return {}; }
  /// Sub-loops traced per period: 1 for a single loop, 2 double, 3 triple (2020 §II.C–D).
  virtual int sub_loops() const { return 1; }
  /// The smooth loop (2020:13) it is, when it is one (the "smooth" family): the HCE then uses
  /// its closed-form inverse. Null otherwise.
  virtual const Loop* smooth_loop() const { return nullptr; }

 protected:
  FamilyCurve(const FamilyInfo& info, FamilySpec spec) : info_(&info), spec_(std::move(spec)) {}

 private:
  const FamilyInfo* info_;
  FamilySpec spec_;
};

/// Every family, in the order of the 2020 paper.
std::vector<FamilyInfo> families();
/// The family of that name, or null.
const FamilyInfo* family_by_name(std::string_view name);

/// Checks a spec against its family's table: a known family (the error lists the names),
/// known keys, the kinds and ranges of the values, the number of parts (each validated in
/// turn). Absent keys get their fallbacks. `path` prefixes field names as JSON paths, e.g.
/// "/parts/1/gamma_deg".
Result<FamilySpec> validate_family(const FamilySpec& spec, const std::string& path = "");

/// A parameter's allowed values in words, e.g. "an odd integer 1 … 99" or "0 < bx ≤ 1e12"
/// (validate_family's, and the schema codec's, text of the range).
std::string family_param_range(const FamilyParam& p);

/// Validates the spec and builds its curve; errors name the field by its JSON path.
Result<std::shared_ptr<const FamilyCurve>> make_family(const FamilySpec& spec,
                                                       const std::string& path = "");

/// The spec of a family with every parameter at its fallback (parts: the family's defaults).
FamilySpec default_family_spec(const FamilyInfo& info);

// The registry's modules: each returns its families' table (family/<module>_registry.cpp).
std::span<const FamilyInfo> core_families();       ///< smooth (2020:13), sum (2020:27)
std::span<const FamilyInfo> trapezoid_families();  ///< 2020:31–39, Figs. 10–18
std::span<const FamilyInfo> triangle_families();   ///< 2020:40–56, Figs. 19–23
std::span<const FamilyInfo> compound_families();   ///< 2020:58–77, Figs. 24–35

}  // namespace spmscan
