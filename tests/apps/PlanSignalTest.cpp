// gbt plan stopped by SIGINT or SIGTERM: it writes the plan found so far and exits 0 or 3.
#include "support/TempDir.h"

#include <cerrno>
#include <csignal>
#include <filesystem>
#include <fstream>
#include <gtest/gtest.h>
#include <nlohmann/json.hpp>
#include <poll.h>
#include <spawn.h>
#include <string>
#include <sys/wait.h>
#include <unistd.h>
#include <vector>

extern char **environ;

namespace
{
namespace fs = std::filesystem;

/// What a gbt plan run that received \a signal printed and how it ended.
struct Stopped
{
    int status{0};
    std::string output;
};

/// Appends what \a fd has to \a out; false at end of file. Waits at most \a ms for data.
bool drain(int fd, std::string &out, int ms)
{
    pollfd p{fd, POLLIN, 0};
    if (poll(&p, 1, ms) <= 0)
        return true;
    char buffer[4096];
    const ssize_t n = read(fd, buffer, sizeof buffer);
    if (n < 0)
        return errno == EINTR || errno == EAGAIN;
    out.append(buffer, static_cast<std::size_t>(n));
    return n > 0;
}

/// Starts gbt with \a args (stdout and stderr into a pipe, SIGINT and SIGTERM at their default
/// dispositions), waits until it has announced planning (the handlers are installed before that
/// line), sends \a signal and collects the output until it exits.
Stopped planAndSignal(const std::vector<std::string> &args, int signal)
{
    int pipeFds[2];
    if (pipe(pipeFds) != 0)
        throw std::runtime_error("pipe failed");
    posix_spawn_file_actions_t actions;
    posix_spawn_file_actions_init(&actions);
    posix_spawn_file_actions_adddup2(&actions, pipeFds[1], STDOUT_FILENO);
    posix_spawn_file_actions_adddup2(&actions, pipeFds[1], STDERR_FILENO);
    posix_spawn_file_actions_addclose(&actions, pipeFds[0]);
    posix_spawn_file_actions_addclose(&actions, pipeFds[1]);
    posix_spawnattr_t attributes;
    posix_spawnattr_init(&attributes);
    sigset_t defaults;
    sigemptyset(&defaults);
    sigaddset(&defaults, SIGINT);
    sigaddset(&defaults, SIGTERM);
    posix_spawnattr_setsigdefault(&attributes, &defaults);
    sigset_t none;
    sigemptyset(&none);
    posix_spawnattr_setsigmask(&attributes, &none);
    posix_spawnattr_setflags(&attributes, POSIX_SPAWN_SETSIGDEF | POSIX_SPAWN_SETSIGMASK);
    std::vector<std::string> argv{GBT_CLI};
    argv.insert(argv.end(), args.begin(), args.end());
    std::vector<char *> cargv;
    for (auto &a : argv)
        cargv.push_back(a.data());
    cargv.push_back(nullptr);
    pid_t pid = 0;
    const int spawned = posix_spawn(&pid, GBT_CLI, &actions, &attributes, cargv.data(), environ);
    posix_spawn_file_actions_destroy(&actions);
    posix_spawnattr_destroy(&attributes);
    close(pipeFds[1]);
    if (spawned != 0)
    {
        close(pipeFds[0]);
        throw std::runtime_error("cannot start " + std::string(GBT_CLI));
    }
    Stopped result;
    // Loading and building the problem take what they take: wait for the announcement, or the end.
    bool open = true;
    while (open && result.output.find("gbt: planning '") == std::string::npos)
        open = drain(pipeFds[0], result.output, 1000);
    if (open)
        kill(pid, signal);
    while (open)
        open = drain(pipeFds[0], result.output, 1000);
    close(pipeFds[0]);
    while (waitpid(pid, &result.status, 0) < 0 && errno == EINTR)
    {
    }
    return result;
}

/// Plans env2_narrow_passage for a day with no iteration limit, stops it with \a signal and
/// checks that it wrote a plan file that agrees with its exit code.
void stopsAndWritesThePlan(int signal, const std::string &tag)
{
    const fs::path dir = gbt::test::tempPath("gbt_plan_signal_" + tag);
    fs::create_directories(dir);
    const fs::path json = dir / "p.json", svg = dir / "p.svg", trajectory = dir / "p.csv";
    for (const auto &f : {json, svg, trajectory})
        fs::remove(f);
    const Stopped r = planAndSignal({"plan", std::string(GBT_SOURCE_DIR) + "/examples/scenes/env2_narrow_passage.yaml",
                                     "--time", "86400", "--seed", "3", "--out", json.string(), "--svg", svg.string(),
                                     "--trajectory", trajectory.string()},
                                    signal);
    ASSERT_TRUE(WIFEXITED(r.status)) << "killed by signal " << (WIFSIGNALED(r.status) ? WTERMSIG(r.status) : 0) << "\n"
                                     << r.output;
    const int code = WEXITSTATUS(r.status);
    ASSERT_TRUE(code == 0 || code == 3) << code << "\n" << r.output;
    EXPECT_NE(r.output.find(tag + ": planning stopped"), std::string::npos) << r.output;
    ASSERT_TRUE(fs::exists(json)) << r.output;
    std::ifstream in(json);
    const auto j = nlohmann::json::parse(in);
    // Exit 0 exactly when the plan written is solved (an exact solution), 3 otherwise.
    EXPECT_EQ(j.at("solved").get<bool>(), code == 0) << j.at("status");
    EXPECT_EQ(j.at("status") == "exact", code == 0) << j.at("status");
    EXPECT_TRUE(fs::exists(svg)) << r.output;
    EXPECT_TRUE(fs::exists(trajectory)) << r.output;
}
} // namespace

TEST(PlanSignalTest, SigintStopsPlanningAndWritesThePlanSoFar)
{
    stopsAndWritesThePlan(SIGINT, "SIGINT");
}

TEST(PlanSignalTest, SigtermStopsPlanningAndWritesThePlanSoFar)
{
    stopsAndWritesThePlan(SIGTERM, "SIGTERM");
}
