#include "support/CacheEnv.h"

#include <cstdlib>

namespace gbt::test
{
std::string testCacheDirectory()
{
    return GBT_TEST_CACHE_DIR;
}

namespace
{
/// Sets GBT_CACHE_DIR during static initialisation, before main() and every test; child
/// processes (the CLI runs) inherit it. A GBT_CACHE_DIR of the caller is overridden too.
const bool cacheDirectorySet = [] { return ::setenv("GBT_CACHE_DIR", GBT_TEST_CACHE_DIR, 1) == 0; }();
} // namespace
} // namespace gbt::test
