/// \file CacheEnv.h
/// \brief The decomposition cache of the test run: GBT_CACHE_DIR is set, before any test runs, to a
/// directory in the build tree, so that neither the tests nor the gbt runs they start read or write
/// the user's ~/.cache/gbt.
#pragma once

#include <string>

namespace gbt::test
{
/// \brief The test run's cache directory (GBT_TEST_CACHE_DIR, in the build tree).
std::string testCacheDirectory();
} // namespace gbt::test
