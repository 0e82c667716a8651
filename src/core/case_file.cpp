#include "core/case_file.hpp"

#include <fmt/format.h>
#include <toml++/toml.h>

#include <algorithm>
#include <cmath>
#include <fstream>
#include <sstream>

namespace granula {

// ---- KeySpec --------------------------------------------------------------------------------

KeySpec& KeySpec::orZero(std::string meaning) {
    zeroMeans = std::move(meaning);
    return *this;
}

KeySpec& KeySpec::range(double lo_, double hi_, bool loOpen_, bool hiOpen_) {
    lo = lo_;
    hi = hi_;
    loOpen = loOpen_;
    hiOpen = hiOpen_;
    return *this;
}
KeySpec& KeySpec::defaultsTo(CaseValue v) {
    required = false;
    fallback = std::move(v);
    return *this;
}
KeySpec& KeySpec::optional() {
    required = false;
    fallback = std::monostate{};
    return *this;
}
KeySpec& KeySpec::oneOf(std::vector<std::string> c) {
    choices = std::move(c);
    return *this;
}

static std::string numText(double v) {
    if (std::isinf(v)) return v > 0 ? "inf" : "-inf";
    return fmt::format("{:g}", v);
}

std::string KeySpec::rangeText() const {
    if (!choices.empty()) {
        std::string s;
        for (const auto& c : choices) s += (s.empty() ? "" : ", ") + fmt::format("\"{}\"", c);
        return "one of " + s;
    }
    if (type == KeyType::Boolean) return "true or false";
    if (type == KeyType::Text) return "a string";
    std::string r = fmt::format("{}{}, {}{}", loOpen || std::isinf(lo) ? "(" : "[", numText(lo),
                                numText(hi), hiOpen || std::isinf(hi) ? ")" : "]");
    if (!zeroMeans.empty()) r = "0 (" + zeroMeans + ") or " + r;
    if (type == KeyType::Vector) r = "3 numbers, each in " + r;
    if (type == KeyType::Integer) r = "an integer in " + r;
    if (!unit.empty()) r += " " + unit;
    return r;
}

bool KeySpec::inRange(double v) const {
    if (std::isnan(v)) return false;
    if (!zeroMeans.empty() && v == 0) return true;
    if (loOpen ? !(v > lo) : !(v >= lo)) return false;
    if (hiOpen ? !(v < hi) : !(v <= hi)) return false;
    return true;
}

// ---- Schema ---------------------------------------------------------------------------------

KeySpec& Schema::add(const std::string& path, KeyType type, const std::string& unit,
                     const std::string& doc) {
    if (find(path)) throw std::logic_error("schema key declared twice: " + path);
    KeySpec k;
    k.path = path;
    k.type = type;
    k.unit = unit;
    k.doc = doc;
    keys_.push_back(std::move(k));
    return keys_.back();
}
KeySpec& Schema::real(const std::string& p, const std::string& u, const std::string& d) {
    return add(p, KeyType::Real, u, d);
}
KeySpec& Schema::integer(const std::string& p, const std::string& d) {
    return add(p, KeyType::Integer, "", d);
}
KeySpec& Schema::boolean(const std::string& p, const std::string& d) {
    return add(p, KeyType::Boolean, "", d);
}
KeySpec& Schema::text(const std::string& p, const std::string& d) {
    return add(p, KeyType::Text, "", d);
}
KeySpec& Schema::vector(const std::string& p, const std::string& u, const std::string& d) {
    return add(p, KeyType::Vector, u, d);
}
Schema& Schema::tableArray(const std::string& path, const std::string&) {
    arrays_.emplace_back(path, std::make_unique<Schema>());
    return *arrays_.back().second;
}

const KeySpec* Schema::find(const std::string& path) const {
    // keys_ may grow while modules declare theirs; references stay valid only until then,
    // which is why Case holds pointers only after the schema is complete.
    for (const auto& k : keys_)
        if (k.path == path) return &k;
    return nullptr;
}
const Schema* Schema::findArray(const std::string& path) const {
    for (const auto& [p, s] : arrays_)
        if (p == path) return s.get();
    return nullptr;
}
std::vector<std::string> Schema::allPaths() const {
    std::vector<std::string> out;
    for (const auto& k : keys_) out.push_back(k.path);
    for (const auto& [p, s] : arrays_) {
        out.push_back(p);
        for (const auto& sub : s->allPaths()) out.push_back(p + "." + sub);
    }
    return out;
}

std::size_t editDistance(const std::string& a, const std::string& b) {
    std::vector<std::size_t> prev(b.size() + 1), cur(b.size() + 1);
    for (std::size_t j = 0; j <= b.size(); ++j) prev[j] = j;
    for (std::size_t i = 1; i <= a.size(); ++i) {
        cur[0] = i;
        for (std::size_t j = 1; j <= b.size(); ++j)
            cur[j] = std::min(
                {prev[j] + 1, cur[j - 1] + 1, prev[j - 1] + (a[i - 1] == b[j - 1] ? 0 : 1)});
        std::swap(prev, cur);
    }
    return prev[b.size()];
}

// Compared with the keys and tables as deep as `path`: a misspelt table ([particle]) is
// closest to a table (particles), not to a short key of another one.
std::string Schema::closest(const std::string& path) const {
    const auto depth = std::count(path.begin(), path.end(), '.');
    std::string best;
    std::size_t bestD = std::string::npos;
    for (const auto& p : allPaths()) {
        std::size_t end = std::string::npos; // p up to its (depth + 1)-th dot
        for (std::size_t i = 0, dots = 0; i < p.size() && end == std::string::npos; ++i)
            if (p[i] == '.' && dots++ == std::size_t(depth)) end = i;
        const std::string q = p.substr(0, end);
        if (std::count(q.begin(), q.end(), '.') != depth) continue;
        std::size_t d = editDistance(path, q);
        if (d < bestD) bestD = d, best = q;
    }
    if (best.empty()) // deeper than any key
        for (const auto& p : allPaths()) {
            std::size_t d = editDistance(path, p);
            if (d < bestD) bestD = d, best = p;
        }
    return best;
}

// ---- Case -----------------------------------------------------------------------------------

const Case::Entry& Case::entry(const std::string& path) const {
    auto it = entries_.find(path);
    if (it == entries_.end()) throw std::logic_error("key not in schema: " + prefix_ + path);
    return it->second;
}

[[noreturn]] static void badAccess(const std::string& p, const char* t) {
    throw std::logic_error(fmt::format("case key {} read as {} but has no such value", p, t));
}

double Case::real(const std::string& p) const {
    const auto& v = entry(p).value;
    if (auto d = std::get_if<double>(&v)) return *d;
    badAccess(prefix_ + p, "real");
}
long long Case::integer(const std::string& p) const {
    const auto& v = entry(p).value;
    if (auto d = std::get_if<long long>(&v)) return *d;
    badAccess(prefix_ + p, "integer");
}
bool Case::boolean(const std::string& p) const {
    const auto& v = entry(p).value;
    if (auto d = std::get_if<bool>(&v)) return *d;
    badAccess(prefix_ + p, "boolean");
}
const std::string& Case::text(const std::string& p) const {
    const auto& v = entry(p).value;
    if (auto d = std::get_if<std::string>(&v)) return *d;
    badAccess(prefix_ + p, "text");
}
Vec3 Case::vector(const std::string& p) const {
    const auto& v = entry(p).value;
    if (auto d = std::get_if<Vec3>(&v)) return *d;
    badAccess(prefix_ + p, "vector");
}
std::optional<double> Case::realIfSet(const std::string& p) const {
    const auto& v = entry(p).value;
    if (auto d = std::get_if<double>(&v)) return *d;
    return std::nullopt;
}
bool Case::has(const std::string& p) const {
    return !std::holds_alternative<std::monostate>(entry(p).value);
}
bool Case::given(const std::string& p) const {
    return entry(p).given;
}
std::string Case::where(const std::string& p) const {
    return entry(p).origin;
}

const std::vector<Case>& Case::elements(const std::string& arrayPath) const {
    static const std::vector<Case> none;
    auto it = arrays_.find(arrayPath);
    return it == arrays_.end() ? none : it->second;
}

void Case::fail(const std::string& path, const std::string& why) const {
    const auto& e = entry(path);
    std::string loc = e.given ? e.origin : source_;
    std::string val = has(path) ? " = " + formatValue(e.value) : "";
    throw CaseError(prefix_ + path, fmt::format("{}: {}{}: {}", loc, prefix_ + path, val, why));
}

std::string formatValue(const CaseValue& v) {
    struct V {
        std::string operator()(std::monostate) const { return "(unset)"; }
        std::string operator()(double d) const {
            std::string s = fmt::format("{}", d); // the shortest text that reads back exactly
            if (s.find_first_of(".eEn") == std::string::npos) s += ".0";
            return s;
        }
        std::string operator()(long long i) const { return std::to_string(i); }
        std::string operator()(bool b) const { return b ? "true" : "false"; }
        std::string operator()(const std::string& s) const { return "\"" + s + "\""; }
        std::string operator()(const Vec3& a) const {
            return "[" + (*this)(a.x) + ", " + (*this)(a.y) + ", " + (*this)(a.z) + "]";
        }
    };
    return std::visit(V{}, v);
}

std::string Case::toToml() const {
    std::ostringstream out;
    std::string table;
    bool started = false;
    auto tableOf = [](const std::string& path) {
        auto dot = path.rfind('.');
        return dot == std::string::npos ? std::string() : path.substr(0, dot);
    };
    auto emit = [&](const Case& c, const std::string& header, bool arrayElement) {
        // Keys of one table together (modules may declare into a table another one opened),
        // tables in the order they first appear: a TOML table may be opened only once.
        std::vector<std::string> paths = c.order_;
        std::map<std::string, std::size_t> first;
        for (std::size_t i = 0; i < paths.size(); ++i) first.emplace(tableOf(paths[i]), i);
        std::stable_sort(paths.begin(), paths.end(), [&](const auto& a, const auto& b) {
            return first.at(tableOf(a)) < first.at(tableOf(b));
        });
        for (const auto& path : paths) {
            const auto& e = c.entries_.at(path);
            auto dot = path.rfind('.');
            std::string t = dot == std::string::npos ? "" : path.substr(0, dot);
            std::string leaf = dot == std::string::npos ? path : path.substr(dot + 1);
            std::string full = header.empty() ? t : (t.empty() ? header : header + "." + t);
            if (!started || full != table) {
                started = true;
                table = full;
                if (arrayElement && t.empty())
                    out << "\n[[" << header << "]]\n";
                else if (!full.empty())
                    out << "\n[" << full << "]\n";
            }
            std::string val = std::holds_alternative<std::monostate>(e.value)
                                  ? "# " + leaf + " (not set)"
                                  : leaf + " = " + formatValue(e.value);
            std::string note = e.spec->unit.empty() ? "" : e.spec->unit;
            if (!e.given) note += note.empty() ? "default" : ", default";
            out << fmt::format("{:<44}", val) << (val.size() >= 44 && !note.empty() ? " " : "");
            if (!note.empty()) out << "# " << note;
            out << "\n";
        }
    };
    emit(*this, "", false);
    for (const auto& [name, elems] : arrays_)
        for (const auto& el : elems) {
            started = false;
            emit(el, name, true);
        }
    return out.str();
}

std::vector<std::string> changedKeys(const Case& was, const Case& now) {
    // Every key of Case::toToml() with its value text: tables, the elements of arrays of
    // tables by their index (walls[1].point), keys left unset as "(not set)".
    auto values = [](const Case& c) {
        std::map<std::string, std::string> m;
        std::map<std::string, int> elements;
        std::istringstream in(c.toToml());
        std::string section, line;
        while (std::getline(in, line)) {
            if (line.rfind("[[", 0) == 0) {
                const std::string name = line.substr(2, line.find("]]") - 2);
                section = fmt::format("{}[{}]", name, elements[name]++);
                continue;
            }
            if (line.rfind("[", 0) == 0) {
                section = line.substr(1, line.find(']') - 1);
                continue;
            }
            const std::string prefix = section.empty() ? "" : section + ".";
            if (const auto unset = line.find(" (not set)");
                line.rfind("# ", 0) == 0 && unset != std::string::npos) {
                m[prefix + line.substr(2, unset - 2)] = "(not set)";
                continue;
            }
            const auto eq = line.find(" = ");
            if (line.empty() || line.front() == '#' || eq == std::string::npos) continue;
            // The value ends at a comment outside a string.
            std::string v;
            bool quoted = false;
            for (const char ch : line.substr(eq + 3)) {
                if (ch == '"') quoted = !quoted;
                if (ch == '#' && !quoted) break;
                v += ch;
            }
            while (!v.empty() && v.back() == ' ') v.pop_back();
            m[prefix + line.substr(0, eq)] = v;
        }
        return m;
    };
    const auto a = values(was), b = values(now);
    std::vector<std::string> changed;
    auto valueOf = [](const std::map<std::string, std::string>& m, const std::string& k) {
        const auto it = m.find(k);
        return it == m.end() ? std::string("(none)") : it->second;
    };
    std::map<std::string, int> keys;
    for (const auto& [k, v] : a) keys[k];
    for (const auto& [k, v] : b) keys[k];
    for (const auto& [k, n] : keys)
        if (valueOf(a, k) != valueOf(b, k))
            changed.push_back(k + ": " + valueOf(a, k) + " -> " + valueOf(b, k));
    return changed;
}

// ---- parsing --------------------------------------------------------------------------------

struct CaseBuilder {
    const std::string& source;
    // Keys given as overrides, each with where it was given ("--set", or a study's line).
    std::vector<std::pair<std::string, std::string>> overridden;

