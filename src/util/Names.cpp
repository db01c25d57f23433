#include "gbt/util/Names.h"

namespace gbt::util
{
std::string listOf(const std::vector<std::string> &names, const std::string &conjunction)
{
    std::string s;
    for (std::size_t i = 0; i < names.size(); ++i)
    {
        if (i > 0)
            s += i + 1 == names.size() ? " " + conjunction + " " : ", ";
        s += names[i];
    }
    return s;
}
} // namespace gbt::util
