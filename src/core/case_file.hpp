#pragma once
// Case files: TOML read against a schema. Every key a module reads is declared once, with its
// type, unit, allowed range and default; anything else in the file is an error that names the
// key, its line and the closest valid key. A default is only ever applied to a key whose
// schema entry has one, and `granula info` prints the resolved value so nothing is hidden.
#include "core/error.hpp"
#include "core/vec3.hpp"

#include <toml++/toml.h>

#include <deque>
#include <filesystem>
#include <limits>
#include <map>
#include <memory>
#include <optional>
#include <string>
#include <variant>
#include <vector>

namespace granula {

enum class KeyType { Real, Integer, Boolean, Text, Vector };
using CaseValue = std::variant<std::monostate, double, long long, bool, std::string, Vec3>;

struct KeySpec {
    std::string path; // dotted, e.g. "particles.radius"
    KeyType type = KeyType::Real;
    std::string unit;
    std::string doc;
    bool required = true;
    CaseValue fallback; // the default, when not required (monostate: absent means "not used")
    double lo = -std::numeric_limits<double>::infinity();
    double hi = std::numeric_limits<double>::infinity();
    bool loOpen = false, hiOpen = false;
    std::vector<std::string> choices; // allowed values of a Text key (empty: any)
    std::string zeroMeans;            // non-empty: 0 is allowed besides the range, and means this

    // Chainable set-up, so a module's key table reads like a parameter table.
    KeySpec& range(double lo_, double hi_, bool loOpen_ = false, bool hiOpen_ = false);
    KeySpec& positive() { return range(0.0, hi, true, false); }
    KeySpec& nonNegative() { return range(0.0, hi, false, false); }
    KeySpec& defaultsTo(CaseValue v);
    KeySpec& optional(); // may be absent, no default: the module derives or skips it
    KeySpec& oneOf(std::vector<std::string> c);
    // 0 allowed as well as the range (a check's window: 0 switches it off).
    KeySpec& orZero(std::string meaning);

    std::string rangeText() const;
    bool inRange(double v) const;
};

class Schema {
  public:
    KeySpec& real(const std::string& path, const std::string& unit, const std::string& doc);
    KeySpec& integer(const std::string& path, const std::string& doc);
    KeySpec& boolean(const std::string& path, const std::string& doc);
    KeySpec& text(const std::string& path, const std::string& doc);
    KeySpec& vector(const std::string& path, const std::string& unit, const std::string& doc);
    // An array of tables ([[walls]]), each element checked against `element`.
    Schema& tableArray(const std::string& path, const std::string& doc);

    const KeySpec* find(const std::string& path) const;
    const Schema* findArray(const std::string& path) const;
    std::vector<std::string> allPaths() const;
    const std::deque<KeySpec>& keys() const { return keys_; }
    const std::vector<std::pair<std::string, std::unique_ptr<Schema>>>& arrays() const {
        return arrays_;
    }
    std::string closest(const std::string& path) const;

  private:
    KeySpec& add(const std::string& path, KeyType type, const std::string& unit,
                 const std::string& doc);
    std::deque<KeySpec> keys_; // deque: Case keeps pointers to entries
    std::vector<std::pair<std::string, std::unique_ptr<Schema>>> arrays_;
};

// A case with every key resolved: user values where given, schema defaults otherwise.
class Case {
  public:
    double real(const std::string& path) const;
    long long integer(const std::string& path) const;
    bool boolean(const std::string& path) const;
    const std::string& text(const std::string& path) const;
    Vec3 vector(const std::string& path) const;
    std::optional<double> realIfSet(const std::string& path) const;

    bool has(const std::string& path) const;          // has a value (given or default)
    bool given(const std::string& path) const;        // given by the user (file or --set)
    std::string where(const std::string& path) const; // "case.toml:12", "--set", "default"
    const std::vector<Case>& elements(const std::string& arrayPath) const;

    // A cross-key check failed: throw a CaseError that names the key, its value and location.
    [[noreturn]] void fail(const std::string& path, const std::string& why) const;

    std::string source() const { return source_; }
    std::string prefix() const { return prefix_; }
    // The fully resolved case as TOML, with units and defaults marked.
    std::string toToml() const;

    struct Entry {
        const KeySpec* spec = nullptr;
        CaseValue value;
        std::string origin;
        bool given = false;
    };

  private:
    friend struct CaseBuilder;
    const Entry& entry(const std::string& path) const;
    std::string source_;
    std::string prefix_; // "walls[2]." for an array element, "" at the top
    std::map<std::string, Entry> entries_;
    std::map<std::string, std::vector<Case>> arrays_;
    std::vector<std::string> order_;
};

// Parse a case from TOML text (sourceName names it in messages) and apply `--set key=value`
// overrides; messages and `where` place override i at overrideOrigins[i] (a study's line),
// "--set" where none is given. Throws CaseError.
Case parseCase(const std::string& text, const std::string& sourceName, const Schema& schema,
               const std::vector<std::string>& overrides = {},
               const std::vector<std::string>& overrideOrigins = {});
Case loadCase(const std::filesystem::path& file, const Schema& schema,
              const std::vector<std::string>& overrides = {},
              const std::vector<std::string>& overrideOrigins = {});

std::string formatValue(const CaseValue& v);
// The keys whose values differ between two resolved cases of one schema, each as
// "key: old -> new" (arrays of tables by element, "walls[1].point"; an unset key as
// "(not set)", one only in one case as "(none)"), in key order.
std::vector<std::string> changedKeys(const Case& was, const Case& now);

// Reads and parses a TOML file (a case or a study); a syntax error names the line. `what`
// names the file's role in the message ("case file", "study file").
toml::table readTomlFile(const std::filesystem::path& file, const std::string& what);
std::size_t editDistance(const std::string& a, const std::string& b);

} // namespace granula
