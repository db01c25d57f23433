/// \file Registry.h
/// \brief A named list of entries (checkers, metrics, planners): the one shape of gbt's registries.
#pragma once

#include "gbt/util/Names.h"

#include <algorithm>
#include <stdexcept>
#include <string>
#include <type_traits>
#include <utility>
#include <vector>

namespace gbt::util
{
/// \brief True if \a Info has a member \c aliases (a list of other names that find() accepts).
template <class Info, class = void> struct HasAliases : std::false_type
{
};
/// \brief True if \a Info has a member \c aliases (a list of other names that find() accepts).
template <class Info>
struct HasAliases<Info, std::void_t<decltype(std::declval<const Info &>().aliases)>> : std::true_type
{
};

/// \brief An ordered list of entries, each with a \c name and a \c description (and optionally
/// \c aliases, other names that find() accepts). The first entry is the default. The order is the
/// order of names(), of help texts and of the "expected a, b or c" list in at()'s error.
template <class Info> class Registry
{
public:
    /// \brief The registry of \a entries, in that order.
    /// \throws std::logic_error if there is no entry or two entries share a name or an alias.
    explicit Registry(std::vector<Info> entries) : entries_(std::move(entries))
    {
        if (entries_.empty())
            throw std::logic_error("a registry needs at least one entry");
        std::vector<std::string> accepted;
        for (const Info &e : entries_)
        {
            names_.push_back(e.name);
            accepted.push_back(e.name);
            if constexpr (HasAliases<Info>::value)
                accepted.insert(accepted.end(), e.aliases.begin(), e.aliases.end());
        }
        std::sort(accepted.begin(), accepted.end());
        const auto twice = std::adjacent_find(accepted.begin(), accepted.end());
        if (twice != accepted.end())
            throw std::logic_error("registry name '" + *twice + "' is given twice");
    }

    /// \brief Every entry, in order.
    const std::vector<Info> &entries() const { return entries_; }
    /// \brief The first entry.
    typename std::vector<Info>::const_iterator begin() const { return entries_.begin(); }
    /// \brief Past the last entry.
    typename std::vector<Info>::const_iterator end() const { return entries_.end(); }
    /// \brief The names of the entries, in order (without aliases).
    const std::vector<std::string> &names() const { return names_; }
    /// \brief The default: the first entry.
    const Info &defaultEntry() const { return entries_.front(); }

    /// \brief The entry of that name (or alias), nullptr if there is none.
    const Info *find(const std::string &name) const
    {
        for (const Info &e : entries_)
            if (e.name == name || isAlias(e, name))
                return &e;
        return nullptr;
    }

    /// \brief The entry of that name (or alias).
    /// \throws std::invalid_argument "unknown <what> 'name' (expected a, b or c)" if there is none.
    const Info &at(const std::string &name, const std::string &what) const
    {
        if (const Info *e = find(name))
            return *e;
        throw std::invalid_argument("unknown " + what + " '" + name + "' (expected " + listOf(names_) + ")");
    }

private:
    /// \brief True if \a name is one of the aliases of \a e (never, for an Info without aliases).
    static bool isAlias(const Info &e, const std::string &name)
    {
        if constexpr (HasAliases<Info>::value)
            return std::find(e.aliases.begin(), e.aliases.end(), name) != e.aliases.end();
        else
            return false;
    }

    std::vector<Info> entries_;
    std::vector<std::string> names_;
};
} // namespace gbt::util
