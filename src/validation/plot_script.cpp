#include "validation/plot_script.hpp"

#include <fmt/format.h>

#include <cstdlib>
#include <filesystem>

namespace granula {

static std::string shellQuoted(const std::string& s) {
    std::string q(1, '\'');
    for (char c : s) {
        if (c == '\'')
            q.append("'\\''");
        else
            q.push_back(c);
    }
    q.push_back('\'');
    return q;
}

bool runPlotScript(const std::string& script, const std::vector<std::string>& args) {
    std::string python = "python3";
    if (const char* env = std::getenv("GRANULA_PYTHON"); env && *env)
        python = env;
    else if (std::filesystem::exists("/usr/bin/python3"))
        python = "/usr/bin/python3";
    const std::filesystem::path path =
        std::filesystem::path(GRANULA_SOURCE_DIR) / "scripts" / script;
    std::string cmd = shellQuoted(python);
    cmd.append(" ").append(shellQuoted(path.string()));
    for (const auto& a : args) cmd.append(" ").append(shellQuoted(a));
    cmd.append(" 2>&1");
    const int rc = std::system(cmd.c_str());
    if (rc != 0) {
        fmt::print(stderr,
                   "warning: figure skipped ({} exited with {}; needs Python 3 with "
                   "matplotlib)\n",
                   script, rc);
        return false;
    }
    return true;
}

} // namespace granula
