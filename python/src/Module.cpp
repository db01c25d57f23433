/// \file Module.cpp
/// \brief The extension gbt._gbt: exceptions, logging and the bindings of the other files.
#include "Module.h"

#include "gbt/geometry/TriangleMesh.h"

#include <ompl/util/Console.h>

namespace gbt::python
{
namespace
{
/// \brief Registers gbt.SceneError (a ValueError with .key and .reason) and gbt.MeshError (a
/// ValueError with .file and .reason); the other exceptions map as in pybind11 (std::invalid_argument and
/// std::domain_error: ValueError, std::runtime_error: RuntimeError). The messages are the CLI's.
void bindErrors(py::module_ &m)
{
    // Leaked on purpose: the types live as long as the interpreter.
    static const py::handle sceneError = py::exception<io::SceneError>(m, "SceneError", PyExc_ValueError).release();
    static const py::handle meshError = py::exception<geometry::MeshError>(m, "MeshError", PyExc_ValueError).release();
    py::register_exception_translator(
        [](std::exception_ptr p)
        {
            try
            {
                if (p)
                    std::rethrow_exception(p);
            }
            catch (const io::SceneError &e)
            {
                py::object error = sceneError(e.what());
                error.attr("key") = e.key();
                error.attr("reason") = e.reason();
                PyErr_SetObject(sceneError.ptr(), error.ptr());
            }
            catch (const geometry::MeshError &e)
            {
                py::object error = meshError(e.what());
                error.attr("file") = e.file();
                error.attr("reason") = e.reason();
                PyErr_SetObject(meshError.ptr(), error.ptr());
            }
        });
}

void setLogLevel(const std::string &level)
{
    static const std::pair<const char *, ompl::msg::LogLevel> levels[] = {{"debug", ompl::msg::LOG_DEBUG},
                                                                          {"info", ompl::msg::LOG_INFO},
                                                                          {"warn", ompl::msg::LOG_WARN},
                                                                          {"error", ompl::msg::LOG_ERROR},
                                                                          {"none", ompl::msg::LOG_NONE}};
    for (const auto &[name, value] : levels)
        if (level == name)
        {
            ompl::msg::setLogLevel(value);
            return;
        }
    throw std::invalid_argument("unknown log level '" + level + "' (expected debug, info, warn, error or none)");
}
} // namespace
} // namespace gbt::python

PYBIND11_MODULE(_gbt, m)
{
    using namespace gbt::python;
    m.doc() = "gbt: chance-constrained motion planning in Gaussian belief space (docs/python.md)";
    m.attr("__version__") = GBT_VERSION_STRING;
    ompl::msg::setLogLevel(ompl::msg::LOG_WARN); // as the CLI: warnings and progress lines only
    m.def("set_log_level", &setLogLevel, py::arg("level"),
          "OMPL's and gbt's log level: debug, info, warn (default: warnings and progress lines), error or none.");
    bindErrors(m);
    bindScene(m);
    bindPlan(m);
    bindProblem(m);
    bindStudies(m);
}
