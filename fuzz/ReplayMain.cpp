// gbt_fuzz_replay <regressions dir>: runs every file of <dir>/scene, <dir>/plan, <dir>/mesh and
// <dir>/problem through the check its fuzz target uses; exit 0 if every answer was correct, 1
// otherwise.
#include "FuzzEntry.h"

#include <algorithm>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <iterator>
#include <vector>

int main(int argc, char **argv)
{
    namespace fs = std::filesystem;
    if (argc != 2)
    {
        std::cerr << "usage: gbt_fuzz_replay <regressions dir>\n";
        return 2;
    }
    using Check = std::string (*)(const std::uint8_t *, std::size_t);
    const std::vector<std::pair<std::string, Check>> targets{{"scene", gbt::fuzz::checkScene},
                                                             {"plan", gbt::fuzz::checkPlan},
                                                             {"mesh", gbt::fuzz::checkMesh},
                                                             {"problem", gbt::fuzz::checkProblem}};
    int failures = 0, inputs = 0;
    for (const auto &[name, check] : targets)
    {
        const fs::path dir = fs::path(argv[1]) / name;
        if (!fs::is_directory(dir))
            continue;
        std::vector<fs::path> files;
        for (const auto &entry : fs::directory_iterator(dir))
            if (entry.is_regular_file())
                files.push_back(entry.path());
        std::sort(files.begin(), files.end());
        for (const fs::path &file : files)
        {
            std::ifstream in(file, std::ios::binary);
            const std::vector<char> bytes((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
            const std::string problem = check(reinterpret_cast<const std::uint8_t *>(bytes.data()), bytes.size());
            ++inputs;
            if (!problem.empty())
            {
                ++failures;
                std::cerr << name << "/" << file.filename().string() << ": " << problem << '\n';
            }
        }
    }
    std::cerr << "gbt_fuzz_replay: " << inputs << " inputs, " << failures << " wrong answers\n";
    return failures == 0 ? 0 : 1;
}