    // Where the value of `shown` (or a key under it, for a table) was given: its override's
    // place, else its line in the file. (An override's node is a copy, which keeps no source.)
    std::string at(const toml::node& n, const std::string& shown) const {
        for (auto it = overridden.rbegin(); it != overridden.rend(); ++it)
            if (it->first == shown || it->first.rfind(shown + ".", 0) == 0) return it->second;
        const auto& s = n.source();
        return s.begin.line ? fmt::format("{}:{}", source, s.begin.line) : source;
    }

    CaseValue convert(const toml::node& n, const KeySpec& k, const std::string& shown) const {
        auto bad = [&](const std::string& got) -> CaseError {
            return CaseError(shown, fmt::format("{}: {} has the wrong type ({}); expected {}",
                                                at(n, shown), shown, got, k.rangeText()));
        };
        auto typeName = [](const toml::node& x) -> std::string {
            switch (x.type()) {
            case toml::node_type::string:
                return "a string";
            case toml::node_type::integer:
                return "an integer";
            case toml::node_type::floating_point:
                return "a number";
            case toml::node_type::boolean:
                return "a boolean";
            case toml::node_type::array:
                return "an array";
            case toml::node_type::table:
                return "a table";
            default:
                return "a date or time";
            }
        };
        auto outOfRange = [&](const std::string& val) -> CaseError {
            return CaseError(shown, fmt::format("{}: {} = {} is out of range: allowed {}",
                                                at(n, shown), shown, val, k.rangeText()));
        };
        auto number = [&](const toml::node& x, double& out) {
            if (auto f = x.as_floating_point()) return out = f->get(), true;
            if (auto i = x.as_integer()) return out = double(i->get()), true;
            return false;
        };
        switch (k.type) {
        case KeyType::Real: {
            double d;
            if (!number(n, d)) throw bad(typeName(n));
            if (!k.inRange(d)) throw outOfRange(formatValue(d));
            return d;
        }
        case KeyType::Integer: {
            auto i = n.as_integer();
            if (!i) throw bad(typeName(n));
            if (!k.inRange(double(i->get()))) throw outOfRange(std::to_string(i->get()));
            return (long long)i->get();
        }
        case KeyType::Boolean: {
            auto b = n.as_boolean();
            if (!b) throw bad(typeName(n));
            return b->get();
        }
        case KeyType::Text: {
            auto s = n.as_string();
            if (!s) throw bad(typeName(n));
            std::string v = s->get();
            if (!k.choices.empty() &&
                std::find(k.choices.begin(), k.choices.end(), v) == k.choices.end())
                throw CaseError(shown, fmt::format("{}: {} = \"{}\" is not valid: allowed {}",
                                                   at(n, shown), shown, v, k.rangeText()));
            return v;
        }
        case KeyType::Vector: {
            auto a = n.as_array();
            if (!a || a->size() != 3)
                throw bad(a ? "an array of " + std::to_string(a->size()) : typeName(n));
            Vec3 out;
            for (int c = 0; c < 3; ++c) {
                double d;
                if (!number(*a->get(c), d)) throw bad("an array holding " + typeName(*a->get(c)));
                if (!k.inRange(d)) throw outOfRange(formatValue(d) + " (component)");
                out[c] = d;
            }
            return out;
        }
        }
        return {};
    }

