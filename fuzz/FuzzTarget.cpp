// One libFuzzer target: GBT_FUZZ_CHECK names the FuzzEntry.h check it runs. A wrong answer aborts,
// so libFuzzer keeps the input as a crash.
#include "FuzzEntry.h"

#include <cstdio>
#include <cstdlib>

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t *data, std::size_t size)
{
    const std::string problem = gbt::fuzz::GBT_FUZZ_CHECK(data, size);
    if (!problem.empty())
    {
        std::fprintf(stderr, "gbt fuzz finding: %s\n", problem.c_str());
        std::abort();
    }
    return 0;
}
