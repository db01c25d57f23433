// gbt_bench entry point: fixes OMPL's seed (before any ompl::RNG exists) and silences OMPL's
// informational messages, then runs Google Benchmark as BENCHMARK_MAIN() would.
#include <benchmark/benchmark.h>
#include <ompl/util/Console.h>
#include <ompl/util/RandomNumbers.h>

int main(int argc, char **argv)
{
    ompl::RNG::setSeed(1);
    ompl::msg::setLogLevel(ompl::msg::LOG_WARN);
    benchmark::Initialize(&argc, argv);
    if (benchmark::ReportUnrecognizedArguments(argc, argv))
        return 1;
    benchmark::RunSpecifiedBenchmarks();
    benchmark::Shutdown();
    return 0;
}