    // Walk a table: every key must be in the schema (or be a table on the way to one).
    void walk(const toml::table& t, const std::string& base, const Schema& schema,
              const std::string& shownPrefix, Case& c) const {
        for (const auto& [key, node] : t) {
            std::string path =
                base.empty() ? std::string(key.str()) : base + "." + std::string(key.str());
            std::string shown = shownPrefix + path;
            if (const KeySpec* k = schema.find(path)) {
                auto& e = c.entries_.at(path);
                e.value = convert(node, *k, shown);
                e.origin = at(node, shown);
                e.given = true;
                continue;
            }
            if (const Schema* sub = schema.findArray(path)) {
                auto arr = node.as_array();
                if (!arr || !arr->is_array_of_tables())
                    throw CaseError(shown, fmt::format("{}: {} must be an array of tables ([[{}]])",
                                                       at(node, shown), shown, path));
                auto& list = c.arrays_[path];
                for (std::size_t i = 0; i < arr->size(); ++i) {
                    std::string pre = fmt::format("{}{}[{}].", shownPrefix, path, i);
                    list.push_back(build(*arr->get(i)->as_table(), *sub, pre));
                }
                continue;
            }
            if (auto sub = node.as_table()) {
                bool isPrefix = false;
                for (const auto& p : schema.allPaths())
                    if (p.rfind(path + ".", 0) == 0) isPrefix = true;
                if (isPrefix) {
                    walk(*sub, path, schema, shownPrefix, c);
                    continue;
                }
            }
            std::string near = schema.closest(path);
            throw CaseError(shown, fmt::format("{}: unknown key '{}'; did you mean '{}{}'?",
                                               at(node, shown), shown, shownPrefix, near));
        }
    }

