#include "app/study.hpp"

#include "app/case_types.hpp"
#include "core/error.hpp"

#include <fmt/format.h>

#include <cmath>
#include <toml++/toml.h>

#include <algorithm>
#include <cctype>
#include <sstream>

namespace granula {

std::vector<std::string> StudyRun::overrides() const {
    std::vector<std::string> o;
    for (const auto& [k, v] : values) o.push_back(k + "=" + v);
    return o;
}

namespace {

// toml++'s own text of a value (a string quoted and escaped).
std::string printed(const toml::node& n) {
    std::ostringstream s;
    n.visit([&](const auto& v) { s << v; });
    return s.str();
}

std::string tomlText(const toml::node& n) {
    // Numbers as a person writes them (0.00707, not 0.0070699999999999999): they name the runs.
    if (auto f = n.as_floating_point()) {
        std::string t = fmt::format("{:.12g}", f->get());
        if (t.find_first_of(".eEn") == std::string::npos) t += ".0";
        return t;
    }
    if (auto t = n.as_string()) return t->get(); // plic, not 'plic': names and tables
    if (auto a = n.as_array()) {
        // Each element as a number is written, so that a vector's run name stays short.
        std::string t = "[";
        for (std::size_t i = 0; i < a->size(); ++i) {
            const toml::node& e = *a->get(i);
            t += (i ? ", " : "") + (e.is_string() ? printed(e) : tomlText(e));
        }
        return t + "]";
    }
    return printed(n);
}

// A short, filesystem-safe name for one value: the last part of the key and the value.
std::string dirPart(const std::string& key, const std::string& value) {
    std::string leaf = key.substr(key.rfind('.') + 1);
    // Other characters become one '_' a run ("[1e-05, 2e-05]" gives 1e-05_2e-05).
    std::string v;
    for (char c : value) {
        const bool kept =
            std::isalnum(static_cast<unsigned char>(c)) || c == '.' || c == '-' || c == '+';
        if (kept)
            v += c;
        else if (!v.empty() && v.back() != '_')
            v += '_';
    }
    while (!v.empty() && v.back() == '_') v.pop_back();
    return leaf + "-" + v;
}

std::string where(const toml::node& n, const std::filesystem::path& file) {
    return fmt::format("{}:{}", file.string(), n.source().begin.line);
}

} // namespace

Study readStudy(const std::filesystem::path& file, const std::vector<std::string>& set) {
    Study st;
    st.file = file;
    const toml::table t = readTomlFile(file, "study file");
    for (const auto& [k, v] : t) {
        const std::string key(k.str());
        if (key != "study" && key != "axes" && key != "rows" && key != "plot" && key != "fixed")
            throw CaseError(key, fmt::format("{}: unknown table '{}'; a study has [study], [axes] "
                                             "or [[rows]], [fixed] and [plot]",
                                             where(v, file), key));
    }
    const auto* study = t["study"].as_table();
    if (!study) throw CaseError("study", fmt::format("{}: missing table [study]", file.string()));
    for (const auto& [k, v] : *study)
        if (k.str() != "base" && k.str() != "title")
            throw CaseError(
                "study." + std::string(k.str()),
                fmt::format("{}: unknown key 'study.{}'; valid: study.base, study.title",
                            where(v, file), k.str()));
    auto base = (*study)["base"].value<std::string>();
    if (!base)
        throw CaseError(
            "study.base",
            fmt::format(
                "{}: missing required key 'study.base' (the base case file, relative to the study)",
                file.string()));
    st.baseCase = file.parent_path() / *base;
    if (!std::filesystem::exists(st.baseCase))
        throw CaseError("study.base", fmt::format("{}: study.base = \"{}\": no such file {}",
                                                  file.string(), *base, st.baseCase.string()));
    st.title = (*study)["title"].value_or(file.stem().string());

    const auto* axes = t["axes"].as_table();
    const auto* rows = t["rows"].as_array();
    if (!!axes == !!rows)
        throw CaseError("axes",
                        fmt::format("{}: give either [axes] (a grid) or [[rows]] (explicit runs)",
                                    file.string()));
    if (axes) {
        std::vector<std::pair<std::string, std::vector<std::string>>> grid;
        std::vector<std::vector<std::string>> gridOrigins;
        for (const auto& [k, v] : *axes) {
            const std::string key(k.str());
            const auto* list = v.as_array();
            if (!list)
                throw CaseError(key, fmt::format("{}: axis '{}' must be a list of values",
                                                 where(v, file), key));
            if (list->empty())
                throw CaseError(key,
                                fmt::format("{}: axis '{}' is an empty list", where(v, file), key));
            std::vector<std::string> values;
            for (const auto& e : *list) values.push_back(tomlText(e));
            grid.emplace_back(key, values);
            std::vector<std::string> at;
            for (const auto& e : *list) at.push_back(where(e, file));
            gridOrigins.push_back(at);
            st.keys.push_back(key);
        }
        if (grid.empty())
            throw CaseError("axes", fmt::format("{}: [axes] names no key", file.string()));
        std::vector<std::size_t> at(grid.size(), 0);
        for (;;) {
            StudyRun run;
            for (std::size_t a = 0; a < grid.size(); ++a) {
                run.values.emplace_back(grid[a].first, grid[a].second[at[a]]);
                run.origins.push_back(gridOrigins[a][at[a]]);
                run.name +=
                    (run.name.empty() ? "" : "__") + dirPart(grid[a].first, grid[a].second[at[a]]);
            }
            st.runs.push_back(run);
            std::size_t a = grid.size();
            while (a > 0 && ++at[a - 1] == grid[a - 1].second.size()) at[--a] = 0;
            if (a == 0) break;
        }
    } else {
        for (std::size_t i = 0; i < rows->size(); ++i) {
            const auto* row = rows->get(i)->as_table();
            if (!row || row->empty())
                throw CaseError("rows", fmt::format("{}: rows[{}] is empty", file.string(), i));
            StudyRun run;
            for (const auto& [k, v] : *row) {
                const std::string key(k.str());
                run.values.emplace_back(key, tomlText(v));
                run.origins.push_back(where(v, file));
                run.name += (run.name.empty() ? "" : "__") + dirPart(key, tomlText(v));
                if (std::find(st.keys.begin(), st.keys.end(), key) == st.keys.end())
                    st.keys.push_back(key);
            }
            st.runs.push_back(run);
        }
    }
    // [fixed]: case keys set the same way in every run (not part of the run names).
    if (const auto* fixed = t["fixed"].as_table()) {
        std::vector<std::pair<std::string, std::string>> common;
        std::vector<std::string> at;
        for (const auto& [k, v] : *fixed) {
            const std::string key(k.str());
            if (v.is_table())
                throw CaseError(key, fmt::format("{}: [fixed] takes dotted keys in quotes, e.g. "
                                                 "\"drag.enabled\" = true",
                                                 where(v, file)));
            // Set after the axes, it would win over them in every run, under the axes' names.
            if (std::find(st.keys.begin(), st.keys.end(), key) != st.keys.end())
                throw CaseError(key,
                                fmt::format("{}: [fixed] sets '{}', which the study varies "
                                            "({}); give it in one place",
                                            where(v, file), key, axes ? "[axes]" : "[[rows]]"));
            common.emplace_back(key, tomlText(v));
            at.push_back(where(v, file));
        }
        for (auto& run : st.runs) {
            run.values.insert(run.values.end(), common.begin(), common.end());
            run.origins.insert(run.origins.end(), at.begin(), at.end());
        }
        for (const auto& [k, v] : common) st.fixed.push_back(k);
    }
    // --set key=value: like [fixed], given on the command line (e.g. a reduced study).
    for (const std::string& kv : set) {
        const auto eq = kv.find('=');
        if (eq == std::string::npos || eq == 0)
            throw CaseError("--set", fmt::format("--set {}: expected key=value", kv));
        const std::string key = kv.substr(0, eq), value = kv.substr(eq + 1);
        if (std::find(st.keys.begin(), st.keys.end(), key) != st.keys.end())
            throw CaseError(key, fmt::format("--set {}: '{}' is an axis of the study {}", kv, key,
                                             file.string()));
        for (auto& run : st.runs)
            run.values.emplace_back(key, value), run.origins.push_back("--set");
        st.fixed.push_back(key);
        st.commandLineSet.push_back(kv);
    }
    if (const auto* plot = t["plot"].as_table()) {
        st.hasPlot = true;
        for (const auto& [k, v] : *plot) {
            const std::string key(k.str());
            if (key == "x")
                st.plot.x = v.value_or(std::string());
            else if (key == "x_reference")
                st.plot.xReference = v.value_or(1.0);
            else if (key == "x_label")
                st.plot.xLabel = v.value_or(std::string());
            else if (key == "lines")
                st.plot.lines = v.value_or(std::string());
            else if (key == "lines_reference")
                st.plot.linesReference = v.value_or(1.0);
            else if (key == "lines_label")
                st.plot.linesLabel = v.value_or(std::string());
            else if (key == "y")
                st.plot.y = v.value_or(std::string());
            else
                throw CaseError("plot." + key,
                                fmt::format("{}: unknown key 'plot.{}'; valid: x, x_reference, "
                                            "x_label, lines, lines_reference, lines_label, y",
                                            where(v, file), key));
        }
        for (const auto& [name, key] :
             {std::pair{"plot.x", st.plot.x}, std::pair{"plot.lines", st.plot.lines}})
            if (!key.empty() && std::find(st.keys.begin(), st.keys.end(), key) == st.keys.end())
                throw CaseError(name, fmt::format("{}: {} = \"{}\" is not one of the study's axes",
                                                  file.string(), name, key));
        if (st.plot.x.empty())
            throw CaseError("plot.x",
                            fmt::format("{}: [plot] needs x, one of the axes", file.string()));
    }
    // Run names come from the last part of each key: two runs must not share a directory.
    for (std::size_t i = 0; i < st.runs.size(); ++i)
        for (std::size_t j = 0; j < i; ++j)
            if (st.runs[i].name == st.runs[j].name)
                throw CaseError(st.keys.empty() ? "axes" : st.keys.front(),
                                fmt::format("{}: two runs would share the name {} (keys with the "
                                            "same last part, or a repeated row)",
                                            file.string(), st.runs[i].name));
    // Check every run against the base case's schema before anything runs.
    for (auto& run : st.runs) {
        Schema schema;
        try {
            // Its values are placed on the study's lines (or the sweep's --set) in messages.
            const auto [type, c] = readCaseFile(st.baseCase, run.overrides(), schema, run.origins);
            const double w = type->work ? type->work(c) : 1.0;
            run.work = std::isfinite(w) && w > 0 ? w : 1.0;
        } catch (const CaseError& e) {
            throw CaseError(e.key(),
                            fmt::format("study {}, run {}: {}", file.string(), run.name, e.what()));
        }
    }
    return st;
}

} // namespace granula
