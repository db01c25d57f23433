// The gbt command line: plans chance-constrained paths in Gaussian belief space.
#include "Commands.h"

#include "GbtBuildInfo.h"
#include "gbt/io/Scene.h"

#include <iostream>
#include <ompl/util/Console.h>
#include <stdexcept>
#include <string>

using namespace gbt::cli;

namespace
{
/// \brief What `gbt --version` prints: gbt's version and git revision (captured when the build was
/// configured; "unknown" outside a git checkout, "-dirty" for uncommitted changes then) and the
/// versions of the libraries it was built with.
std::string versionText()
{
    return std::string("gbt ") + GBT_VERSION + " (git " + GBT_GIT_REVISION + ", " + GBT_BUILD_TYPE +
           ")\nbuilt with OMPL " + GBT_OMPL_VERSION + ", FCL " + GBT_FCL_VERSION + ", CGAL " + GBT_CGAL_VERSION +
           ", assimp " + GBT_ASSIMP_VERSION + ", Eigen " + GBT_EIGEN_VERSION;
}

const char *const kExitCodes =
    "Exit codes: 0 solved (or success), 1 any other failure, 2 bad input (the message "
    "names the file, the key and the reason), 3 no solution in the time given, 4 (simulate) "
    "the plan does not keep its promise.\nFormats: docs/scene-format.md, docs/plan-format.md "
    "and docs/bench-format.md in the source tree (share/doc/gbt when installed).";
/// \brief Shows each option's default in the help ("--out TEXT=plan.json"), except the "not given"
/// markers of options whose default is the scene's or the study's own value: -1, an empty list,
/// and 0 for the options that override a study value.
void showDefaults(CLI::App &app)
{
    for (CLI::Option *option : app.get_options())
    {
        if (option->get_type_size() == 0 || option->get_positional())
            continue; // flags and positionals: nothing to show
        option->capture_default_str();
        const std::string value = option->get_default_str();
        const bool overrides = option->get_description().rfind("Override", 0) == 0;
        if (value == "-1" || value == "-1.0" || value == "[]" || (overrides && value == "0"))
            option->default_str("");
    }
}
} // namespace

int main(int argc, char **argv)
{
    CLI::App app{"gbt: chance-constrained motion planning in Gaussian belief space"};
    app.require_subcommand(0, 1);
    // Options of the top level (-v) are also accepted after the subcommand: `gbt plan -v`.
    app.fallthrough();
    app.set_version_flag("--version", versionText());
    app.footer(kExitCodes);
    bool verbose = false;
    app.add_flag("-v,--verbose", verbose, "Show OMPL's log messages");

    const std::vector<Command> commands{
        addPlanCommand(app),  addSimulateCommand(app),  addCheckCommand(app),
        addBenchCommand(app), addDecomposeCommand(app),
    };
    for (const Command &c : commands)
    {
        c.app->footer(kExitCodes);
        showDefaults(*c.app);
        // CLI11 reads "-5" into an unsigned option as 2^64 - 5: refuse negative values instead.
        const CLI::Validator nonNegative(
            [](std::string &value)
            { return value.rfind('-', 0) == 0 ? "must not be negative (got " + value + ")" : ""; },
            "", "");
        for (CLI::Option *option : c.app->get_options())
            if (option->get_type_name() == "UINT")
                option->check(nonNegative);
    }

    try
    {
        app.parse(argc, argv);
    }
    catch (const CLI::ParseError &e)
    {
        const int code = app.exit(e);
        return code == 0 ? kSolved : kBadInput;
    }
    ompl::msg::setLogLevel(verbose ? ompl::msg::LOG_INFO : ompl::msg::LOG_WARN);

    try
    {
        for (const Command &c : commands)
            if (*c.app)
                return c.run();
        // No subcommand: the help (`gbt plan` plans the bundled default scene).
        std::cout << app.help();
        return kSolved;
    }
    catch (const gbt::io::SceneError &e)
    {
        std::cerr << "gbt: error: " << e.what() << '\n';
        return kBadInput;
    }
    catch (const std::invalid_argument &e)
    {
        std::cerr << "gbt: error: " << e.what() << '\n';
        return kBadInput;
    }
    catch (const std::exception &e)
    {
        std::cerr << "gbt: error: " << e.what() << '\n';
        return kFailure;
    }
}