    Case build(const toml::table& t, const Schema& schema, const std::string& shownPrefix) const {
        Case c;
        c.source_ = source;
        c.prefix_ = shownPrefix;
        for (const auto& k : schema.keys()) {
            Case::Entry e;
            e.spec = &k;
            e.value = k.fallback;
            e.origin = "default";
            c.entries_.emplace(k.path, e);
            c.order_.push_back(k.path);
        }
        walk(t, "", schema, shownPrefix, c);
        for (const auto& k : schema.keys()) {
            const auto& e = c.entries_.at(k.path);
            if (k.required && !e.given)
                throw CaseError(shownPrefix + k.path,
                                fmt::format("{}: missing required key '{}' ({}{}; allowed {})",
                                            source, shownPrefix + k.path, k.doc,
                                            k.unit.empty() ? "" : ", in " + k.unit, k.rangeText()));
        }
        // Stable, readable order for `info`: sections in declaration order.
        return c;
    }
};

static void applyOverride(toml::table& root, const std::string& assignment) {
    auto eq = assignment.find('=');
    if (eq == std::string::npos || eq == 0)
        throw CaseError(assignment, fmt::format("--set {}: expected key=value", assignment));
    std::string key = assignment.substr(0, eq);
    std::string value = assignment.substr(eq + 1);
    key.erase(key.find_last_not_of(" \t") + 1);
    toml::table parsed;
    try {
        parsed = toml::parse("v = " + value, std::string_view("--set"));
    } catch (const toml::parse_error&) {
        // A bare word (--set surface.mode=plic) is meant as a string.
        parsed = toml::parse("v = \"" + value + "\"", std::string_view("--set"));
    }
    toml::table* t = &root;
    std::size_t start = 0;
    for (;;) {
        auto dot = key.find('.', start);
        std::string part =
            key.substr(start, dot == std::string::npos ? std::string::npos : dot - start);
        if (dot == std::string::npos) {
            t->insert_or_assign(part, *parsed.get("v"));
            return;
        }
        auto* next = t->get(part);
        if (!next) {
            t->insert(part, toml::table{});
            next = t->get(part);
        }
        if (!next->is_table())
            throw CaseError(key, fmt::format("--set {}: '{}' is not a table", assignment, part));
        t = next->as_table();
        start = dot + 1;
    }
}

Case parseCase(const std::string& text, const std::string& sourceName, const Schema& schema,
               const std::vector<std::string>& overrides,
               const std::vector<std::string>& overrideOrigins) {
    toml::table root;
    try {
        root = toml::parse(text, std::string_view(sourceName));
    } catch (const toml::parse_error& e) {
        throw CaseError("", fmt::format("{}:{}: TOML syntax error: {}", sourceName,
                                        e.source().begin.line, e.description()));
    }
    CaseBuilder b{sourceName, {}};
    for (std::size_t i = 0; i < overrides.size(); ++i) {
        const std::string& o = overrides[i];
        applyOverride(root, o);
        std::string key = o.substr(0, o.find('='));
        key.erase(key.find_last_not_of(" \t") + 1);
        b.overridden.emplace_back(key, i < overrideOrigins.size() ? overrideOrigins[i] : "--set");
    }
    return b.build(root, schema, "");
}

toml::table readTomlFile(const std::filesystem::path& file, const std::string& what) {
    try {
        return toml::parse_file(file.string());
    } catch (const toml::parse_error& e) {
        throw CaseError("", fmt::format("{}:{}: TOML syntax error: {}", file.string(),
                                        e.source().begin.line, e.description()));
    } catch (const std::exception&) {
        throw CaseError("", fmt::format("cannot read {} '{}'", what, file.string()));
    }
}

Case loadCase(const std::filesystem::path& file, const Schema& schema,
              const std::vector<std::string>& overrides,
              const std::vector<std::string>& overrideOrigins) {
    std::ifstream in(file);
    if (!in) throw CaseError("", fmt::format("cannot read case file '{}'", file.string()));
    std::stringstream ss;
    ss << in.rdbuf();
    return parseCase(ss.str(), file.string(), schema, overrides, overrideOrigins);
}

} // namespace granula
