// The registry template: names in table order, lookup by name and alias, the default, and the
// error of an unknown name.
#include "gbt/util/Registry.h"

#include <gtest/gtest.h>
#include <stdexcept>
#include <string>
#include <vector>

namespace
{
struct Entry
{
    std::string name;
    std::string description;
    int value{0};
};

struct AliasedEntry
{
    std::string name;
    std::vector<std::string> aliases;
    std::string description;
};

const gbt::util::Registry<Entry> &fruits()
{
    static const gbt::util::Registry<Entry> registry(
        {{"pear", "a pear", 1}, {"apple", "an apple", 2}, {"cherry", "a cherry", 3}});
    return registry;
}

TEST(Registry, NamesKeepTheTableOrderAndTheFirstIsTheDefault)
{
    EXPECT_EQ(fruits().names(), (std::vector<std::string>{"pear", "apple", "cherry"}));
    EXPECT_EQ(fruits().defaultEntry().name, "pear");
    ASSERT_EQ(fruits().entries().size(), 3u);
    EXPECT_EQ(fruits().entries()[1].description, "an apple");
    std::vector<std::string> iterated;
    for (const Entry &e : fruits())
        iterated.push_back(e.name);
    EXPECT_EQ(iterated, fruits().names());
}

TEST(Registry, FindGivesTheEntryOrNullptr)
{
    const Entry *apple = fruits().find("apple");
    ASSERT_NE(apple, nullptr);
    EXPECT_EQ(apple->value, 2);
    EXPECT_EQ(fruits().find("banana"), nullptr);
    EXPECT_EQ(fruits().find(""), nullptr);
    EXPECT_EQ(fruits().find("Apple"), nullptr) << "names are case-sensitive";
    EXPECT_EQ(&fruits().at("cherry", "fruit"), fruits().find("cherry"));
}

TEST(Registry, UnknownNameListsTheKnownOnesInOrder)
{
    try
    {
        fruits().at("banana", "fruit");
        FAIL() << "an unknown name must throw";
    }
    catch (const std::invalid_argument &e)
    {
        EXPECT_STREQ(e.what(), "unknown fruit 'banana' (expected pear, apple or cherry)");
    }
}

TEST(Registry, AliasesAreFoundButNotListed)
{
    const gbt::util::Registry<AliasedEntry> registry({{"wasserstein", {"w2"}, "W2"}, {"euclidean", {"l2"}, "L2"}});
    ASSERT_NE(registry.find("w2"), nullptr);
    EXPECT_EQ(registry.find("w2")->name, "wasserstein");
    EXPECT_EQ(registry.find("l2")->name, "euclidean");
    EXPECT_EQ(registry.names(), (std::vector<std::string>{"wasserstein", "euclidean"}));
    EXPECT_THROW(
        {
            try
            {
                registry.at("w3", "metric");
            }
            catch (const std::invalid_argument &e)
            {
                EXPECT_STREQ(e.what(), "unknown metric 'w3' (expected wasserstein or euclidean)");
                throw;
            }
        },
        std::invalid_argument);
}

TEST(Registry, RefusesAnEmptyTableAndATwiceGivenName)
{
    EXPECT_THROW(gbt::util::Registry<Entry>({}), std::logic_error);
    EXPECT_THROW(gbt::util::Registry<Entry>({{"pear", "a", 1}, {"pear", "b", 2}}), std::logic_error);
    EXPECT_THROW(gbt::util::Registry<AliasedEntry>({{"wasserstein", {"w2"}, "W2"}, {"w2", {}, "other"}}),
                 std::logic_error);
}
} // namespace
