// What the subcommands share: provenance, known names, validation, planner parameters.
#include "CliSupport.h"

#include "GbtBuildInfo.h"
#include "gbt/belief/BeliefMetric.h"
#include "gbt/io/SceneProblem.h"
#include "gbt/planning/PlannerFactory.h"
#include "gbt/risk/ChanceChecker.h"

#include <algorithm>
#include <cerrno>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <fcntl.h>
#include <filesystem>
#include <iostream>
#include <map>
#include <ompl/base/GenericParam.h>
#include <ompl/base/SpaceInformation.h>
#include <stdexcept>
#include <system_error>
#include <unistd.h>

namespace gbt::cli
{
namespace fs = std::filesystem;

std::string gbtVersion()
{
    return GBT_VERSION;
}

std::string gitRevision()
{
    return GBT_GIT_REVISION;
}

io::Provenance provenance(const io::Scene &scene)
{
    return io::sceneProvenance(scene, gbtVersion(), gitRevision());
}

const std::vector<std::string> &plannerNameList()
{
    return planning::plannerNames();
}

const std::vector<std::string> &metricNameList()
{
    static const std::vector<std::string> names = belief::metricNamesAndAliases();
    return names;
}

const std::vector<std::string> &checkerNameList()
{
    static const std::vector<std::string> names = risk::checkerNames();
    return names;
}

std::string joinNames(const std::vector<std::string> &names)
{
    std::string s;
    for (const std::string &n : names)
        s += (s.empty() ? "" : ", ") + n;
    return s;
}

void requireKnown(const std::string &option, const std::string &kind, const std::string &value,
                  const std::vector<std::string> &names)
{
    if (std::find(names.begin(), names.end(), value) == names.end())
        throw std::invalid_argument(option + ": unknown " + kind + " '" + value + "' (known: " + joinNames(names) +
                                    ")");
}

namespace
{
bool writableDir(const fs::path &dir)
{
    std::error_code ec;
    return fs::is_directory(dir, ec) && access(dir.c_str(), W_OK | X_OK) == 0;
}

fs::path folderOf(const fs::path &path)
{
    const fs::path parent = fs::absolute(path).parent_path();
    return parent.empty() ? fs::path(".") : parent;
}
} // namespace

void requireWritable(const std::string &option, const std::string &path)
{
    std::error_code ec;
    if (fs::is_directory(path, ec))
        throw std::invalid_argument(option + ": '" + path + "' is a folder, not a file");
    // Opening the file for writing is the test (permissions alone pass a read-only file system,
    // or /proc, which refuses new files even to root): an existing file is opened without
    // truncating it, a new one is created and removed again.
    const bool existed = fs::exists(fs::symlink_status(path, ec));
    const int fd = existed ? ::open(path.c_str(), O_WRONLY | O_NONBLOCK | O_CLOEXEC)
                           : ::open(path.c_str(), O_WRONLY | O_CREAT | O_EXCL | O_CLOEXEC, 0666);
    if (fd < 0)
    {
        const std::string reason = std::strerror(errno);
        if (!existed && !writableDir(folderOf(path)))
            throw std::invalid_argument(option + ": cannot write '" + path + "' (the folder " +
                                        folderOf(path).string() + " does not exist or is not writable)");
        throw std::invalid_argument(option + ": cannot write '" + path + "' (" + reason + ")");
    }
    ::close(fd);
    if (!existed)
        ::unlink(path.c_str());
}

void requireWritableDir(const std::string &option, const std::string &path)
{
    std::error_code ec;
    const fs::path target = fs::absolute(path);
    if (fs::exists(target, ec) && !fs::is_directory(target, ec))
        throw std::invalid_argument(option + ": '" + path + "' is a file, not a folder");
    fs::path existing = target;
    while (!fs::exists(existing, ec) && existing.has_parent_path() && existing.parent_path() != existing)
        existing = existing.parent_path();
    if (!writableDir(existing))
        throw std::invalid_argument(option + ": cannot create or write the folder '" + path + "' (" +
                                    existing.string() + " is not a writable folder)");
    // The test: the missing folders are created and a file in the folder, then whatever the test
    // made is removed again.
    fs::path made;
    ec.clear();
    if (existing != target)
    {
        made = existing / *target.lexically_relative(existing).begin();
        fs::create_directories(target, ec);
    }
    const fs::path probe = target / (".gbt-write-test-" + std::to_string(::getpid()));
    const int fd = ec ? -1 : ::open(probe.c_str(), O_WRONLY | O_CREAT | O_EXCL | O_CLOEXEC, 0666);
    const std::string reason = ec ? ec.message() : std::strerror(errno);
    if (fd >= 0)
    {
        ::close(fd);
        ::unlink(probe.c_str());
    }
    if (!made.empty())
        fs::remove_all(made, ec);
    if (fd < 0)
        throw std::invalid_argument(option + ": cannot create or write the folder '" + path + "' (" + reason + ")");
}

void checkPlanScene(const io::Provenance &plan, const std::string &planPath, const io::Scene &scene, bool force)
{
    const io::Provenance now = provenance(scene);
    if (plan.sceneHash.empty())
    {
        std::cerr << "gbt: warning: " << planPath
                  << " records no scene hash (written before plans had provenance); cannot check that it was "
                     "planned on "
                  << scene.sourcePath << '\n';
        return;
    }
    if (plan.sceneHash == now.sceneHash)
        return;
    const std::string message = "the plan " + planPath + " was planned on " + plan.scenePath + " (scene hash " +
                                plan.sceneHash + "), not on " + now.scenePath + " (scene hash " +
                                (now.sceneHash.empty() ? std::string("none") : now.sceneHash) + ")";
    if (!force)
        throw std::invalid_argument(message + "; give the scene it was planned on, or --force to use it anyway");
    std::cerr << "gbt: warning: " << message << " (--force: going on)\n";
}

std::vector<PlannerParam> parsePlannerParams(const std::vector<std::string> &items)
{
    std::vector<PlannerParam> out;
    for (const std::string &item : items)
    {
        const auto eq = item.find('=');
        if (eq == std::string::npos || eq == 0 || eq + 1 == item.size())
            throw std::invalid_argument("--param: expected name=value, got '" + item + "'");
        out.emplace_back(item.substr(0, eq), item.substr(eq + 1));
    }
    return out;
}

std::unique_ptr<planning::BeliefProblem> makeProblem(const io::Scene &scene)
{
    problem::ProblemDescription description = io::problemDescription(scene);
    try
    {
        return std::make_unique<planning::BeliefProblem>(std::move(description));
    }
    catch (const planning::SetupError &e)
    {
        throw io::SceneError(scene.sourcePath, e.key(), e.reason());
    }
}

void applyPlannerParams(ompl::base::Planner &planner, const std::vector<PlannerParam> &params,
                        const std::string &origin)
{
    for (const auto &[name, value] : params)
    {
        try
        {
            planning::setPlannerParam(planner, name, value);
        }
        catch (const std::invalid_argument &e)
        {
            throw std::invalid_argument(origin + ": " + e.what());
        }
    }
}

std::vector<PlannerParam> plannerParams(const ompl::base::Planner &planner)
{
    std::map<std::string, std::string> all;
    planner.params().getParams(all);
    planner.getSpaceInformation()->params().getParams(all);
    return {all.begin(), all.end()};
}

std::string seconds(double s)
{
    char buf[64];
    std::snprintf(buf, sizeof buf, "%.3f", s);
    return buf;
}

std::string solvedText(bool exact, bool anyPath)
{
    return exact ? "solved" : anyPath ? "not solved (approximate path only)" : "not solved (no path)";
}
} // namespace gbt::cli
